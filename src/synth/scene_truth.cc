// Ground-truth serialisation (gt.jsonl lines), parameter checks and skin albedos of the
// synthetic scenes.
#include <cmath>

#include "synth/scene_generator.h"

namespace handar {
namespace {

// Six decimals: far below every tolerance, and lines stay readable.
double Round(double v) { return std::round(v * 1e6) / 1e6; }

nlohmann::ordered_json Vec(const cv::Vec3d& v) {
  return nlohmann::ordered_json::array({Round(v[0]), Round(v[1]), Round(v[2])});
}
nlohmann::ordered_json Point(const cv::Point2d& p) {
  return nlohmann::ordered_json::array({Round(p.x), Round(p.y)});
}
nlohmann::ordered_json Point(const cv::Point3d& p) {
  return nlohmann::ordered_json::array({Round(p.x), Round(p.y), Round(p.z)});
}
template <class T, size_t N>
nlohmann::ordered_json Points(const std::array<T, N>& points) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const T& p : points) out.push_back(Point(p));
  return out;
}
nlohmann::ordered_json Flags(const std::array<bool, 5>& flags) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (bool f : flags) out.push_back(f);
  return out;
}
nlohmann::ordered_json NameOrNull(const std::string& name) {
  return name.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(name);
}

// The per-hand fields, shared by the top level (main hand) and "hands".
void HandFields(const HandTruth& h, nlohmann::ordered_json* out) {
  nlohmann::ordered_json& o = *out;
  o["rvec"] = Vec(h.rvec);
  o["tvec"] = Vec(h.tvec);
  o["fingertips_2d"] = Points(h.fingertips_2d);
  o["fingertips_3d"] = Points(h.fingertips_3d);
  o["palm_2d"] = Point(h.palm_2d);
}

void HandExtras(const HandTruth& h, nlohmann::ordered_json* out) {
  nlohmann::ordered_json& o = *out;
  o["side"] = std::string(HandSideName(h.side));
  o["pose"] = h.pose;
  o["palm_3d"] = nlohmann::ordered_json::array({0.0, 0.0, 0.0});
  o["visible"] = Flags(h.visible);
  o["extended"] = Flags(h.extended);
  o["in_view"] = h.in_view;
}

}  // namespace

void SynthParams::CheckConsistency(const std::string& section) const {
  if (distance_min_mm > distance_max_mm)
    throw InputError("config: " + section + ".distance_min_mm must not exceed " + section +
                     ".distance_max_mm");
}

nlohmann::ordered_json TruthToJson(const FrameTruth& truth, const std::string& image) {
  nlohmann::ordered_json o;
  o["frame"] = truth.frame;
  o["image"] = image;
  const CameraIntrinsics& k = truth.intrinsics;
  o["intrinsics"] = {{"fx", Round(k.fx)},   {"fy", Round(k.fy)},       {"cx", Round(k.cx)},
                     {"cy", Round(k.cy)},   {"width", k.width},        {"height", k.height}};
  const HandTruth& main = truth.hands.front();
  HandFields(main, &o);
  o["gesture"] = NameOrNull(truth.gesture);
  if (truth.marker) {
    const MarkerTruth& m = *truth.marker;
    o["marker"] = {{"id", m.id},
                   {"size_mm", Round(m.size_mm)},
                   {"rvec", Vec(m.rvec)},
                   {"tvec", Vec(m.tvec)},
                   {"corners_2d", Points(m.corners_2d)}};
  } else {
    o["marker"] = nullptr;
  }
  o["t"] = Round(truth.t);
  HandExtras(main, &o);
  o["skin_tone"] = truth.skin_tone;
  o["noise_sigma"] = Round(truth.noise_sigma);
  o["blur_px"] = Round(truth.blur_px);
  o["jpeg_quality"] = truth.jpeg_quality;
  nlohmann::ordered_json hands = nlohmann::ordered_json::array();
  for (const HandTruth& h : truth.hands) {
    nlohmann::ordered_json entry;
    HandFields(h, &entry);
    entry["gesture"] = NameOrNull(h.gesture);
    HandExtras(h, &entry);
    hands.push_back(entry);
  }
  o["hands"] = hands;
  return o;
}

cv::Vec3d SkinAlbedo(int type) {
  // sRGB skin reflectances by Fitzpatrick type, light (I) to deep (VI), decoded to
  // linear RGB for the material's base colour.
  static const cv::Vec3d kSrgb[6] = {{0.96, 0.82, 0.72}, {0.91, 0.71, 0.58}, {0.82, 0.60, 0.45},
                                     {0.69, 0.48, 0.33}, {0.50, 0.32, 0.21}, {0.30, 0.19, 0.13}};
  const cv::Vec3d& s = kSrgb[std::clamp(type, 1, 6) - 1];
  cv::Vec3d linear;
  for (int c = 0; c < 3; ++c)
    linear[c] = s[c] <= 0.04045 ? s[c] / 12.92 : std::pow((s[c] + 0.055) / 1.055, 2.4);
  return linear;
}

}  // namespace handar
