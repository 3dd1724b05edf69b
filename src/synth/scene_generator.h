// Synthetic scenes with exact ground truth: the bundled rigged hands, posed from the
// named-pose library (synth/hand_pose.h), rendered off-screen over real background
// photos, with the camera, skin tone, light, motion and image degradations drawn from
// a seed. Every accuracy figure of the vision stages is measured on these frames.
//
// Determinism: everything a frame shows is a function of (params, seed, frame index)
// alone, so frames can be rendered in any order and a run is byte-identical to another
// with the same seed (llvmpipe is pinned to one thread by the OSMesa context).
//
// Sequences (SynthParams::sequence):
//  smooth     the hand drifts along a smooth random trajectory (periods of 4-12 s);
//  static     the same pose on every frame (only sensor noise changes: jitter tests);
//  fast       the smooth trajectory three and a half times faster, with motion blur;
//  flip       the hand turns about its finger axis, palm → back → palm, every 4 s;
//  leave      the hand slides out of the image to the right and comes back, every 5 s;
//  two-hands  the left marker hand and the right gesture hand side by side;
//  in-front   the left marker hand near the image's middle and the right hand, at about
//             60 % of its distance, sweeping across in front of it every 4 s.
// Without a gesture the hand is the outstretched LEFT hand, the AR marker. With
// gesture = a command name (zoom_in, zoom_out, rotate_x, rotate_y, rotate_z) it is the
// RIGHT hand in that shape; with gesture = "none" the right hand changes every 1.5 s
// between shapes that are no command (relaxed, four_fingers, thumb_up, little_finger),
// labelled null; with gesture = "cycle" it changes every 1.5 s from one command's shape to
// another's (never the same twice in a row), labelled once the 0.3 s blend is done.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"
#include "render/camera.h"

namespace handar {

struct SynthParams {
  int width = 640, height = 480;
  std::string sequence = "smooth";
  std::string gesture;  // empty: the marker hand; a command name; "none"
  bool marker = false;  // an ArUco marker fixed in the left hand's frame
  int skin_tone = 0;    // Fitzpatrick type 1-6; 0: drawn from the seed
  double distance_min_mm = 250, distance_max_mm = 700;  // palm centre to camera
  double tilt_max_deg = 45;      // out-of-plane rotation about the image axes
  double inplane_max_deg = 180;  // in-plane angle from fingers-up, either way
  double fps = 30;
  double noise_max = 4;           // largest sensor noise sigma, grey levels
  double motion_blur = 0.5;       // exposure as a fraction of the frame interval
  double jpeg_probability = 0.5;  // share of frames that pass through JPEG
  int jpeg_quality_min = 60;      // JPEG quality drawn in [jpeg_quality_min, 95]
  bool forearm = true;            // a forearm from the wrist (rigid in the hand frame)
  int marker_id = 7;              // DICT_4X4_50
  double marker_size_mm = 50;
  // Background photos (paths); empty: the bundled ones in assets/backgrounds. Not in
  // the config file: paths are given on the command line.
  std::vector<std::string> backgrounds;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("width", self.width, IntRange{32, 4096}, "frame width, px");
    v("height", self.height, IntRange{32, 4096}, "frame height, px");
    v("sequence", self.sequence, Choices{"smooth", "static", "fast", "flip", "leave", "two-hands", "in-front"},
      "kind of motion");
    v("gesture", self.gesture,
      Choices{"", "none", "cycle", "zoom_in", "zoom_out", "rotate_x", "rotate_y", "rotate_z"},
      "right-hand gesture to show (cycle: one command after another); empty: the "
      "outstretched left marker hand");
    v("marker", self.marker, "add an ArUco marker fixed in the left hand's frame");
    v("skin_tone", self.skin_tone, IntRange{0, 6}, "Fitzpatrick type 1-6, 0: from the seed");
    v("distance_min_mm", self.distance_min_mm, RealRange{50, 5000}, "nearest palm distance, mm");
    v("distance_max_mm", self.distance_max_mm, RealRange{50, 5000}, "farthest palm distance, mm");
    v("tilt_max_deg", self.tilt_max_deg, RealRange{0, 80}, "largest out-of-plane tilt, degrees");
    v("inplane_max_deg", self.inplane_max_deg, RealRange{0, 180}, "largest in-plane angle, deg");
    v("fps", self.fps, RealRange{1, 1000}, "frame rate of the sequence");
    v("noise_max", self.noise_max, RealRange{0, 50}, "largest sensor noise sigma, grey levels");
    v("motion_blur", self.motion_blur, RealRange{0, 1}, "exposure / frame interval");
    v("jpeg_probability", self.jpeg_probability, RealRange{0, 1},
      "share of JPEG-compressed frames");
    v("jpeg_quality_min", self.jpeg_quality_min, IntRange{10, 95}, "lowest JPEG quality");
    v("forearm", self.forearm, "draw a forearm from the wrist");
    v("marker_id", self.marker_id, IntRange{0, 49}, "ArUco DICT_4X4_50 id");
    v("marker_size_mm", self.marker_size_mm, RealRange{5, 500}, "ArUco marker side, mm");
  }
  void CheckConsistency(const std::string& section) const;
};

// One hand's truth. Pose: x_camera = R(rvec) x_hand + tvec, hand frame in mm
// (synth/hand_pose.h), camera frame in mm.
struct HandTruth {
  HandSide side = HandSide::kLeft;
  std::string pose;     // named pose (the target of a transition)
  std::string gesture;  // command name; empty: null
  cv::Vec3d rvec, tvec;
  std::array<cv::Point3d, 5> fingertips_3d;  // hand frame, mm, thumb→little
  std::array<cv::Point2d, 5> fingertips_2d;  // image px (OpenCV convention)
  std::array<bool, 5> extended{};            // the finger is held out (IsExtended)
  std::array<bool, 5> visible{};             // inside the image and not hidden
  cv::Point2d palm_2d;                       // the hand frame's origin in the image
  bool in_view = false;                      // some of the hand is in the image
};

// The ArUco marker: OpenCV's convention (origin at its centre, corners at
// (∓S/2, ±S/2, 0) from top-left clockwise), pose in the camera frame (mm).
struct MarkerTruth {
  int id = 0;
  double size_mm = 0;
  cv::Vec3d rvec, tvec;
  std::array<cv::Point2d, 4> corners_2d;
};

struct FrameTruth {
  int frame = 0;
  double t = 0;  // seconds
  CameraIntrinsics intrinsics;
  // hands[0] is the frame's main hand: the left marker hand, or the right gesture hand
  // when there is no marker hand. two-hands: the left hand, then the right one.
  std::vector<HandTruth> hands;
  std::string gesture;  // the gesture shown (right hand); empty: null
  std::optional<MarkerTruth> marker;
  int skin_tone = 0;  // Fitzpatrick type 1-6
  double noise_sigma = 0, blur_px = 0;
  int jpeg_quality = 0;  // 0: no JPEG
};

// The gt.jsonl line of `truth` (the contract of docs/architecture.md plus "pose", "side", "visible",
// "extended", "palm_3d", "t", "hands" and the degradations); `image` is the frame's path
// relative to the output folder.
nlohmann::ordered_json TruthToJson(const FrameTruth& truth, const std::string& image);

class SceneGenerator {
 public:
  // Validates `params` (InputError naming synth.<key>), loads the hands and the
  // backgrounds and draws the run's camera, background crop, skin tone and light.
  SceneGenerator(const SynthParams& params, uint64_t seed);
  ~SceneGenerator();
  SceneGenerator(const SceneGenerator&) = delete;
  SceneGenerator& operator=(const SceneGenerator&) = delete;

  // Renders frame `frame` (BGR8), its hand mask (CV_8UC1, 255 on the hands, before blur
  // and noise) and its ground truth. Any order; the same index gives the same result.
  void Render(int frame, cv::Mat* bgr, cv::Mat* mask, FrameTruth* truth);
  // Each hand of frame `frame` drawn alone (with its forearm): its distance along the
  // optical axis (mm, CV_32F, 0 off the hand), in the order of FrameTruth::hands. Leaves
  // the frame of the next Render call unchanged.
  void RenderHandDepths(int frame, std::vector<cv::Mat>* depths);

  const CameraIntrinsics& camera() const;
  // The photo behind the scene, and a box of its pixels where the frame shows it (the
  // run's crop, scale and mirroring).
  const std::string& background_photo() const;
  cv::Rect2d PhotoToFrame(const cv::Rect2d& box) const;
  // Boxes of photo pixels at least half inside the frame, in the frame, clipped.
  std::vector<cv::Rect> PhotoBoxesInFrame(const std::vector<cv::Rect>& boxes) const;
  const SynthParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Linear-RGB albedo of Fitzpatrick skin type `type` (1-6) before per-run variation.
cv::Vec3d SkinAlbedo(int type);

}  // namespace handar
