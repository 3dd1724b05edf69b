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
// The anchor that never flips (docs/pose.md, steps 3-6): a candidate whose projected palm
// centre lies off the seen palm loses (the palm check); a measured pose that turns from
// the predicted rotation faster than a hand turns is not drawn, and with no recent pose a
// track starts only from five points whose mirrored solution fits clearly worse. A frame
// without a drawn measurement holds the last drawn pose for hold_s (state kHeld, fading),
// then lets go (kLost).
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

inline constexpr int kMaxAcquireFrames = 8;  // HandPoseParams::acquire_frames at most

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
  // The anchor that never flips: while a drawn pose is recent, a measured pose that turns
  // from it faster than a hand turns is not drawn; the last drawn pose is held instead for
  // at most hold_s. With no recent pose, one is drawn only from acquire_inliers points. A
  // refused pose that could start a track so and agrees with the one refused the frame
  // before restarts the track (gate_restart).
  bool gate = true;
  double max_turn_deg_per_s = 120;  // turn beyond the predicted one (sequences: at most 162)
  double turn_slack_deg = 6;        // a turn any frame may show (detector scatter)
  double hold_s = 0.3;              // the last drawn pose is held this long, s
  bool gate_predict = true;         // the gate measures the turn from the predicted rotation
  bool gate_restart = true;         // two agreeing refused fits that could start a track do
  int acquire_inliers = 5;          // points a pose needs with no recent pose to follow
  double acquire_mirror_ratio = 0.1;  // ... and at most this mirror_ratio (HandPose) when
  double acquire_mirror_deg = 10;     // the mirrored pose turns more than this from it
  // A start may also be earned over consecutive frames: fits (of four inliers or more)
  // that agree as the gate's turn allows each add their lead over the mirror, and up to
  // acquire_frames of them start a track when their leads add up to what one frame needs
  // (acquire_mirror_ratio) against their mean cost. 1: a single frame decides.
  int acquire_frames = 1;
  // The palm check: the model's palm centre, projected, within this many palm radii of the
  // observed palm centre (0: no check). A pose fitted to wrong tips puts it elsewhere.
  double palm_check_radii = 0.5;
  // ... or, when the hand region's depth is known (PoseObservation::depth), the projected
  // palm centre lies deep inside the region: at least this share of the palm radius the
  // fit itself gives the hand (0: the distance alone), for fits of five points within
  // clean_px. A region joined to a face, a wall or a fruit of skin's colour has its
  // deepest point, the seen palm centre, there; the hand's own palm is still deep. A fit
  // near the seen palm centre is preferred to one only deep in the region.
  double palm_depth_share = 0.45;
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
    v("gate", self.gate,
      "a pose that turns faster than a hand from the recent one is not drawn (it is held)");
    v("max_turn_deg_per_s", self.max_turn_deg_per_s, RealRange{1, 100000},
      "fastest rotation a drawn pose may follow beyond the predicted one, deg/s");
    v("turn_slack_deg", self.turn_slack_deg, RealRange{0, 180},
      "rotation allowed on top of the rate limit between any two frames, deg");
    v("hold_s", self.hold_s, RealRange{0, 60},
      "how long the last drawn pose is held when no trusted pose comes, s");
    v("palm_check_radii", self.palm_check_radii, RealRange{0, 100},
      "the projected palm centre lies within this many palm radii of the seen one (0: off)");
    v("palm_depth_share", self.palm_depth_share, RealRange{0, 10},
      "or the projected palm centre lies this share of the fit's palm radius deep in the hand "
      "region (0: off)");
    v("gate_predict", self.gate_predict,
      "the gate measures a turn from the rotation the filter predicts, not the last drawn one");
    v("gate_restart", self.gate_restart,
      "two fits in a row refused as too fast, agreeing and each fit to start a track, start one");
    v("acquire_inliers", self.acquire_inliers, IntRange{4, 6},
      "inlier points a pose needs when no recent pose is held (first sight, after a loss)");
    v("acquire_mirror_ratio", self.acquire_mirror_ratio, RealRange{0, 1},
      "largest cost ratio to the mirrored solution for a pose with no recent pose held");
    v("acquire_mirror_deg", self.acquire_mirror_deg, RealRange{0, 180},
      "a mirrored solution closer than this to the pose is no ambiguity, deg");
    v("acquire_frames", self.acquire_frames, IntRange{1, kMaxAcquireFrames},
      "consecutive agreeing fits whose summed lead over the mirror may start a track");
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
  float palm_radius_px = 0;  // the palm's inscribed radius (0: unknown)
  int facing_hint = 0;  // +1 palm toward the camera, -1 back, 0 unknown (identity stage)
  RegionDepth depth;    // how deep inside the hand's region a point lies (empty: unknown)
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

enum class PoseStatus {
  kTracked,
  kTooFewPoints,
  kPoorFit,
  kOutOfRange,
  kTooFast,      // turns from the recent pose faster than a hand turns
  kUnconfirmed,  // too few inliers to start from, with no recent pose
  kOffPalm,      // the pose puts the palm away from the seen palm
};
std::string_view PoseStatusName(PoseStatus status);

// What a frame's pose is to its user: measured and drawn (tracked); the last good pose
// drawn on while this frame's is missing or not trusted (held); nothing (lost).
enum class PoseState { kTracked, kHeld, kLost };
std::string_view PoseStateName(PoseState state);

// The angle between two rotations given as rotation vectors, degrees (0-180).
double RotationBetweenDeg(const cv::Vec3d& rvec_a, const cv::Vec3d& rvec_b);

struct HandPose {
  PoseState state = PoseState::kLost;
  PoseStatus status = PoseStatus::kTooFewPoints;  // of this frame's measurement
  double confidence = 0;  // 0-1: how far the drawn pose is to be trusted (0 when lost)
  double opacity = 0;     // how solidly a view draws it: 1 tracked, to 0 across the hold
  cv::Vec3d rvec, tvec;          // hand frame (mm) → camera, filtered; when drawn()
  cv::Vec3d raw_rvec, raw_tvec;  // this frame's solution before the filter (and the gate)
  double reproj_px = 0;          // RMS reprojection error of the inliers (raw pose), px
  int inliers = 0;
  // The planar ambiguity: this pose's MSAC cost over the mirrored solution's (both + 1 px²)
  // on the same points; near 1 the two fit alike and only the motion tells them apart.
  double mirror_ratio = 0;
  double mirror_deg = 0;  // the mirrored solution's rotation from this one
  std::array<bool, kPosePoints> inlier{};
  bool palm_faces_camera = false;  // the hand frame's z points toward the camera
  bool found = false;              // first drawn frame after a loss (or the first ever)
  bool lost = false;               // first frame with nothing drawn after a drawn one

  bool tracked() const { return state == PoseState::kTracked; }  // this frame's pose drawn
  bool drawn() const { return state != PoseState::kLost; }        // tracked or held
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
    bool on_palm = true;  // the palm check holds (or there is none)
    bool near_palm = true;  // ... by the distance to the seen palm centre
    double mirror_cost = 1e300;  // the other planar solution's cost on the same points
    double mirror_angle = 0;     // and its rotation's angle from this one, rad
  };
  // Solves with the points of `use`; fills the best of the two planar solutions.
  bool SolveSubset(const std::array<bool, kPosePoints>& use, Candidate* best);
  void Score(Candidate* c) const;
  bool Better(const Candidate& a, const Candidate& b) const;  // a preferred over b
  bool SolveWithOutliers(Candidate* result);
  // Whether `a` is within the turn a hand can make from `b` in `dt` seconds (the gate's
  // turn_slack_deg + max_turn_deg_per_s * dt).
  bool WithinTurn(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double dt) const;
  // Whether `best` (rotation `rotation`), which cannot start a track alone, earns a start
  // with the agreeing fits of the frames before (acquire_frames); it joins them.
  bool StartEarned(double t, const Candidate& best, const Eigen::Quaterniond& rotation);
  // The named order, and when it does not fit cleanly (or there are no names) the other
  // orderings of the tips along the hand; the chosen one is left in present_/normalized_.
  bool SolveOrderings(const PoseObservation& observation, int tips, Candidate* best);
  void Filter(double t, const Candidate& c, HandPose* pose);
  void ResetMotion();  // the filter and the prior of the ambiguity start afresh

  HandPoseParams params_;
  std::array<Eigen::Vector3d, kPosePoints> model_points_;
  CameraModel camera_;
  // This frame's normalised (undistorted) observations.
  std::array<Eigen::Vector2d, kPosePoints> normalized_{};
  std::array<bool, kPosePoints> present_{};
  double palm_check_px_ = 0;  // this frame's palm check distance (0: none)
  RegionDepth depth_;         // this frame's hand region depth
  std::vector<cv::Point2f> pixel_buffer_, undistorted_buffer_;
  bool has_distortion_ = false;
  cv::Matx33d inverse_camera_matrix_;
  // Temporal state.
  bool has_prior_ = false;
  Eigen::Quaterniond prior_rotation_;
  int lost_frames_ = 0;
  bool was_drawn_ = false;
  PoseFilter filter_;
  // The last drawn measured pose (filtered), when and how confidently it was drawn.
  bool has_anchor_ = false;
  double anchor_t_ = 0, anchor_confidence_ = 0;
  // The last fit the gate refused for turning too fast, while it stays one that could start
  // a track (the restart of gate_restart).
  bool has_refused_ = false;
  double refused_t_ = 0;
  Eigen::Quaterniond refused_rotation_ = Eigen::Quaterniond::Identity();
  // The fits of the frames before that could not start a track alone but agree with each
  // other (acquire_frames): the newest's time and rotation, each one's lead over its mirror
  // and its cost (+ 1 px^2), oldest first.
  int start_count_ = 0;
  double start_t_ = 0;
  Eigen::Quaterniond start_rotation_ = Eigen::Quaterniond::Identity();
  std::array<double, kMaxAcquireFrames> start_lead_{}, start_cost_{};
  Eigen::Quaterniond anchor_rotation_;
  cv::Vec3d anchor_rvec_, anchor_tvec_;
  bool anchor_palm_faces_camera_ = false;
};

}  // namespace handar
