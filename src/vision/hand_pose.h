// Pose of the hand frame from the fingertips (004 section 3.3, eq. 6-7: P = K[R|t] from
// the tracked fingertips and the hand model). The five tips and the palm centre lie
// nearly in one plane, so each candidate pose starts from both planar solutions on the
// model's best-fit plane (vision/planar_pose.h: IPPE, the plane and its mirror); each is
// refined by Levenberg-Marquardt on the true 3D model. Candidates are scored by MSAC (squared
// reprojection errors, each capped at the inlier threshold); two that score alike are told apart by
// closeness to the previous pose. A wrong fingertip is found by leaving points out (at most two,
// never below four) when some point fits worse than clean_px. Fewer than four good points, a pose
// behind the camera or out of range, or a poor fit: not tracked, never a wild pose.
//
// The palm/back flip: with the fingers named, the correspondences fix which side faces
// the camera, so a hand showing its back gets the true pose with z away from the
// camera, not a mirrored one. When four or five tips come in angular order without
// names, both directions (and for four, thumb or little finger missing) are tried and
// the one that fits best (near ties: the side the identity stage reports) is kept. Named
// tips that do not all fit cleanly get the same orderings tried, and one replaces the
// names when it fits clearly better: the identity stage names a hand seen from its other
// side the wrong way round, and shifts the names past a hidden finger (measured on the
// synthetic flip sequence). A tip on the image border is a finger cut by the edge: unused.
//
// The palm centre only stands in for a missing fingertip: the distance-transform centre
// drifts from the projection of the model's palm centre as the hand tilts.
//
// The output pose passes PoseFilter (constant-velocity prediction, gain driven by the
// pixel discrepancy of prediction and measurement), reset after a loss of more than
// max_lost_frames.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/types.h"
#include "vision/camera_model.h"
#include "vision/hand_model.h"
#include "vision/pose_filter.h"

namespace handar {

struct HandPoseParams {
  double inlier_px = 8;           // a point farther than this from its projection is an outlier
  double clean_px = 3;            // all points this close: no outlier search
  double max_rms_px = 8;          // a pose whose inliers fit worse than this is not tracked
  int max_outliers = 2;           // points that may be left out (never below four)
  double border_px = 2;           // a tip this close to the image edge is a cut finger
  bool use_palm_center = true;    // the palm centre stands in for a missing fingertip
  double ambiguity_ratio = 1.6;   // two solutions within this error ratio: the prior decides
  double min_distance_mm = 80;    // hand closer than this to the camera: not a pose
  double max_distance_mm = 5000;  // ... or farther than this
  int max_lost_frames = 5;        // frames without a pose before filter and prior reset
  bool smooth = true;             // PoseFilter on the output pose
  // Measured on synthetic scenes (make eval-pose and the static sequence): the still hand's
  // anchor within 0.3 px RMS, a steadily moving one predicted rather than trailed.
  double filter_min_cutoff_hz = 1.0;  // cut-off for a pose the prediction explains
  double filter_beta_per_px2 = 0.3;   // cut-off growth per squared pixel of discrepancy
  bool filter_predict = true;         // constant-velocity prediction of the pose
  std::string marker_side = "left";   // the hand that is the marker

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("inlier_px", self.inlier_px, RealRange{0.1, 1000},
      "reprojection distance beyond which a point is an outlier, px");
    v("clean_px", self.clean_px, RealRange{0.01, 1000},
      "every point within this of its projection: no search for a wrong one, px");
    v("max_rms_px", self.max_rms_px, RealRange{0.1, 1000},
      "largest RMS reprojection error of the inliers for a tracked pose, px");
    v("max_outliers", self.max_outliers, IntRange{0, 2}, "points that may be left out as wrong");
    v("border_px", self.border_px, RealRange{0, 1000},
      "a fingertip this close to the image edge is where a finger leaves the image, px");
    v("use_palm_center", self.use_palm_center,
      "the palm centre is a correspondence when fewer than five fingertips are seen");
    v("ambiguity_ratio", self.ambiguity_ratio, RealRange{1, 100},
      "two planar solutions this close in error are told apart by the previous pose");
    v("min_distance_mm", self.min_distance_mm, RealRange{0, 1e6},
      "nearest hand distance that is a pose, mm");
    v("max_distance_mm", self.max_distance_mm, RealRange{1, 1e7},
      "farthest hand distance that is a pose, mm");
    v("max_lost_frames", self.max_lost_frames, IntRange{0, 100000},
      "frames without a pose before the filter and the prior reset");
    v("smooth", self.smooth, "filter the output pose over frames");
    v("filter_min_cutoff_hz", self.filter_min_cutoff_hz, RealRange{0.01, 1000},
      "pose filter cut-off when the prediction explains the measured pose, Hz");
    v("filter_beta_per_px2", self.filter_beta_per_px2, RealRange{0, 1000},
      "pose filter cut-off growth per squared pixel between predicted and measured pose");
    v("filter_predict", self.filter_predict,
      "pose filter carries the pose forward by its velocity (else a plain low-pass)");
    v("marker_side", self.marker_side, Choices{"left", "right"}, "the hand used as the marker");
  }
  void CheckConsistency(const std::string& section) const;
};

// Index of the palm centre among the correspondences; 0-4 are the fingertips.
inline constexpr int kPalmPoint = 5;
inline constexpr int kPosePoints = 6;

// What the pose is computed from, in input-image pixels.
struct PoseObservation {
  std::array<cv::Point2f, kPosePoints> points{};  // thumb→little, then the palm centre
  std::array<bool, kPosePoints> present{};
  // False when four or five tips are in angular order (slots 0..n-1) but unnamed.
  bool order_known = true;
  int facing_hint = 0;  // +1 palm toward the camera, -1 back, 0 unknown (identity stage)
};

// The observation of `hand`: named tips at their finger's slot; four or five unnamed
// tips in their angular order (order_known false). The facing hint comes from the side the
// identity stage gave (it assumes `identity_palm_faces_camera`) against the marker side.
PoseObservation ObservationFromHand(const Hand& hand, HandSide marker_side,
                                    bool identity_palm_faces_camera);

// Levenberg-Marquardt on the reprojection error of n points (model points → normalised,
// undistorted image coordinates) with the analytic Jacobian of the pinhole projection; the
// rotation is updated on the left by the exponential of a small rotation vector. Refines
// rotation and translation in place and returns the final sum of squared residuals (in
// normalised units). A step that would put a point behind the camera is refused.
// Allocation-free; n is at most kPosePoints.
double RefinePoseLM(const Eigen::Vector3d* object, const Eigen::Vector2d* image, int n,
                    int max_iterations, Eigen::Matrix3d* rotation, Eigen::Vector3d* translation);

enum class PoseStatus { kTracked, kTooFewPoints, kPoorFit, kOutOfRange };
std::string_view PoseStatusName(PoseStatus status);

struct HandPose {
  bool tracked = false;
  PoseStatus status = PoseStatus::kTooFewPoints;
  cv::Vec3d rvec, tvec;          // hand frame (mm) → camera, filtered
  cv::Vec3d raw_rvec, raw_tvec;  // this frame's solution before the filter
  double reproj_px = 0;          // RMS reprojection error of the inliers (raw pose), px
  int inliers = 0;
  std::array<bool, kPosePoints> inlier{};
  bool palm_faces_camera = false;  // the hand frame's z points toward the camera
  bool found = false;              // first tracked frame after a loss (or the first ever)
  bool lost = false;               // first untracked frame after tracking
};

class HandPoseEstimator {
 public:
  HandPoseEstimator(const HandPoseParams& params, const HandModel& model,
                    const CameraModel& camera);

  // One frame at time t (seconds, increasing).
  void Process(double t, const PoseObservation& observation, HandPose* pose);
  void Reset();

  // Pixel positions of the model's points (thumb→little, palm centre) under a pose.
  void Project(const cv::Vec3d& rvec, const cv::Vec3d& tvec,
               std::array<cv::Point2f, kPosePoints>* pixels) const;

 private:
  struct Candidate {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    std::array<double, kPosePoints> error_px{};  // per point, over every present point
    int inliers = 0;                             // points within inlier_px
    int clean = 0;                               // points within clean_px
    double rms_px = 1e300;                       // over inliers
    double cost = 1e300;  // sum of squared errors, each capped at inlier_px^2 (MSAC)
    bool valid = false;
  };
  // Solves with the points of `use`; fills the best of the two planar solutions.
  bool SolveSubset(const std::array<bool, kPosePoints>& use, Candidate* best);
  void Score(Candidate* c) const;
  bool Better(const Candidate& a, const Candidate& b) const;  // a preferred over b
  bool SolveWithOutliers(Candidate* result);
  // The named order, and when it does not fit cleanly (or there are no names) the other
  // orderings of the tips along the hand; the chosen one is left in present_/normalized_.
  bool SolveOrderings(const PoseObservation& observation, int tips, Candidate* best);
  void Filter(double t, const Candidate& c, HandPose* pose);

  HandPoseParams params_;
  std::array<Eigen::Vector3d, kPosePoints> model_points_;
  CameraModel camera_;
  // This frame's normalised (undistorted) observations.
  std::array<Eigen::Vector2d, kPosePoints> normalized_{};
  std::array<bool, kPosePoints> present_{};
  std::vector<cv::Point2f> pixel_buffer_, undistorted_buffer_;
  bool has_distortion_ = false;
  cv::Matx33d inverse_camera_matrix_;
  // Temporal state.
  bool has_prior_ = false;
  Eigen::Quaterniond prior_rotation_;
  int lost_frames_ = 0;
  bool was_tracked_ = false;
  PoseFilter filter_;
};

}  // namespace handar
