// Touches from residual heat (Kurz 000) beyond the single-image detector of 4.2, for the
// limits the paper lists in 5.2.1 and 7:
// - prints are regions of temperature contrast against the surface, warm or cold (a
//   cold fingertip leaves a print colder than the surface), sized and shaped like a
//   fingerprint (0.32-1.54 cm^2 at half their peak, roughly round), apart from the hand;
// - touch vs hover / occlusion from the short temperature history of 4.1: a print is a
//   touch only where the hand was a moment ago, and only if it holds a large enough share
//   of the occluding finger's contrast (a hovering finger barely warms the surface);
// - a residual-heat memory in surface coordinates keeps every print seen, so prints
//   present when the sequence starts and prints already reported are not reported
//   (again), while a print at a remembered place that comes back from under the hand
//   clearly stronger than remembered is a new touch there;
// - several prints far enough apart are several touches;
// - a touch is confirmed on two consecutive frames (hysteresis: reported above
//   report_contrast_c, forgotten once gone), so the delay after release is the time the
//   finger takes to uncover the print plus one frame.
// Per frame the detector allocates nothing once it has seen a frame of that size.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "core/params.h"
#include "thermal/box_blur.h"
#include "thermal/contrast_components.h"

namespace handar {

struct TouchDetectorParams {
  double min_contrast_c = 0.3;      // |T - surface| that makes a region, K (3x3 mean)
  double report_contrast_c = 0.45;  // a print weaker than this is not reported
  double min_area_cm2 = 0.32;       // Kurz 4.2
  double max_area_cm2 = 1.54;
  int border_px = 10;              // Kurz 4.2
  double min_inertia_ratio = 0.3;  // roundness: smaller over larger second moment
  int hand_clearance_px = 2;       // a print this near the hand is not measured yet
  double max_since_hand_s = 0.75;  // a touch print appears this soon after the hand left
  double min_hand_ratio = 0.12;    // print contrast / occluding finger contrast
  int confirm_frames = 2;
  double match_mm = 6;         // same print in the memory
  double refresh_ratio = 1.3;  // a remembered print this much stronger is a new touch
  double refresh_margin_c = 0.3;
  double forget_s = 1.0;  // a print unseen (and not under the hand) this long is dropped
  bool cold_prints = true;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("min_contrast_c", self.min_contrast_c, RealRange{0.01, 50}, "contrast of a region, K");
    v("report_contrast_c", self.report_contrast_c, RealRange{0.01, 50},
      "least contrast of a reported print, K");
    v("min_area_cm2", self.min_area_cm2, RealRange{0.01, 100}, "smallest print area");
    v("max_area_cm2", self.max_area_cm2, RealRange{0.01, 100}, "largest print area");
    v("border_px", self.border_px, IntRange{0, 1000}, "prints nearer the border are ignored");
    v("min_inertia_ratio", self.min_inertia_ratio, RealRange{0, 1}, "roundness of a print");
    v("hand_clearance_px", self.hand_clearance_px, IntRange{0, 50},
      "prints this near the hand wait");
    v("max_since_hand_s", self.max_since_hand_s, RealRange{0.01, 60},
      "a touch print appears within this time of the hand leaving");
    v("min_hand_ratio", self.min_hand_ratio, RealRange{0, 1},
      "least print contrast relative to the occluding finger's");
    v("confirm_frames", self.confirm_frames, IntRange{1, 100}, "frames that confirm a print");
    v("match_mm", self.match_mm, RealRange{0.1, 100}, "distance of the same print, mm");
    v("refresh_ratio", self.refresh_ratio, RealRange{1, 100},
      "a remembered print this much stronger is a new touch");
    v("refresh_margin_c", self.refresh_margin_c, RealRange{0, 50}, "and by at least this, K");
    v("forget_s", self.forget_s, RealRange{0.01, 3600}, "unseen prints are dropped after this");
    v("cold_prints", self.cold_prints, "detect prints colder than the surface (cold fingers)");
  }
  void CheckConsistency(const std::string& section) const;
};

struct TouchEvent {
  int64_t frame = 0;
  double t = 0;
  cv::Point2f px;          // thermal image position of the print
  cv::Point2d surface_mm;  // the same in surface coordinates
  float radius_px = 0;
  float contrast_c = 0;  // negative for a cold print
};

class TouchDetector {
 public:
  static constexpr int kMaxPrints = 32;

  // mm_per_px: the surface scale used when no surface pose is given.
  TouchDetector(const TouchDetectorParams& params, double mm_per_px);

  // frame: CV_16UC1 centikelvin at time t. New touches of this frame go to `events`.
  void Process(const cv::Mat& frame, double t, int64_t index, std::vector<TouchEvent>* events);
  // The same with the thermal-image-to-surface map of this frame (surface mm), for a
  // moving camera.
  void Process(const cv::Mat& frame, double t, int64_t index, const cv::Matx23d& image_to_surface,
               std::vector<TouchEvent>* events);

 private:
  enum class PrintState { kMemory, kCandidate, kReported };
  struct Print {
    cv::Point2d surface_mm;
    cv::Point2f px;
    float contrast = 0;        // signed, last seen
    float first_contrast = 0;  // when it became a candidate
    double last_seen = 0;
    int frames = 0;  // consecutive candidate frames
    PrintState state = PrintState::kMemory;
  };
  struct Observation {
    cv::Point2f px;
    cv::Point2d surface_mm;
    float contrast = 0, radius_px = 0;
    bool after_hand = false;  // the hand was here a moment ago, with enough contrast ratio
    double hand_time = -1e9;  // when the hand last covered the centre
  };

  void Prepare(const cv::Mat& frame);
  float SurfaceTemperature(const cv::Mat& frame);
  void MarkHand(double t);
  bool Measure(const ContrastComponent& component, const cv::Matx23d& to_surface, double t,
               Observation* observation) const;
  void Update(const Observation& observation, double t, int64_t index,
              std::vector<TouchEvent>* events);
  void Forget(double t);

  TouchDetectorParams params_;
  double mm_per_px_;
  cv::Mat contrast_raw_, contrast_;    // K, CV_32F
  cv::Mat hand_, near_hand_;           // CV_8U
  cv::Mat hand_time_, hand_contrast_;  // CV_32F: when each pixel last showed the hand, and how
  cv::Mat dilate_buffer_;  // SquareDilate's pass along rows
  BoxBlur3 blur_;
  std::vector<int> histogram_;
  ContrastComponents labeller_;
  std::vector<ContrastComponent> components_;
  std::vector<Print> prints_;
  std::vector<Observation> observations_;
  double time_origin_ = 0;
  bool started_ = false;
};

}  // namespace handar
