// The hands as depth for the renderer (Renderer::SetOccluder), so a hand nearer to the
// camera than the model hides it. Each hand pixel gets a distance from what the pipeline
// knows:
//  - the marker hand lies on the skin of the outstretched hand model in its pose
//    (synth/palm_relief.h; without one, on the palm plane at the skin), `palm_behind_mm`
//    behind it so the model standing on the palm is never hidden by it. A finger of the
//    model with no skin along it in the image is taken as curled up over the palm: the
//    marker pixels within `curl_reach` finger lengths of its knuckle are
//    `curled_height_mm` above the palm's skin;
//  - any other hand is a plane facing the camera at the distance its palm radius gives:
//    f * R_mm / R_px, with R_mm measured on the marker hand (the same person's hands are
//    alike) and smoothed over frames. So is a hand where the marker should be whose palm
//    is more than `nearer_ratio` times as wide as the marker's (the widest seen while its
//    pose was measured, fading slowly) and lies over the marker's palm: another hand in
//    front of it has joined it or covers it. When both are one region, the pixels within `split_reach` palm radii of
//    the wider palm are that hand's, the rest the marker's.
// Coverage is 255 inside the hands and falls off over `soft_edge_px` at their borders.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/params.h"
#include "core/types.h"
#include "synth/palm_relief.h"
#include "vision/camera_model.h"

namespace handar {

struct HandOccluderParams {
  bool enabled = true;
  double palm_behind_mm = 1;
  double curled_height_mm = 35;
  double curl_reach = 0.25;       // a curl's radius, in finger lengths
  double palm_radius_mm = 38;     // until the marker hand has been measured
  double radius_smoothing = 0.1;  // weight of each frame's palm radius measurement
  double nearer_ratio = 1.4;
  double radius_decay = 0.99;     // the marker's widest palm fades this much a frame
  double split_reach = 1.5;       // palm radii of a wider hand joined to the marker
  int soft_edge_px = 2;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("enabled", self.enabled, "hide the model behind hands nearer to the camera");
    v("palm_behind_mm", self.palm_behind_mm, RealRange{0, 50},
      "the marker hand's depth this far behind its skin, mm");
    v("curled_height_mm", self.curled_height_mm, RealRange{0, 200},
      "a curled marker finger this far above the palm's skin, mm");
    v("curl_reach", self.curl_reach, RealRange{0, 2},
      "radius of a curled finger around its knuckle, in finger lengths");
    v("palm_radius_mm", self.palm_radius_mm, RealRange{5, 200},
      "palm radius of a hand before the marker hand is measured, mm");
    v("radius_smoothing", self.radius_smoothing, RealRange{0, 1},
      "weight of each frame's palm radius measurement");
    v("nearer_ratio", self.nearer_ratio, RealRange{1, 10},
      "a hand where the marker should be, this many times as wide as it, is a nearer hand");
    v("radius_decay", self.radius_decay, RealRange{0, 1},
      "the marker's widest palm radius seen fades by this factor a frame");
    v("split_reach", self.split_reach, RealRange{0, 10},
      "a wider hand joined to the marker: its pixels within this many of its palm radii");
    v("soft_edge_px", self.soft_edge_px, IntRange{0, 10}, "width of the soft border, px");
  }
};

class HandOccluder {
 public:
  explicit HandOccluder(const HandOccluderParams& params = HandOccluderParams(),
                        PalmRelief relief = PalmRelief());

  // The marker hand's pose: hand frame (mm, z out of the palm) → camera (mm), and the
  // palm's skin `surface_mm` above the frame's origin: the heights above are from there.
  struct Plane {
    cv::Vec3d rvec, tvec;
    double surface_mm = 0;
    bool measured = true;  // this frame's pose (tracked), not one held from before
  };

  // From the hands' contours (frame coordinates). `marker`: one of `hands` or null;
  // `plane`: its pose when one is drawn. The hand under the pose's palm centre is taken
  // as the marker, where the model stands, else `marker`, unless it is too wide to be it.
  void Build(const std::vector<Hand>& hands, const Hand* marker, const std::optional<Plane>& plane,
             const CameraModel& camera);
  // From the hands' regions: `regions[i]` (CV_8U of the frame's size, non-zero on the
  // hand) belongs to `hands[i]`.
  void Build(const std::vector<const Hand*>& hands, const std::vector<cv::Mat>& regions,
             const Hand* marker, const std::optional<Plane>& plane, const CameraModel& camera);

  // Distance along the optical axis (mm, CV_32F, 0 off the hands) and coverage (CV_8U),
  // of the camera's image size.
  const cv::Mat& depth() const { return depth_; }
  const cv::Mat& coverage() const { return coverage_; }
  bool enabled() const { return params_.enabled; }
  // The palm radius in use for hands without a plane, mm.
  double palm_radius_mm() const { return radius_mm_; }

 private:
  void Fill(const std::vector<const Hand*>& hands, const Hand* marker,
            const std::optional<Plane>& plane, const CameraModel& camera);
  void FillOnPlane(int label, const cv::Rect& box, const Plane& plane, const CameraModel& camera);
  // Pixels of `label` within `reach` of `centre` (all when reach < 0) at `distance`.
  void FillFacing(int label, const cv::Rect& box, float distance, cv::Point2f centre = {},
                  float reach = -1);

  HandOccluderParams params_;
  PalmRelief relief_;
  double radius_mm_;
  float marker_radius_px_ = 0;  // the marker's widest palm while measured, fading
  cv::Mat labels_, depth_, coverage_, soft_;
  std::vector<const Hand*> pointers_;
  std::vector<cv::Rect> boxes_;  // each hand's pixels, in the frame
  struct Curl {                  // a curled finger: marker pixels this near are on it
    cv::Point2f centre;
    float radius2;
  };
  std::vector<Curl> curls_;
};

}  // namespace handar
