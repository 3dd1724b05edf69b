#include "synth/scene_generator.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "core/errors.h"
#include "core/paths.h"
#include "io/image_io.h"
#include "render/gltf_model.h"
#include "render/renderer.h"
#include "synth/background_pool.h"
#include "synth/hand_pose.h"
#include "synth/scene_models.h"
#include "synth/scene_random.h"

namespace handar {
namespace {

using synth_random::Hash;
using synth_random::Uniform;

enum Stream : uint64_t {
  kCamera = 1,
  kBackground,
  kSkin,
  kLight,
  kPlacement,
  kShape,
  kNoise,
  kJpeg,
};

constexpr double kNearMm = 30, kFarMm = 5000;
// A tip whose depth lies this far behind the surface seen at its pixel is hidden.
constexpr double kOcclusionMm = 12;
// Shapes of the "none" and two-hands cycles hold this long, blending over the first 0.3 s.
constexpr double kShapeHoldS = 1.5, kShapeBlendS = 0.3;
// The fist is not among them: it is the hand mouse's "O/fist" shape of zoom_out.
const char* const kNullPoses[] = {"relaxed", "four_fingers", "thumb_up", "little_finger"};

cv::Matx33d Rotation(const cv::Vec3d& axis, double deg) {
  cv::Matx33d r;
  cv::Rodrigues(axis * (deg * M_PI / 180.0), r);
  return r;
}

cv::Point2d Project(const CameraIntrinsics& k, const cv::Vec3d& p) {
  return {k.fx * p[0] / p[2] + k.cx, k.fy * p[1] / p[2] + k.cy};
}

bool InImage(const CameraIntrinsics& k, const cv::Point2d& p) {
  return p.x >= 0 && p.y >= 0 && p.x <= k.width - 1 && p.y <= k.height - 1;
}

struct Placement {
  cv::Matx33d rotation;  // hand frame → camera
  cv::Vec3d translation;
};

cv::Matx44d PoseMatrixFromRt(const Placement& p) {
  const cv::Matx33d& r = p.rotation;
  const cv::Vec3d& t = p.translation;
  return cv::Matx44d(r(0, 0), r(0, 1), r(0, 2), t[0], r(1, 0), r(1, 1), r(1, 2), t[1], r(2, 0),
                     r(2, 1), r(2, 2), t[2], 0, 0, 0, 1);
}

cv::Vec3d ToCamera(const Placement& p, const cv::Point3d& x) {
  return p.rotation * cv::Vec3d(x.x, x.y, x.z) + p.translation;
}

struct HandState {
  HandSide side;
  std::string pose, gesture;
  HandShape shape;
  Placement placement;
};

}  // namespace

struct SceneGenerator::Impl {
  SynthParams params;
  uint64_t seed;
  std::string sequence;
  CameraIntrinsics camera;
  cv::Mat background;
  std::string photo_path;
  PhotoView photo_view;  // the photo as the frame shows it
  int skin_tone = 1;
  LightParams light;
  double noise_sigma = 0;

  std::unique_ptr<RenderContext> context;
  std::unique_ptr<Renderer> renderer;
  struct HandModel {
    GltfModel model, forearm;
    std::unique_ptr<HandRig> rig;
    std::unique_ptr<ModelPose> pose;
    std::shared_ptr<GpuModel> gpu, gpu_forearm;
  };
  HandModel hands[2];  // left, right
  GltfModel marker_model;
  std::shared_ptr<GpuModel> gpu_marker;
  cv::Mat depth, noise, wide;

  Impl(const SynthParams& p, uint64_t s);
  void DrawRunConstants();
  double Time(int frame) const { return frame / params.fps; }
  Placement Place(int hand, int hands_in_scene, double s) const;
  Placement PlaceInFront(int hand, double s) const;
  void Shape(HandSide side, double s, HandState* state) const;
  std::vector<HandState> States(double s) const;
  void Draw(const std::vector<HandState>& states, bool with_marker, const cv::Mat& bg);
  HandTruth Truth(const HandState& state) const;
  void Degrade(int frame, const cv::Point2d& motion_px, cv::Mat* bgr, FrameTruth* truth);
};

SceneGenerator::Impl::Impl(const SynthParams& p, uint64_t s) : params(p), seed(s) {
  ValidateParams(params, "synth");
  sequence = params.sequence;
  DrawRunConstants();
  context = CreateOsmesaContext({params.width, params.height});
  renderer = std::make_unique<Renderer>(context.get());
  renderer->SetCamera(camera, kNearMm, kFarMm);
  // Skin: the type's albedo, a little lighter or darker and redder or yellower per run.
  const cv::Vec3d albedo = SkinAlbedo(skin_tone);
  const double shade = Uniform(Hash(seed, kSkin, 1), 0.9, 1.1);
  const double red = Uniform(Hash(seed, kSkin, 2), 0.95, 1.05);
  const glm::vec4 skin(static_cast<float>(albedo[0] * shade * red),
                       static_cast<float>(albedo[1] * shade),
                       static_cast<float>(albedo[2] * shade / red), 1.0f);
  for (int i = 0; i < 2; ++i) {
    const HandSide side = i == 0 ? HandSide::kLeft : HandSide::kRight;
    HandModel& h = hands[i];
    h.model = LoadGltf(HandModelPath(side));
    for (GltfMaterial& m : h.model.materials) m.base_color_factor = skin;
    h.rig = std::make_unique<HandRig>(h.model, side);
    h.pose = std::make_unique<ModelPose>(h.model);
    h.forearm = MakeForearmModel(h.rig->wrist());
    h.forearm.materials[0].base_color_factor = skin;
    h.gpu = renderer->Upload(h.model);
    h.gpu_forearm = renderer->Upload(h.forearm);
  }
  if (params.marker) {
    marker_model = MakeMarkerModel(params.marker_id, params.marker_size_mm);
    gpu_marker = renderer->Upload(marker_model);
  }
}

void SceneGenerator::Impl::DrawRunConstants() {
  const double w = params.width, h = params.height;
  // A webcam of 50-65 degrees horizontal field of view.
  camera.width = params.width;
  camera.height = params.height;
  camera.fx = Uniform(Hash(seed, kCamera, 0), 500, 800) * w / 640;
  camera.fy = camera.fx * Uniform(Hash(seed, kCamera, 1), 0.995, 1.005);
  camera.cx = (w - 1) / 2 + Uniform(Hash(seed, kCamera, 2), -0.02, 0.02) * w;
  camera.cy = (h - 1) / 2 + Uniform(Hash(seed, kCamera, 3), -0.02, 0.02) * h;

  const std::vector<std::string> files =
      params.backgrounds.empty() ? BundledBackgrounds() : params.backgrounds;
  photo_path = files[Hash(seed, kBackground, 0) % static_cast<uint64_t>(files.size())];
  const cv::Mat photo = LoadBgrImage(photo_path);
  // A random crop of 1-1.6 times the frame's scale, mirrored half of the time.
  photo_view = ViewPhoto(photo, cv::Size(params.width, params.height),
                         Uniform(Hash(seed, kBackground, 1), 1.0, 1.6),
                         Uniform(Hash(seed, kBackground, 2), 0, 1),
                         Uniform(Hash(seed, kBackground, 3), 0, 1),
                         (Hash(seed, kBackground, 4) & 1) != 0);
  background = photo_view.image;

  skin_tone =
      params.skin_tone > 0 ? params.skin_tone : 1 + static_cast<int>(Hash(seed, kSkin, 0) % 6);
  // The key light comes from in front of the hand, above or beside it.
  light.toward_light = cv::normalize(cv::Vec3d(Uniform(Hash(seed, kLight, 0), -0.8, 0.8),
                                               Uniform(Hash(seed, kLight, 1), -1.0, -0.1),
                                               Uniform(Hash(seed, kLight, 2), -0.9, -0.3)));
  light.intensity = Uniform(Hash(seed, kLight, 3), 2.0, 4.0);
  light.ambient = Uniform(Hash(seed, kLight, 4), 0.6, 1.2);
  noise_sigma = Uniform(Hash(seed, kNoise, 0), 0, params.noise_max);
}

// Hand `hand` of `hands_in_scene` at time `s`: palm toward the camera, fingers up,
// turned in the image plane and tilted out of it, at a distance and image position, all
// drifting smoothly.
Placement SceneGenerator::Impl::Place(int hand, int hands_in_scene, double s) const {
  const bool fast = sequence == "fast";
  const double t = sequence == "static" ? 0 : s * (fast ? 3.5 : 1.0);
  const auto wave = [&](int k) {
    return synth_random::Wave(seed, static_cast<uint64_t>(hand) * 16 + k, t, 4, 12);
  };
  const bool pair = hands_in_scene == 2;
  const double inplane_max = pair ? std::min(params.inplane_max_deg, 25.0) : params.inplane_max_deg;
  const double inplane0 = Uniform(Hash(seed, kPlacement, hand), -inplane_max, inplane_max);
  const double inplane = inplane0 + std::min(inplane_max, 30.0) * wave(0);
  const double tilt_scale = sequence == "flip" ? 0.3 : 1.0;
  const double tilt_x = params.tilt_max_deg * tilt_scale * wave(1);
  const double tilt_y = params.tilt_max_deg * tilt_scale * wave(2);
  const double mid = (params.distance_min_mm + params.distance_max_mm) / 2;
  const double half = (params.distance_max_mm - params.distance_min_mm) / 2;
  const double z = mid + half * wave(3);
  const double w = camera.width, h = camera.height;
  double u = camera.cx + (pair ? 0.06 : 0.2) * w * wave(4);
  const double v = camera.cy + 0.15 * h * wave(5);
  if (pair) u += (hand == 0 ? 0.25 : -0.25) * w;  // the left hand on the image's right
  if (sequence == "leave") u += 1.3 * w * (0.5 - 0.5 * std::cos(2 * M_PI * s / 5));
  const double flip = sequence == "flip" ? 180 * (0.5 - 0.5 * std::cos(2 * M_PI * s / 4)) : 0;
  // Fingers up, palm toward the camera: hand x → image right, y → up, z → the camera.
  const cv::Matx33d facing(1, 0, 0, 0, -1, 0, 0, 0, -1);
  Placement p;
  p.rotation = Rotation({0, 0, 1}, inplane) * Rotation({1, 0, 0}, tilt_x) *
               Rotation({0, 1, 0}, tilt_y) * facing * Rotation({0, 1, 0}, flip);
  p.translation = cv::Vec3d((u - camera.cx) * z / camera.fx, (v - camera.cy) * z / camera.fy, z);
  return p;
}

// in-front: the left hand near the middle of the image, palm toward the camera; the right
// hand at 55-65 % of its distance, sweeping across the image in front of it every 4 s.
Placement SceneGenerator::Impl::PlaceInFront(int hand, double s) const {
  const auto wave = [&](int k) {
    return synth_random::Wave(seed, static_cast<uint64_t>(hand) * 16 + k, s, 4, 12);
  };
  const double mid = (params.distance_min_mm + params.distance_max_mm) / 2;
  const double half = (params.distance_max_mm - params.distance_min_mm) / 4;
  const double z_left = mid + half * synth_random::Wave(seed, 3, s, 4, 12);
  const double w = camera.width, h = camera.height;
  const double tilt = std::min(params.tilt_max_deg, 25.0);
  double inplane = std::min(params.inplane_max_deg, 20.0) * wave(0);
  double u = camera.cx + 0.08 * w * synth_random::Wave(seed, 4, s, 4, 12);
  double v = camera.cy + 0.1 * h + 0.06 * h * synth_random::Wave(seed, 5, s, 4, 12);
  double z = z_left;
  if (hand == 1) {
    z = z_left * (0.6 + 0.05 * wave(3));
    // Across the left hand's palm, from beyond the left border to beyond the right one.
    u += 0.75 * w * std::sin(2 * M_PI * s / 4 + Uniform(Hash(seed, kPlacement, 7), 0, 2 * M_PI));
    v += 0.12 * h * wave(5) - 0.05 * h;
    inplane = -15 + 10 * wave(0);
  }
  const cv::Matx33d facing(1, 0, 0, 0, -1, 0, 0, 0, -1);
  Placement p;
  p.rotation = Rotation({0, 0, 1}, inplane) * Rotation({1, 0, 0}, tilt * wave(1)) *
               Rotation({0, 1, 0}, tilt * wave(2)) * facing;
  p.translation = cv::Vec3d((u - camera.cx) * z / camera.fx, (v - camera.cy) * z / camera.fy, z);
  return p;
}

// The shape of the hand of `side` at time `s` (state->shape, pose and gesture).
void SceneGenerator::Impl::Shape(HandSide side, double s, HandState* state) const {
  if (side == HandSide::kLeft) {  // the marker: one exact shape, the pose model's
    state->pose = "outstretched";
    state->shape = FindNamedPose(state->pose).shape;
    return;
  }
  const bool cycle =
      params.gesture.empty() || params.gesture == "none" || params.gesture == "cycle";
  if (!cycle) {
    const NamedPose& named = PoseForGesture(params.gesture);
    state->pose = named.name;
    state->gesture = named.gesture;
    state->shape = named.shape;
  } else {
    // Shapes held for kShapeHoldS each: no-command shapes ("none"), or each gesture in turn
    // (two-hands without a gesture); labelled only once the blend is done.
    std::vector<const NamedPose*> choices;
    if (params.gesture == "none")
      for (const char* name : kNullPoses) choices.push_back(&FindNamedPose(name));
    else
      for (const std::string& g : GestureNames()) choices.push_back(&PoseForGesture(g));
    const int segment = static_cast<int>(std::floor(s / kShapeHoldS));
    const auto draw = [&](int seg) {
      return Hash(seed, kShape, static_cast<uint64_t>(seg) + 1000000);
    };
    const auto pick = [&](int seg) {
      if (params.gesture != "cycle") return choices[draw(seg) % choices.size()];
      // Each shape another than the one before: a step of 1 to n-1 places from it.
      size_t k = draw(0) % choices.size();
      for (int i = 1; i <= seg; ++i) k = (k + 1 + draw(i) % (choices.size() - 1)) % choices.size();
      return choices[k];
    };
    const NamedPose* now = pick(segment);
    const NamedPose* before = pick(segment - 1);
    const double x = std::clamp((s - segment * kShapeHoldS) / kShapeBlendS, 0.0, 1.0);
    const double blend = x * x * (3 - 2 * x);
    state->pose = now->name;
    state->gesture = blend >= 1 ? now->gesture : std::string();
    state->shape = Interpolate(before->shape, now->shape, blend);
  }
  // A live hand is never quite still: each joint flexes a few degrees more or less.
  for (size_t f = 0; f < 5; ++f) {
    FingerAngles& a = state->shape.fingers[f];
    for (size_t j = 0; j < 3; ++j)
      a.flexion_deg[j] += 4 * (0.5 + 0.5 * synth_random::Wave(seed, 100 + f * 4 + j, s, 1.5, 5));
    a.spread_deg += 2 * synth_random::Wave(seed, 100 + f * 4 + 3, s, 1.5, 5);
  }
}

std::vector<HandState> SceneGenerator::Impl::States(double s) const {
  std::vector<HandSide> sides;
  if (sequence == "two-hands" || sequence == "in-front")
    sides = {HandSide::kLeft, HandSide::kRight};
  else
    sides = {params.gesture.empty() ? HandSide::kLeft : HandSide::kRight};
  std::vector<HandState> states(sides.size());
  for (size_t i = 0; i < sides.size(); ++i) {
    states[i].side = sides[i];
    Shape(sides[i], s, &states[i]);
    states[i].placement = sequence == "in-front"
                              ? PlaceInFront(static_cast<int>(i), s)
                              : Place(static_cast<int>(i), static_cast<int>(sides.size()), s);
  }
  return states;
}

void SceneGenerator::Impl::Draw(const std::vector<HandState>& states, bool with_marker,
                                const cv::Mat& bg) {
  renderer->BeginFrame(bg);
  for (const HandState& state : states) {
    HandModel& h = hands[state.side == HandSide::kLeft ? 0 : 1];
    const cv::Matx44d hand_to_camera = PoseMatrixFromRt(state.placement);
    h.rig->Apply(state.shape, h.pose.get());
    renderer->DrawModel(*h.gpu, *h.pose, hand_to_camera * h.rig->model_to_hand());
    if (params.forearm) {
      ModelPose still(h.forearm);
      renderer->DrawModel(*h.gpu_forearm, still, hand_to_camera);
    }
    if (with_marker && state.side == HandSide::kLeft) {
      ModelPose still(marker_model);
      renderer->DrawModel(*gpu_marker, still, hand_to_camera);
    }
  }
  renderer->EndFrame();
}

HandTruth SceneGenerator::Impl::Truth(const HandState& state) const {
  const HandRig& rig = *hands[state.side == HandSide::kLeft ? 0 : 1].rig;
  HandTruth h;
  h.side = state.side;
  h.pose = state.pose;
  h.gesture = state.gesture;
  cv::Rodrigues(state.placement.rotation, h.rvec);
  h.tvec = state.placement.translation;
  h.fingertips_3d = rig.Fingertips(state.shape);
  h.palm_2d = Project(camera, h.tvec);
  h.in_view = InImage(camera, h.palm_2d);
  for (size_t f = 0; f < 5; ++f) {
    const cv::Vec3d c = ToCamera(state.placement, h.fingertips_3d[f]);
    h.fingertips_2d[f] = Project(camera, c);
    h.extended[f] = IsExtended(state.shape.fingers[f]);
    const cv::Point2d& p = h.fingertips_2d[f];
    if (c[2] <= kNearMm || !InImage(camera, p)) continue;
    h.in_view = true;
    // Hidden when the surface seen at the tip's pixel is well in front of the tip.
    const float seen =
        depth.at<float>(static_cast<int>(std::lround(p.y)), static_cast<int>(std::lround(p.x)));
    h.visible[f] = seen == 0 || seen > c[2] - kOcclusionMm;
  }
  return h;
}

// Motion blur along the palm's image motion, sensor noise and JPEG, each from the seed.
// `motion_px`: the main palm's image motion over the frame interval.
void SceneGenerator::Impl::Degrade(int frame, const cv::Point2d& motion_px, cv::Mat* bgr,
                                   FrameTruth* truth) {
  const cv::Point2d& d = motion_px;
  const double blur_px = std::min(25.0, params.motion_blur * std::hypot(d.x, d.y));
  truth->blur_px = blur_px;
  if (blur_px >= 1) {
    // A line kernel along the motion, as long as the exposure's path.
    const int size = 2 * static_cast<int>(std::ceil(blur_px / 2)) + 1;
    cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
    const cv::Point2d u = d / std::max(1e-9, std::hypot(d.x, d.y));
    const double c = (size - 1) / 2.0;
    cv::line(kernel,
             cv::Point(static_cast<int>(std::lround(c - u.x * blur_px / 2)),
                       static_cast<int>(std::lround(c - u.y * blur_px / 2))),
             cv::Point(static_cast<int>(std::lround(c + u.x * blur_px / 2)),
                       static_cast<int>(std::lround(c + u.y * blur_px / 2))),
             cv::Scalar(1), 1, cv::LINE_8);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(*bgr, *bgr, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  }
  truth->noise_sigma = noise_sigma * Uniform(Hash(seed, kNoise, 1 + frame), 0.5, 1.0);
  if (truth->noise_sigma > 0) {
    cv::RNG rng(Hash(seed, kNoise, 0x100000000ull + static_cast<uint64_t>(frame)));
    noise.create(bgr->size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, truth->noise_sigma);
    bgr->convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(*bgr, CV_8UC3);
  }
  truth->jpeg_quality = 0;
  const uint64_t j = Hash(seed, kJpeg, static_cast<uint64_t>(frame));
  if (Uniform(j, 0, 1) < params.jpeg_probability) {
    truth->jpeg_quality = params.jpeg_quality_min +
                          static_cast<int>(synth_random::Mix(j) %
                                           static_cast<uint64_t>(96 - params.jpeg_quality_min));
    std::vector<unsigned char> bytes;
    cv::imencode(".jpg", *bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, truth->jpeg_quality});
    *bgr = cv::imdecode(bytes, cv::IMREAD_COLOR);
  }
}

SceneGenerator::SceneGenerator(const SynthParams& params, uint64_t seed)
    : impl_(std::make_unique<Impl>(params, seed)) {}

SceneGenerator::~SceneGenerator() = default;

const CameraIntrinsics& SceneGenerator::camera() const { return impl_->camera; }
const SynthParams& SceneGenerator::params() const { return impl_->params; }
const std::string& SceneGenerator::background_photo() const { return impl_->photo_path; }

cv::Rect2d SceneGenerator::PhotoToFrame(const cv::Rect2d& box) const {
  return impl_->photo_view.PhotoToView(box);
}

std::vector<cv::Rect> SceneGenerator::PhotoBoxesInFrame(const std::vector<cv::Rect>& boxes) const {
  return impl_->photo_view.BoxesInView(boxes);
}

void SceneGenerator::RenderHandDepths(int frame, std::vector<cv::Mat>* depths) {
  if (frame < 0) throw InputError("synth: frame index must not be negative");
  Impl& m = *impl_;
  const std::vector<HandState> states = m.States(m.Time(frame));
  depths->resize(states.size());
  for (size_t i = 0; i < states.size(); ++i) {
    m.Draw({states[i]}, false, cv::Mat());
    m.renderer->ReadDepth(&(*depths)[i]);
  }
}

void SceneGenerator::Render(int frame, cv::Mat* bgr, cv::Mat* mask, FrameTruth* truth) {
  if (frame < 0) throw InputError("synth: frame index must not be negative");
  Impl& m = *impl_;
  const double s = m.Time(frame);
  const std::vector<HandState> states = m.States(s);
  LightParams light = m.light;
  light.intensity *= 1 + 0.1 * synth_random::Wave(m.seed, 200, s, 3, 9);
  m.renderer->SetLight(light);
  // The mask comes from a pass without the marker card, whose pixels are no hand.
  m.Draw(states, false, m.params.marker ? cv::Mat() : m.background);
  m.renderer->ReadDepth(&m.depth);
  cv::compare(m.depth, 0, *mask, cv::CMP_GT);
  if (m.params.marker) m.Draw(states, true, m.background);
  m.renderer->ReadColor(bgr);

  *truth = FrameTruth();
  truth->frame = frame;
  truth->t = s;
  truth->intrinsics = m.camera;
  truth->skin_tone = m.skin_tone;
  for (const HandState& state : states) truth->hands.push_back(m.Truth(state));
  for (const HandTruth& h : truth->hands)
    if (h.side == HandSide::kRight) truth->gesture = h.gesture;
  if (m.params.marker) {
    for (const HandState& state : states) {
      if (state.side != HandSide::kLeft) continue;
      MarkerTruth marker;
      marker.id = m.params.marker_id;
      marker.size_mm = m.params.marker_size_mm;
      cv::Rodrigues(state.placement.rotation, marker.rvec);
      const cv::Point3d c = MarkerCentreInHand(marker.size_mm);
      marker.tvec = ToCamera(state.placement, c);
      const double h = marker.size_mm / 2;
      const cv::Point2d corners[4] = {{-h, h}, {h, h}, {h, -h}, {-h, -h}};
      for (int k = 0; k < 4; ++k)
        marker.corners_2d[static_cast<size_t>(k)] = Project(
            m.camera, ToCamera(state.placement, c + cv::Point3d(corners[k].x, corners[k].y, 0)));
      truth->marker = marker;
    }
  }
  cv::Point2d motion(0, 0);
  if (frame > 0) {
    const std::vector<HandState> before = m.States(s - 1 / m.params.fps);
    motion = truth->hands.front().palm_2d - Project(m.camera, before.front().placement.translation);
  }
  m.Degrade(frame, motion, bgr, truth);
}

}  // namespace handar
