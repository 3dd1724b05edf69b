// A simulated thermal sequence: a camera looking down at a surface of one material while
// a hand comes in, touches (or only hovers over) it, dwells and leaves (Kurz 000, 4.1 and
// 5.1). The surface field comes from ThermalSurface; the hand occludes the surface at
// skin temperature while it is in view; the camera adds optics blur, small motion,
// sensor noise and optionally the 8-bit discretisation over 25 degrees C of paper 3.1.
// Everything random is drawn from the seed, so a spec renders to the same frames every
// time. The spec carries its own ground truth.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "synth/thermal_material.h"
#include "synth/thermal_surface.h"

namespace handar {

// A fingerprint left before the sequence starts (e.g. while the sample was placed).
struct PriorPrint {
  cv::Point2d surface_mm;
  double age_s = 10;  // from release to the first frame
  double dwell_s = 0.5;
  double finger_c = 32;
  double radius_mm = 5;
};

enum class DistractorKind { kNone, kSticker, kReflection };

// A numbering sticker (its emissivity differs from the surface's, so it shows against a
// cold reflected sky) or a drifting warm reflection of the user on a glossy surface.
struct Distractor {
  DistractorKind kind = DistractorKind::kNone;
  cv::Point2d surface_mm;
  double radius_mm = 6;
  double emissivity = 0.95;   // sticker
  double reflection_c = 34;   // reflection: apparent source temperature
  double drift_mm_per_s = 3;  // reflection: how fast it slides
};

struct HandMotion {
  enum class Action { kNone, kTouch, kHover } action = Action::kTouch;
  cv::Point2d target_mm;      // where the finger pad lands (touch) or hovers
  double approach_angle = 0;  // direction the hand comes from, radians (0 = from +y)
  double t_enter = 0.5;       // the hand starts moving in, s
  double approach_s = 0.5;    // to above the target
  double descend_s = 0.1;     // down to the surface (or hover height)
  double dwell_s = 0.5;       // contact (or hover) time
  double leave_s = 0.5;       // back out of view
  double hover_height_mm = 15;
  double pad_radius_mm = 5.5;  // contact disc of the finger pad
  double finger_width_mm = 16;
  double finger_c = 32;  // fingertip
  double hand_c = 34;    // palm and the finger's base
  // Several fingers touching at once: offsets of further pads from the first, in mm.
  std::vector<cv::Point2d> extra_fingers_mm;
};

struct ThermalSceneSpec {
  std::string material = "paper";
  double ambient_c = 25;
  double reflected_c = 25;  // what the surface reflects: room walls indoors, the sky outdoors
  double fps = 96;
  int frames = 400;
  cv::Size image_size{160, 120};
  double mm_per_px = 2.0;
  double camera_jitter_px = 0.3;  // amplitude of the slow camera motion
  double noise_c = 0.05;          // temporal noise (NETD), K
  double fixed_pattern_c = 0.03;  // per-pixel offset, K
  double blur_px = 0.5;           // optics, Gaussian sigma
  bool quantize_8bit = false;     // 256 levels over 25 K (paper 3.1)
  double span_low_c = 0;          // lower end of the 8-bit span; 0 = ambient - 5
  uint64_t seed = 1;
  HandMotion hand;
  std::vector<PriorPrint> prior_prints;
  Distractor distractor;
};

// Ground truth of one touch, written beside the frames.
struct TouchTruth {
  cv::Point2d surface_mm;
  cv::Point2d px;                         // thermal image position at release
  double contact_start = 0, release = 0;  // s
  double radius_mm = 0;
};

nlohmann::ordered_json SpecToJson(const ThermalSceneSpec& spec);

// A deterministic random stream (SplitMix64) with uniform and normal draws that give the
// same numbers on every platform.
class SceneRandom {
 public:
  explicit SceneRandom(uint64_t seed) : state_(seed) {}
  uint64_t Next();
  double Uniform(double lo = 0, double hi = 1);
  double Normal(double mean = 0, double sigma = 1);

 private:
  uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0;
};

class ThermalSceneSimulator {
 public:
  explicit ThermalSceneSimulator(const ThermalSceneSpec& spec);

  // Renders the next frame as CV_16UC1 centikelvin; false after the last frame.
  bool Next(cv::Mat* centikelvin, double* t);
  // Touch ground truth (empty for hover / no-hand sequences).
  const std::vector<TouchTruth>& touches() const { return touches_; }
  // Image position of a surface point at time t (the camera moves slightly).
  cv::Point2d SurfaceToImage(cv::Point2d mm, double t) const;
  const ThermalSceneSpec& spec() const { return spec_; }

 private:
  struct FingerState {
    cv::Point2d pad_mm;  // contact disc centre projected to the surface
    double height_mm = 0;
  };
  void FingerAt(double t, int finger, FingerState* state) const;
  cv::Point2d Direction() const;
  void CollectExchanges(double t, std::vector<HeatExchangeDisc>* out) const;
  void SimulatePriorPrints();
  void RenderFrame(double t);
  // The hand as the camera sees it at one moment, projected onto the surface plane:
  // capsules with a temperature running from end a to end b.
  struct Capsule {
    cv::Point2d a, b;
    double radius = 0, temperature_a = 0, temperature_b = 0;
  };
  void ProjectHand(double t);
  // Apparent temperature of the scene at a surface-plane point (hand, sticker, surface).
  double ApparentTemperature(cv::Point2d mm, double t) const;
  bool HandTemperature(cv::Point2d mm, double* celsius) const;
  cv::Point2d ImageToSurface(cv::Point2d px, double t) const;
  ThermalSceneSpec spec_;
  ThermalMaterial material_;
  ThermalSurface surface_;
  cv::Point2d origin_mm_;  // surface position of the image centre at rest
  std::vector<double> motion_phase_;
  std::vector<TouchTruth> touches_;
  SceneRandom noise_;
  cv::Mat fixed_pattern_, celsius_, blurred_;
  std::vector<HeatExchangeDisc> exchanges_;
  std::vector<Capsule> hand_;  // this frame's
  cv::Rect2d hand_box_;
  int frame_ = 0;
};

// The whole ground-truth file: the spec plus touches, prior prints and the distractor in px.
nlohmann::ordered_json GroundTruthJson(const ThermalSceneSimulator& simulator);

}  // namespace handar
