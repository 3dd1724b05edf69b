#include "synth/thermal_scene.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "io/thermal_sequence.h"
#include "synth/scene_random.h"

namespace handar {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFarMm = 260;          // the hand starts and ends this far out, out of view
constexpr double kCruiseHeightMm = 30;  // fingertip height while moving in and out
constexpr double kFingerLengthMm = 70;
constexpr double kPalmRadiusMm = 45;
constexpr double kArmRadiusMm = 35;
constexpr double kSkinEmissivity = 0.98;
constexpr double kRadiativeExchange = 6.0;      // W/(m^2 K) between skin and a surface facing it
constexpr double kLepton57DegreeWidth = 1.086;  // 2 tan(57 deg / 2): view width per distance
constexpr double kMaxChunk = 0.005;             // s; exchanges are re-evaluated this often
constexpr int kSupersample = 2;                 // per pixel and axis

double Smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// Distance from p to the segment ab and the position along it (0 at a, 1 at b).
double SegmentDistance(cv::Point2d p, cv::Point2d a, cv::Point2d b, double* along) {
  const cv::Point2d ab = b - a;
  const double u = std::clamp((p - a).dot(ab) / ab.dot(ab), 0.0, 1.0);
  *along = u;
  const cv::Point2d d = p - (a + u * ab);
  return std::hypot(d.x, d.y);
}

const char* DistractorName(DistractorKind kind) {
  switch (kind) {
    case DistractorKind::kSticker:
      return "sticker";
    case DistractorKind::kReflection:
      return "reflection";
    default:
      return "none";
  }
}

const char* ActionName(HandMotion::Action action) {
  switch (action) {
    case HandMotion::Action::kTouch:
      return "touch";
    case HandMotion::Action::kHover:
      return "hover";
    default:
      return "none";
  }
}

nlohmann::ordered_json Pair(cv::Point2d p, double step = 0.001) {
  return {std::round(p.x / step) * step, std::round(p.y / step) * step};
}

}  // namespace

// SplitMix64: the state advances by the golden-ratio step, and the finaliser of
// synth/scene_random.h (which adds that step first) mixes the state before the advance.
uint64_t SceneRandom::Next() {
  const uint64_t z = state_;
  state_ += 0x9e3779b97f4a7c15ull;
  return synth_random::Mix(z);
}

double SceneRandom::Uniform(double lo, double hi) { return synth_random::Uniform(Next(), lo, hi); }

double SceneRandom::Normal(double mean, double sigma) {
  if (has_spare_) {
    has_spare_ = false;
    return mean + sigma * spare_;
  }
  const double u1 = std::max(Uniform(), 1e-300), u2 = Uniform();
  const double r = std::sqrt(-2 * std::log(u1));
  spare_ = r * std::sin(2 * kPi * u2);
  has_spare_ = true;
  return mean + sigma * r * std::cos(2 * kPi * u2);
}

ThermalSceneSimulator::ThermalSceneSimulator(const ThermalSceneSpec& spec)
    : spec_(spec),
      material_(ThermalMaterialByName(spec.material)),
      surface_(material_,
               cv::Size2d(spec.image_size.width * spec.mm_per_px + 80,
                          spec.image_size.height * spec.mm_per_px + 80),
               1.0, spec.ambient_c),
      noise_(spec.seed) {
  origin_mm_ = {spec.image_size.width * spec.mm_per_px / 2 + 40,
                spec.image_size.height * spec.mm_per_px / 2 + 40};
  for (int i = 0; i < 6; ++i) motion_phase_.push_back(noise_.Uniform(0, 2 * kPi));
  fixed_pattern_.create(spec.image_size, CV_32F);
  for (int y = 0; y < fixed_pattern_.rows; ++y)
    for (int x = 0; x < fixed_pattern_.cols; ++x)
      fixed_pattern_.at<float>(y, x) = static_cast<float>(noise_.Normal(0, spec.fixed_pattern_c));
  const HandMotion& hand = spec.hand;
  if (hand.action == HandMotion::Action::kTouch) {
    const double start = hand.t_enter + hand.approach_s + hand.descend_s;
    const double release = start + hand.dwell_s;
    for (size_t f = 0; f <= hand.extra_fingers_mm.size(); ++f) {
      TouchTruth truth;
      truth.surface_mm = hand.target_mm + (f == 0 ? cv::Point2d() : hand.extra_fingers_mm[f - 1]);
      truth.px = SurfaceToImage(truth.surface_mm, release);
      truth.contact_start = start;
      truth.release = release;
      truth.radius_mm = hand.pad_radius_mm;
      touches_.push_back(truth);
    }
  }
  SimulatePriorPrints();
}

cv::Point2d ThermalSceneSimulator::Direction() const {
  return {std::sin(spec_.hand.approach_angle), std::cos(spec_.hand.approach_angle)};
}

// Slow camera motion: a shift and a small rotation from a few sinusoids.
cv::Point2d ThermalSceneSimulator::ImageToSurface(cv::Point2d px, double t) const {
  const double amp = spec_.camera_jitter_px * spec_.mm_per_px;
  const auto wave = [&](int k, double f) { return std::sin(2 * kPi * f * t + motion_phase_[k]); };
  const cv::Point2d shift(amp * (0.6 * wave(0, 0.31) + 0.4 * wave(1, 0.73)),
                          amp * (0.6 * wave(2, 0.27) + 0.4 * wave(3, 0.67)));
  const double angle = spec_.camera_jitter_px / (spec_.image_size.width / 2.0) * wave(4, 0.41);
  const cv::Point2d centred((px.x - (spec_.image_size.width - 1) / 2.0) * spec_.mm_per_px,
                            (px.y - (spec_.image_size.height - 1) / 2.0) * spec_.mm_per_px);
  const double c = std::cos(angle), s = std::sin(angle);
  return origin_mm_ + shift +
         cv::Point2d(c * centred.x - s * centred.y, s * centred.x + c * centred.y);
}

cv::Point2d ThermalSceneSimulator::SurfaceToImage(cv::Point2d mm, double t) const {
  // Invert the rigid map of ImageToSurface: read its translation and rotation back.
  const cv::Point2d o =
      ImageToSurface({(spec_.image_size.width - 1) / 2.0, (spec_.image_size.height - 1) / 2.0}, t);
  const cv::Point2d ex =
      ImageToSurface({(spec_.image_size.width - 1) / 2.0 + 1, (spec_.image_size.height - 1) / 2.0},
                     t) -
      o;
  const double scale = std::hypot(ex.x, ex.y);
  const double c = ex.x / scale, s = ex.y / scale;
  const cv::Point2d d = mm - o;
  return {(spec_.image_size.width - 1) / 2.0 + (c * d.x + s * d.y) / scale,
          (spec_.image_size.height - 1) / 2.0 + (-s * d.x + c * d.y) / scale};
}

void ThermalSceneSimulator::FingerAt(double t, int finger, FingerState* state) const {
  const HandMotion& hand = spec_.hand;
  const double t1 = hand.t_enter + hand.approach_s, t2 = t1 + hand.descend_s;
  const double t3 = t2 + hand.dwell_s;
  double along;
  if (t < t1) {
    along = kFarMm * (1 - Smooth((t - hand.t_enter) / hand.approach_s));
  } else if (t < t3) {
    along = 0;
  } else {
    along = kFarMm * Smooth((t - t3) / hand.leave_s);
  }
  const double low = hand.action == HandMotion::Action::kTouch ? 0.0 : hand.hover_height_mm;
  double height = kCruiseHeightMm;
  if (t >= t1 && t < t2)
    height = kCruiseHeightMm + (low - kCruiseHeightMm) * Smooth((t - t1) / hand.descend_s);
  if (t >= t2 && t < t3) height = low;
  if (t >= t3) height = low + (kCruiseHeightMm - low) * Smooth((t - t3) / hand.descend_s);
  const cv::Point2d offset = finger == 0 ? cv::Point2d() : hand.extra_fingers_mm[finger - 1];
  state->pad_mm = hand.target_mm + offset + Direction() * along;
  state->height_mm = height;
}

void ThermalSceneSimulator::CollectExchanges(double t, std::vector<HeatExchangeDisc>* out) const {
  out->clear();
  const HandMotion& hand = spec_.hand;
  if (hand.action == HandMotion::Action::kNone) return;
  const cv::Point2d d = Direction();
  const double start = hand.t_enter + hand.approach_s + hand.descend_s;
  const double e_skin = kSkin.Effusivity();
  for (int f = 0; f <= static_cast<int>(hand.extra_fingers_mm.size()); ++f) {
    FingerState finger;
    FingerAt(t, f, &finger);
    if (finger.height_mm <= 0) {
      // Contact conductance in series with the skin's transient resistance sqrt(pi t)/e.
      const double since = std::max(t - start, 1e-4);
      const double h =
          1.0 / (1.0 / material_.contact_conductance + std::sqrt(kPi * since) / e_skin);
      out->push_back({finger.pad_mm, hand.pad_radius_mm, 1.5, h, hand.finger_c});
    }
    // Radiation between the finger (and the palm above it) and the surface below,
    // weighted by how much of the view it fills at its height.
    for (int k = 0; k <= 8; ++k) {
      const double along = k * kFingerLengthMm / 8;
      const double height = std::max(finger.height_mm, 0.5) + 15.0 * k / 8;
      const double view = 1.0 / (1.0 + (height / 10) * (height / 10));
      const double skin = hand.finger_c + (hand.hand_c - hand.finger_c) * k / 8.0;
      if (view > 0.02)
        out->push_back({finger.pad_mm + d * along, hand.finger_width_mm / 2, 2.0,
                        kRadiativeExchange * view, skin});
    }
    if (f == 0) {
      const double height = finger.height_mm + 25;
      const double view = 1.0 / (1.0 + (height / 10) * (height / 10));
      if (view > 0.02)
        out->push_back({finger.pad_mm + d * (kFingerLengthMm + 40), kPalmRadiusMm, 5.0,
                        kRadiativeExchange * view, hand.hand_c});
    }
  }
}

void ThermalSceneSimulator::SimulatePriorPrints() {
  if (spec_.prior_prints.empty()) return;
  double earliest = 0;
  for (const PriorPrint& p : spec_.prior_prints)
    earliest = std::min(earliest, -(p.age_s + p.dwell_s));
  std::vector<HeatExchangeDisc> discs;
  const double e_skin = kSkin.Effusivity();
  const double chunk = std::max(kMaxChunk, surface_.StableTimeStep());
  for (double t = earliest; t < -1e-9;) {
    const double dt = std::min(chunk, -t);
    const double mid = t + dt / 2;
    discs.clear();
    for (const PriorPrint& p : spec_.prior_prints) {
      const double start = -(p.age_s + p.dwell_s);
      if (mid >= start && mid < -p.age_s) {
        const double h =
            1.0 / (1.0 / material_.contact_conductance + std::sqrt(kPi * (mid - start)) / e_skin);
        discs.push_back({p.surface_mm, p.radius_mm, 1.5, h, p.finger_c});
      }
    }
    surface_.Advance(dt, discs);
    t += dt;
  }
}

void ThermalSceneSimulator::ProjectHand(double t) {
  hand_.clear();
  const HandMotion& hand = spec_.hand;
  if (hand.action == HandMotion::Action::kNone) return;
  const cv::Point2d d = Direction();
  const double camera_height = spec_.image_size.width * spec_.mm_per_px / kLepton57DegreeWidth;
  const cv::Point2d nadir =
      ImageToSurface({(spec_.image_size.width - 1) / 2.0, (spec_.image_size.height - 1) / 2.0}, t);
  // A part at height h covers the surface points whose ray meets it: its outline grown
  // away from the point below the camera by Z / (Z - h).
  const auto add = [&](cv::Point2d a, cv::Point2d b, double radius, double ta, double tb,
                       double height) {
    const double k = camera_height / (camera_height - height);
    hand_.push_back({nadir + (a - nadir) * k, nadir + (b - nadir) * k, radius * k, ta, tb});
  };
  FingerState main;
  FingerAt(t, 0, &main);
  const double r = hand.finger_width_mm / 2;
  for (int f = 0; f <= static_cast<int>(hand.extra_fingers_mm.size()); ++f) {
    FingerState finger = main;
    if (f > 0) FingerAt(t, f, &finger);
    add(finger.pad_mm + d * (r - hand.pad_radius_mm), finger.pad_mm + d * kFingerLengthMm, r,
        hand.finger_c, hand.hand_c, finger.height_mm + 7);
  }
  const cv::Point2d palm = main.pad_mm + d * (kFingerLengthMm + 40);
  add(palm, palm, kPalmRadiusMm, hand.hand_c, hand.hand_c, main.height_mm + 25);
  add(palm, palm + d * 400, kArmRadiusMm, hand.hand_c - 0.5, hand.hand_c - 0.5,
      main.height_mm + 40);
  hand_box_ = cv::Rect2d();
  for (const Capsule& c : hand_) {
    const cv::Rect2d box(std::min(c.a.x, c.b.x) - c.radius, std::min(c.a.y, c.b.y) - c.radius,
                         std::abs(c.a.x - c.b.x) + 2 * c.radius,
                         std::abs(c.a.y - c.b.y) + 2 * c.radius);
    hand_box_ = hand_box_.empty() ? box : (hand_box_ | box);
  }
}

bool ThermalSceneSimulator::HandTemperature(cv::Point2d mm, double* celsius) const {
  if (hand_.empty() || !hand_box_.contains(mm)) return false;
  for (const Capsule& c : hand_) {  // fingers first: they are nearest the surface
    double along;
    if (SegmentDistance(mm, c.a, c.b, &along) <= c.radius) {
      *celsius = c.temperature_a + (c.temperature_b - c.temperature_a) * along;
      return true;
    }
  }
  return false;
}

double ThermalSceneSimulator::ApparentTemperature(cv::Point2d mm, double t) const {
  double skin;
  if (HandTemperature(mm, &skin))
    return kSkinEmissivity * skin + (1 - kSkinEmissivity) * spec_.reflected_c;
  const double surface = surface_.TopTemperature(mm);
  double emissivity = material_.emissivity;
  const Distractor& distractor = spec_.distractor;
  double reflected = spec_.reflected_c;
  if (distractor.kind == DistractorKind::kSticker) {
    const cv::Point2d v = mm - distractor.surface_mm;
    if (v.dot(v) <= distractor.radius_mm * distractor.radius_mm) emissivity = distractor.emissivity;
  } else if (distractor.kind == DistractorKind::kReflection) {
    const cv::Point2d centre =
        distractor.surface_mm + cv::Point2d(distractor.drift_mm_per_s * t, 0);
    const cv::Point2d v = mm - centre;
    const double g = std::exp(-v.dot(v) / (2 * distractor.radius_mm * distractor.radius_mm));
    reflected += (distractor.reflection_c - spec_.reflected_c) * g;
  }
  return emissivity * surface + (1 - emissivity) * reflected;
}

void ThermalSceneSimulator::RenderFrame(double t) {
  celsius_.create(spec_.image_size, CV_32F);
  ProjectHand(t);
  // The camera map is rigid: one origin and two axis steps per frame.
  const cv::Point2d o = ImageToSurface({0, 0}, t);
  const cv::Point2d ex = ImageToSurface({1, 0}, t) - o, ey = ImageToSurface({0, 1}, t) - o;
  const double step = 1.0 / kSupersample;
  for (int y = 0; y < celsius_.rows; ++y) {
    float* row = celsius_.ptr<float>(y);
    for (int x = 0; x < celsius_.cols; ++x) {
      double sum = 0;
      for (int sy = 0; sy < kSupersample; ++sy)
        for (int sx = 0; sx < kSupersample; ++sx) {
          const cv::Point2d px(x - 0.5 + (sx + 0.5) * step, y - 0.5 + (sy + 0.5) * step);
          sum += ApparentTemperature(o + ex * px.x + ey * px.y, t);
        }
      row[x] = static_cast<float>(sum / (kSupersample * kSupersample));
    }
  }
  if (spec_.blur_px > 0) {
    cv::GaussianBlur(celsius_, blurred_, cv::Size(5, 5), spec_.blur_px, spec_.blur_px,
                     cv::BORDER_REPLICATE);
  } else {
    celsius_.copyTo(blurred_);
  }
}

bool ThermalSceneSimulator::Next(cv::Mat* centikelvin, double* t) {
  if (frame_ >= spec_.frames) return false;
  const double now = frame_ / spec_.fps;
  if (frame_ > 0) {
    const double before = (frame_ - 1) / spec_.fps;
    const int chunks = std::max(1, static_cast<int>(std::ceil((now - before) / kMaxChunk)));
    for (int c = 0; c < chunks; ++c) {
      const double mid = before + (c + 0.5) * (now - before) / chunks;
      CollectExchanges(mid, &exchanges_);
      surface_.Advance((now - before) / chunks, exchanges_);
    }
  }
  RenderFrame(now);
  const double low = spec_.span_low_c != 0 ? spec_.span_low_c : spec_.ambient_c - 5;
  centikelvin->create(spec_.image_size, CV_16UC1);
  for (int y = 0; y < blurred_.rows; ++y) {
    const float* in = blurred_.ptr<float>(y);
    const float* pattern = fixed_pattern_.ptr<float>(y);
    uint16_t* out = centikelvin->ptr<uint16_t>(y);
    for (int x = 0; x < blurred_.cols; ++x) {
      double c = in[x] + pattern[x] + noise_.Normal(0, spec_.noise_c);
      if (spec_.quantize_8bit)
        c = low + std::clamp(std::round((c - low) / 25 * 255), 0.0, 255.0) * 25 / 255;
      out[x] = static_cast<uint16_t>(std::clamp(std::round(CelsiusToCentikelvin(c)), 1.0, 65534.0));
    }
  }
  *t = now;
  ++frame_;
  return true;
}

nlohmann::ordered_json SpecToJson(const ThermalSceneSpec& spec) {
  nlohmann::ordered_json hand = {{"action", ActionName(spec.hand.action)},
                                 {"target_mm", Pair(spec.hand.target_mm)},
                                 {"approach_angle", spec.hand.approach_angle},
                                 {"t_enter", spec.hand.t_enter},
                                 {"approach_s", spec.hand.approach_s},
                                 {"descend_s", spec.hand.descend_s},
                                 {"dwell_s", spec.hand.dwell_s},
                                 {"leave_s", spec.hand.leave_s},
                                 {"hover_height_mm", spec.hand.hover_height_mm},
                                 {"pad_radius_mm", spec.hand.pad_radius_mm},
                                 {"finger_c", spec.hand.finger_c},
                                 {"hand_c", spec.hand.hand_c}};
  hand["extra_fingers_mm"] = nlohmann::ordered_json::array();
  for (const auto& o : spec.hand.extra_fingers_mm) hand["extra_fingers_mm"].push_back(Pair(o));
  return {{"material", spec.material},
          {"ambient_c", spec.ambient_c},
          {"reflected_c", spec.reflected_c},
          {"fps", spec.fps},
          {"frames", spec.frames},
          {"image_size", {spec.image_size.width, spec.image_size.height}},
          {"mm_per_px", spec.mm_per_px},
          {"camera_jitter_px", spec.camera_jitter_px},
          {"noise_c", spec.noise_c},
          {"quantize_8bit", spec.quantize_8bit},
          {"seed", spec.seed},
          {"hand", hand}};
}

nlohmann::ordered_json GroundTruthJson(const ThermalSceneSimulator& simulator) {
  const ThermalSceneSpec& spec = simulator.spec();
  const ThermalSceneSimulator& geometry = simulator;
  const std::vector<TouchTruth>& touches = simulator.touches();
  nlohmann::ordered_json gt = SpecToJson(spec);
  gt["touches"] = nlohmann::ordered_json::array();
  for (const TouchTruth& touch : touches)
    gt["touches"].push_back({{"surface_mm", Pair(touch.surface_mm)},
                             {"px", Pair(touch.px)},
                             {"contact_start", touch.contact_start},
                             {"release", touch.release},
                             {"radius_mm", touch.radius_mm}});
  gt["prior_prints"] = nlohmann::ordered_json::array();
  for (const PriorPrint& p : spec.prior_prints)
    gt["prior_prints"].push_back({{"surface_mm", Pair(p.surface_mm)},
                                  {"px", Pair(geometry.SurfaceToImage(p.surface_mm, 0))},
                                  {"age_s", p.age_s},
                                  {"dwell_s", p.dwell_s},
                                  {"finger_c", p.finger_c}});
  if (spec.distractor.kind == DistractorKind::kNone) {
    gt["distractor"] = nullptr;
  } else {
    gt["distractor"] = {{"kind", DistractorName(spec.distractor.kind)},
                        {"surface_mm", Pair(spec.distractor.surface_mm)},
                        {"px", Pair(geometry.SurfaceToImage(spec.distractor.surface_mm, 0))},
                        {"radius_mm", spec.distractor.radius_mm}};
  }
  return gt;
}

}  // namespace handar
