#include "app/pose_pipeline.h"

#include <cmath>

#include "app/json_out.h"
#include "vision/camera_model.h"

namespace handar {

HandSide MarkerSide(const Config& config) {
  return config.pose.marker_side == "left" ? HandSide::kLeft : HandSide::kRight;
}

const Hand* FindMarkerHand(const std::vector<Hand>& hands, HandSide marker_side) {
  for (const Hand& hand : hands)
    if (hand.side == marker_side) return &hand;
  // A lone hand whose side is unknown is the marker only if it could start a pose (four
  // fingertips and the palm); one of fewer fingers is the other hand making a gesture.
  if (hands.size() != 1 || hands.front().side != HandSide::kUnknown) return nullptr;
  return hands.front().fingertips.size() >= 4 ? &hands.front() : nullptr;
}

const Hand* FollowMarkerHand(const std::vector<Hand>& hands, cv::Point2f last_palm,
                             float last_radius) {
  const Hand* nearest = nullptr;
  float best = last_radius;
  for (const Hand& hand : hands) {
    const cv::Point2f d = hand.palm_center - last_palm;
    const float distance = std::hypot(d.x, d.y);
    if (distance < best) best = distance, nearest = &hand;
  }
  return nearest;
}

MarkerPosePipeline::MarkerPosePipeline(const Config& config, const HandModel& model,
                                       const CameraModel& camera, bool track)
    : config_(config),
      camera_(camera),
      track_(track),
      marker_side_(MarkerSide(config)),
      extractor_(config.features),
      estimator_(config.pose, model, camera) {}

void MarkerPosePipeline::Process(const cv::Mat& frame, double t, const std::string& origin) {
  CheckFrameSize(camera_, frame.size(), origin);
  extractor_.Process(frame, &hands_, track_);
  // The estimator filters the pose itself, so the tips go in unfiltered (one lag, not two).
  if (!track_) estimator_.Reset();
  marker_ = track_ && had_marker_ ? FollowMarkerHand(hands_, last_palm_, last_radius_) : nullptr;
  // A followed hand keeps its role while its pose is drawn; until then, a hand whose thumb
  // shows it to be the other side gives the role up.
  if (marker_ && !pose_.drawn() && marker_->side != HandSide::kUnknown &&
      marker_->side != marker_side_ && marker_->side_confidence >= 1)
    marker_ = nullptr;
  if (!marker_) {
    marker_ = FindMarkerHand(hands_, marker_side_);
    // A hand not followed, with no pose drawn, that holds out fewer fingertips than a pose
    // starts from (four and the palm) does not become the marker: it is a hand making a
    // gesture, or a patch of the room. (A followed marker that curls its fingers keeps
    // its role.)
    if (marker_ && !pose_.drawn() && marker_->fingertips.size() < 4) marker_ = nullptr;
  }
  had_marker_ = marker_ != nullptr;
  if (marker_) last_palm_ = marker_->palm_center, last_radius_ = marker_->palm_radius;
  PoseObservation observation;
  if (marker_)
    observation =
        ObservationFromHand(*marker_, marker_side_, config_.features.identity.palm_faces_camera);
  if (marker_) observation.depth = extractor_.Depth(static_cast<int>(marker_ - hands_.data()));
  estimator_.Process(t, observation, &pose_);
  // Five fingertips that fit the hand model at once: this hand's colour is learned.
  bool five = pose_.tracked() && pose_.reproj_px <= config_.features.colour.confirm_rms_px;
  for (int i = 0; i < 5; ++i) five = five && pose_.inlier[i];
  if (track_ && marker_ && five) extractor_.ConfirmHand(static_cast<int>(marker_ - hands_.data()));
}

nlohmann::ordered_json PoseJson(int64_t frame, double t, const HandPose& pose, const Hand* hand) {
  const auto vec = [](const cv::Vec3d& v, double step) {
    return nlohmann::ordered_json{RoundTo(v[0], step), RoundTo(v[1], step), RoundTo(v[2], step)};
  };
  nlohmann::ordered_json tips = nlohmann::ordered_json::array();
  if (hand)
    for (const Fingertip& tip : hand->fingertips) tips.push_back(PointJson(tip.position));
  nlohmann::ordered_json line = {{"frame", frame},
                                 {"t", RoundTo(t, 0.0001)},
                                 {"tracked", pose.tracked()},
                                 {"state", std::string(PoseStateName(pose.state))},
                                 {"confidence", RoundTo(pose.confidence, 0.001)}};
  const nlohmann::ordered_json null(nullptr);
  line["rvec"] = pose.drawn() ? vec(pose.rvec, 1e-5) : null;
  line["tvec"] = pose.drawn() ? vec(pose.tvec, 0.01) : null;
  line["reproj_px"] = pose.tracked() ? nlohmann::ordered_json(RoundTo(pose.reproj_px, 0.001)) : null;
  line["fingertips"] = tips;
  line["palm_faces_camera"] = pose.drawn() ? nlohmann::ordered_json(pose.palm_faces_camera) : null;
  line["inliers"] = pose.inliers;
  line["status"] = std::string(PoseStatusName(pose.status));
  return line;
}

}  // namespace handar
