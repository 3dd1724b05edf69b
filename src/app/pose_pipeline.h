// The marker hand's chain for one frame, shared by `pose`, `replay`, `detect
// --intrinsics` and `eval-pose`: hand features → the marker hand → HandPoseEstimator
// (which keeps the temporal state). Also the pose JSON line of docs/architecture.md.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "app/config.h"
#include "vision/hand_features.h"
#include "vision/hand_pose.h"

namespace handar {

class MarkerPosePipeline {
 public:
  // `track`: frames of one recording (temporal prior and filter); false for unrelated images.
  MarkerPosePipeline(const Config& config, const HandModel& model, const CameraModel& camera,
                     bool track);

  // frame: BGR8 of the calibrated size (InputError otherwise, naming `origin`).
  void Process(const cv::Mat& frame, double t, const std::string& origin);

  const HandPose& pose() const { return pose_; }
  const Hand* marker_hand() const { return marker_; }  // null when none was found
  HandSide marker_side() const { return marker_side_; }
  const std::vector<Hand>& hands() const { return hands_; }
  const HandPoseEstimator& estimator() const { return estimator_; }
  const HandFeatureExtractor& extractor() const { return extractor_; }

 private:
  Config config_;
  CameraModel camera_;
  bool track_;
  HandSide marker_side_;
  HandFeatureExtractor extractor_;
  HandPoseEstimator estimator_;
  std::vector<Hand> hands_;
  const Hand* marker_ = nullptr;
  HandPose pose_;
  // The last frame's marker hand (a sequence only): the hand found there again is the
  // marker, whatever side it is given, so a background patch named left cannot take over.
  bool had_marker_ = false;
  cv::Point2f last_palm_;
  float last_radius_ = 0;
};

// The side of the marker hand that `config` (pose.marker_side) names.
HandSide MarkerSide(const Config& config);
// The hand used as the marker: the one of `marker_side`; else a lone hand of unknown side
// that shows the four fingertips a pose can start from; else null (a lone hand of the
// other side, or of fewer fingers, is the gesture hand).
const Hand* FindMarkerHand(const std::vector<Hand>& hands, HandSide marker_side);
// The hand whose palm centre is nearest `last_palm` within `last_radius` px (the marker
// hand of the frame before, found again whatever side it is given now), else null.
const Hand* FollowMarkerHand(const std::vector<Hand>& hands, cv::Point2f last_palm,
                             float last_radius);

// {"frame","t","tracked","state","confidence","rvec","tvec","reproj_px","fingertips",
// "palm_faces_camera","inliers","status"}: rvec, tvec and palm_faces_camera are those of
// the drawn pose (tracked or held), null when lost; reproj_px is null when not tracked.
nlohmann::ordered_json PoseJson(int64_t frame, double t, const HandPose& pose, const Hand* hand);

}  // namespace handar
