#include "vision/hand_pose.h"

#include <Eigen/Eigenvalues>
#include <bit>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "core/errors.h"
#include "vision/planar_pose.h"

namespace handar {
namespace {

// Rotation vector (OpenCV's rvec) of a rotation, without OpenCV's allocating Rodrigues.
cv::Vec3d RvecFromRotation(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd a(rotation);
  const Eigen::Vector3d w = a.angle() * a.axis();
  return {w.x(), w.y(), w.z()};
}

cv::Vec3d ToCv(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

bool PalmFacesCamera(const Eigen::Matrix3d& rotation) { return rotation(2, 2) < 0; }

// Sum of squared residuals of the projections; false when a point is not in front.
bool ProjectionCost(const Eigen::Vector3d* object, const Eigen::Vector2d* image, int n,
                    const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                    double* cost) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = rotation * object[i] + translation;
    if (!(x.z() > 1e-9)) return false;
    const Eigen::Vector2d r = x.head<2>() / x.z() - image[i];
    sum += r.squaredNorm();
  }
  *cost = sum;
  return true;
}

}  // namespace

double RefinePoseLM(const Eigen::Vector3d* object, const Eigen::Vector2d* image, int n,
                    int max_iterations, Eigen::Matrix3d* rotation, Eigen::Vector3d* translation) {
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  double cost = 0;
  if (!ProjectionCost(object, image, n, *rotation, *translation, &cost)) return 1e300;
  double lambda = 1e-3;
  for (int iteration = 0; iteration < max_iterations && cost > 1e-30; ++iteration) {
    // Normal equations of the residuals r_i = pi(R p_i + t) - u_i in (w, t), where a
    // rotation update is R <- exp([w]x) R, so d(Rp)/dw = -[Rp]x.
    Matrix6d jtj = Matrix6d::Zero();
    Vector6d jtr = Vector6d::Zero();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d rp = *rotation * object[i];
      const Eigen::Vector3d x = rp + *translation;
      const double iz = 1.0 / x.z(), u = x.x() * iz, v = x.y() * iz;
      Eigen::Matrix<double, 2, 3> a;
      a << iz, 0, -u * iz, 0, iz, -v * iz;
      Eigen::Matrix3d skew;
      skew << 0, -rp.z(), rp.y(), rp.z(), 0, -rp.x(), -rp.y(), rp.x(), 0;
      Eigen::Matrix<double, 2, 6> j;
      j.leftCols<3>() = -a * skew;
      j.rightCols<3>() = a;
      const Eigen::Vector2d r(u - image[i].x(), v - image[i].y());
      jtj.noalias() += j.transpose() * j;
      jtr.noalias() += j.transpose() * r;
    }
    bool accepted = false, converged = false;
    while (!accepted && lambda < 1e12) {
      Matrix6d damped = jtj;
      for (int k = 0; k < 6; ++k) damped(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      const Vector6d delta = damped.ldlt().solve(-jtr);
      const Eigen::Vector3d w = delta.head<3>();
      const double angle = w.norm();
      Eigen::Matrix3d r_new = *rotation;
      if (angle > 0) r_new = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * *rotation;
      const Eigen::Vector3d t_new = *translation + delta.tail<3>();
      double new_cost = 0;
      if (ProjectionCost(object, image, n, r_new, t_new, &new_cost) && new_cost <= cost) {
        converged = angle < 1e-12 && delta.tail<3>().norm() < 1e-10 * (1 + translation->norm());
        converged = converged || cost - new_cost <= 1e-14 * cost;
        *rotation = r_new;
        *translation = t_new;
        cost = new_cost;
        lambda = std::max(lambda * 0.1, 1e-9);
        accepted = true;
      } else {
        lambda *= 10;
      }
    }
    if (!accepted || converged) break;
  }
  return cost;
}

std::string_view PoseStatusName(PoseStatus status) {
  switch (status) {
    case PoseStatus::kTracked:
      return "tracked";
    case PoseStatus::kTooFewPoints:
      return "fewer than 4 points";
    case PoseStatus::kPoorFit:
      return "poor fit";
    case PoseStatus::kOutOfRange:
      return "out of range";
    case PoseStatus::kTooFast:
      return "turns faster than a hand";
    case PoseStatus::kUnconfirmed:
      return "too few points to start from";
    case PoseStatus::kOffPalm:
      return "palm off the hand";
  }
  return "unknown";
}

std::string_view PoseStateName(PoseState state) {
  switch (state) {
    case PoseState::kTracked:
      return "tracked";
    case PoseState::kHeld:
      return "held";
    case PoseState::kLost:
      return "lost";
  }
  return "unknown";
}

double RotationBetweenDeg(const cv::Vec3d& rvec_a, const cv::Vec3d& rvec_b) {
  const auto quaternion = [](const cv::Vec3d& r) {
    const Eigen::Vector3d w(r[0], r[1], r[2]);
    const double angle = w.norm();
    return angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle))
                     : Eigen::Quaterniond::Identity();
  };
  return AngleBetween(quaternion(rvec_a), quaternion(rvec_b)) * 180 / M_PI;
}

void HandPoseParams::CheckConsistency(const std::string& section) const {
  if (!(min_distance_mm < max_distance_mm))
    throw InputError("config: " + section + ".min_distance_mm must be below max_distance_mm");
}

PoseObservation ObservationFromHand(const Hand& hand, HandSide marker_side,
                                    bool identity_palm_faces_camera) {
  PoseObservation obs;
  bool named = false;
  for (const Fingertip& tip : hand.fingertips) {
    if (tip.finger == Finger::kUnknown) continue;
    const int slot = static_cast<int>(tip.finger);
    obs.points[slot] = tip.position;
    obs.present[slot] = true;
    named = true;
  }
  const int unnamed = static_cast<int>(hand.fingertips.size());
  if (!named && (unnamed == 4 || unnamed == 5)) {
    for (int i = 0; i < unnamed; ++i) {
      obs.points[i] = hand.fingertips[i].position;
      obs.present[i] = true;
    }
    obs.order_known = false;
  }
  if (hand.palm_radius > 0) {
    obs.points[kPalmPoint] = hand.palm_center;
    obs.present[kPalmPoint] = true;
    obs.palm_radius_px = hand.palm_radius;
  }
  if (hand.side != HandSide::kUnknown && hand.side_confidence > 0) {
    const bool as_marker = hand.side == marker_side;
    obs.facing_hint = as_marker == identity_palm_faces_camera ? 1 : -1;
  }
  return obs;
}

HandPoseEstimator::HandPoseEstimator(const HandPoseParams& params, const HandModel& model,
                                     const CameraModel& camera)
    : params_(params), camera_(camera) {
  ValidateParams(params_, "pose");
  for (int i = 0; i < 5; ++i) model_points_[i] = model.fingertips[i];
  model_points_[kPalmPoint] = model.palm_center;
  filter_ = PoseFilter(
      {params_.filter_min_cutoff_hz, params_.filter_beta_per_px2, params_.filter_predict},
      model_points_, camera_.fx());
  pixel_buffer_.reserve(kPosePoints);
  undistorted_buffer_.reserve(kPosePoints);
  has_distortion_ = !camera_.distortion.empty() && cv::countNonZero(camera_.distortion) > 0;
  inverse_camera_matrix_ = camera_.camera_matrix.inv();
}

void HandPoseEstimator::Reset() {
  ResetMotion();
  has_anchor_ = false;
  has_refused_ = false;
  start_count_ = 0;
  was_drawn_ = false;
}

void HandPoseEstimator::ResetMotion() {
  has_prior_ = false;
  lost_frames_ = 0;
  filter_.Reset();
}

// A hand's palm radius (the depth of its distance transform) over the length from the
// palm centre to the middle fingertip: median 0.354 on the synthetic scenes' clean frames.
constexpr double kPalmRadiusShare = 0.35;

void HandPoseEstimator::Score(Candidate* c) const {
  c->inliers = 0;
  c->clean = 0;
  c->cost = 0;
  double sum = 0;
  const double cap = params_.inlier_px * params_.inlier_px;
  for (int i = 0; i < kPosePoints; ++i) {
    if (!present_[i]) continue;
    const Eigen::Vector3d x = c->rotation * model_points_[i] + c->translation;
    double e2 = cap;
    if (x.z() > 1e-6) {
      const double dx = (x.x() / x.z() - normalized_[i].x()) * camera_.fx();
      const double dy = (x.y() / x.z() - normalized_[i].y()) * camera_.fy();
      e2 = dx * dx + dy * dy;
      c->error_px[i] = std::sqrt(e2);
    } else {
      c->error_px[i] = 1e300;
    }
    if (c->error_px[i] <= params_.inlier_px) {
      ++c->inliers;
      sum += e2;
    }
    c->clean += c->error_px[i] <= params_.clean_px;
    c->cost += std::min(e2, cap);  // MSAC: an outlier costs the same however far it is
  }
  c->rms_px = c->inliers > 0 ? std::sqrt(sum / c->inliers) : 1e300;
  c->on_palm = true;
  c->near_palm = true;
  if (palm_check_px_ > 0) {
    const Eigen::Vector3d x = c->rotation * model_points_[kPalmPoint] + c->translation;
    const double dx = (x.x() / x.z() - normalized_[kPalmPoint].x()) * camera_.fx();
    const double dy = (x.y() / x.z() - normalized_[kPalmPoint].y()) * camera_.fy();
    c->on_palm = x.z() > 1e-6 && dx * dx + dy * dy <= palm_check_px_ * palm_check_px_;
    c->near_palm = c->on_palm;
    // Only for fits of five points within clean_px: a fit that takes in a spurious tip
    // often puts its palm inside the hand too (a forearm is as deep as a palm), and only
    // the nearness refuses it.
    if (!c->on_palm && params_.palm_depth_share > 0 && !depth_.distance.empty() &&
        x.z() > 1e-6 && c->clean >= 5) {
      // The palm is about kPalmRadiusShare of the palm-to-middle-tip length wide: the
      // projected palm centre must lie that deep (times the share) in the hand's region.
      // (Looked up at the undistorted projection: a few pixels off under strong
      // distortion, against a palm tens of pixels deep.)
      const Eigen::Vector3d m =
          c->rotation * model_points_[static_cast<int>(Finger::kMiddle)] + c->translation;
      const auto pixel = [&](const Eigen::Vector3d& v) {
        return cv::Point2f(static_cast<float>(camera_.fx() * v.x() / v.z() + camera_.cx()),
                           static_cast<float>(camera_.fy() * v.y() / v.z() + camera_.cy()));
      };
      const cv::Point2f palm = pixel(x);
      c->on_palm = m.z() > 1e-6 && depth_.At(palm) >= params_.palm_depth_share *
                                                          kPalmRadiusShare *
                                                          cv::norm(pixel(m) - palm);
    }
  }
  const double distance = c->translation.norm();
  c->valid = c->translation.z() > 0 && distance >= params_.min_distance_mm &&
             distance <= params_.max_distance_mm;
}

bool HandPoseEstimator::Better(const Candidate& a, const Candidate& b) const {
  if (a.valid != b.valid) return a.valid;
  if (a.on_palm != b.on_palm) return a.on_palm;
  if (a.near_palm != b.near_palm) return a.near_palm;  // near the seen palm over deep in it
  const double low = std::min(a.cost, b.cost), high = std::max(a.cost, b.cost);
  // Within the ambiguity (or both near exact) the previous pose decides.
  if (has_prior_ && a.inliers == b.inliers && high <= params_.ambiguity_ratio * low + 1.0) {
    const Eigen::Quaterniond qa(a.rotation), qb(b.rotation);
    return AngleBetween(qa, prior_rotation_) < AngleBetween(qb, prior_rotation_);
  }
  return a.cost < b.cost;
}

bool HandPoseEstimator::SolveSubset(const std::array<bool, kPosePoints>& use, Candidate* best) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < kPosePoints; ++i)
    if (use[i]) centroid += model_points_[i], ++n;
  if (n < 4) return false;
  centroid /= n;
  // The model's best-fit plane: IPPE needs exactly planar points; LM then uses the true ones.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kPosePoints; ++i)
    if (use[i])
      scatter += (model_points_[i] - centroid) * (model_points_[i] - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
  Eigen::Matrix3d to_plane;
  const Eigen::Vector3d e1 = eigen.eigenvectors().col(2), e2 = eigen.eigenvectors().col(1);
  to_plane << e1.transpose(), e2.transpose(), e1.cross(e2).transpose();
  // The points used, flattened onto that plane (IPPE's starts) and as they are (LM's fit).
  std::array<Eigen::Vector2d, kPosePoints> on_plane, seen;
  std::array<Eigen::Vector3d, kPosePoints> object;
  int m = 0;
  for (int i = 0; i < kPosePoints; ++i) {
    if (!use[i]) continue;
    on_plane[m] = (to_plane * (model_points_[i] - centroid)).head<2>();
    object[m] = model_points_[i];
    seen[m++] = normalized_[i];
  }
  std::array<PlanarPose, 2> planar;
  const int solutions = SolvePlanarPose(on_plane.data(), seen.data(), m, &planar);
  std::array<Candidate, 2> c;
  for (int s = 0; s < solutions; ++s) {
    c[s].rotation = planar[s].rotation * to_plane;
    c[s].translation = planar[s].translation - c[s].rotation * centroid;
    RefinePoseLM(object.data(), seen.data(), m, 20, &c[s].rotation, &c[s].translation);
    Score(&c[s]);
  }
  if (solutions == 0) return false;
  const int pick = solutions == 2 && Better(c[1], c[0]) ? 1 : 0;
  *best = c[pick];
  if (solutions == 2) {
    best->mirror_cost = c[1 - pick].cost;
    best->mirror_angle =
        AngleBetween(Eigen::Quaterniond(c[0].rotation), Eigen::Quaterniond(c[1].rotation));
  }
  return true;
}

bool HandPoseEstimator::SolveWithOutliers(Candidate* result) {
  std::array<int, kPosePoints> index{};
  int n = 0;
  for (int i = 0; i < kPosePoints; ++i)
    if (present_[i]) index[n++] = i;
  Candidate best;
  if (!SolveSubset(present_, &best)) return false;
  // Points beyond clean_px may be wrong fingertips: leave one out, then two.
  for (int removed = 1; removed <= params_.max_outliers && best.clean < n && n - removed >= 4;
       ++removed) {
    for (unsigned left_out = 1; left_out < (1u << n); ++left_out) {
      if (std::popcount(left_out) != removed) continue;
      std::array<bool, kPosePoints> use = present_;
      for (int j = 0; j < n; ++j)
        if (left_out & (1u << j)) use[index[j]] = false;
      Candidate c;
      if (SolveSubset(use, &c) && Better(c, best)) best = c;
    }
    if (best.clean >= n - removed) break;
  }
  if (best.inliers >= 4 && best.inliers < n) {
    // Refit on the inliers alone.
    std::array<bool, kPosePoints> use{};
    for (int i = 0; i < kPosePoints; ++i)
      use[i] = present_[i] && best.error_px[i] <= params_.inlier_px;
    Candidate c;
    if (SolveSubset(use, &c) && !Better(best, c)) best = c;
  }
  *result = best;
  return true;
}

void HandPoseEstimator::Filter(double t, const Candidate& c, HandPose* pose) {
  if (!params_.smooth) {
    pose->rvec = pose->raw_rvec;
    pose->tvec = pose->raw_tvec;
    return;
  }
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  filter_.Filter(t, c.rotation, c.translation, &rotation, &translation);
  pose->rvec = RvecFromRotation(rotation);
  pose->tvec = ToCv(translation);
}

bool HandPoseEstimator::SolveOrderings(const PoseObservation& observation, int tips,
                                       Candidate* best) {
  // The tips in angular order, whatever their names (names run thumb→little along it).
  std::array<Eigen::Vector2d, 5> seen{};
  std::array<int, 5> named_slot{};
  int m = 0;
  for (int i = 0; i < 5; ++i)
    if (present_[i]) seen[m] = normalized_[i], named_slot[m++] = i;
  const bool palm = present_[kPalmPoint];
  const auto assign = [&](const std::array<int, 5>& slot) {
    present_.fill(false);
    present_[kPalmPoint] = palm;
    for (int j = 0; j < tips; ++j) {
      normalized_[slot[j]] = seen[j];
      present_[slot[j]] = true;
    }
  };
  bool solved = false;
  std::array<bool, kPosePoints> best_present{};
  if (!observation.order_known && tips < 4) return false;  // three unnamed tips: a guess
  if (observation.order_known) {
    assign(named_slot);
    solved = SolveWithOutliers(best);
    best_present = present_;
    int n = 0;
    for (bool p : present_) n += p;
    // Names that fit cleanly stand, also with one point left out as wrong (a single bad
    // tip or palm centre, which another ordering could absorb into a fit of all of them);
    // otherwise the identity stage may have named the fingers from the wrong side or
    // shifted them past a hidden finger.
    const bool one_wrong = best->inliers == n - 1 && best->clean == best->inliers;
    if (!solved || best->clean >= n || one_wrong || tips < 4) {
      present_ = best_present;
      return solved;
    }
  }
  // Either direction (a hand seen from its other side runs the other way) and, for four,
  // with the thumb or the little finger missing. Against a named fit an ordering must win
  // clearly; between unnamed ones the best fit wins and near ties go to the facing hint.
  static constexpr std::array<std::array<int, 5>, 2> kFive = {{{0, 1, 2, 3, 4}, {4, 3, 2, 1, 0}}};
  static constexpr std::array<std::array<int, 5>, 4> kFour = {
      {{1, 2, 3, 4, -1}, {0, 1, 2, 3, -1}, {4, 3, 2, 1, -1}, {3, 2, 1, 0, -1}}};
  const int choices = tips == 5 ? 2 : 4;
  for (int c = 0; c < choices; ++c) {
    const std::array<int, 5>& slot = tips == 5 ? kFive[c] : kFour[c];
    if (observation.order_known &&
        std::equal(slot.begin(), slot.begin() + tips, named_slot.begin()))
      continue;
    assign(slot);
    Candidate candidate;
    if (!SolveWithOutliers(&candidate)) continue;
    bool take = false;
    if (!solved) {
      take = true;
    } else if (observation.order_known) {
      take = candidate.valid && Better(candidate, *best) &&
             (candidate.inliers > best->inliers ||
              params_.ambiguity_ratio * candidate.cost + 1.0 < best->cost);
    } else {
      const auto fits_hint = [&](const Candidate& x) {
        return observation.facing_hint != 0 &&
               PalmFacesCamera(x.rotation) == (observation.facing_hint > 0);
      };
      const bool near_tie = candidate.valid && best->valid &&
                            candidate.cost <= params_.ambiguity_ratio * best->cost + 1.0 &&
                            best->cost <= params_.ambiguity_ratio * candidate.cost + 1.0;
      take = near_tie && fits_hint(candidate) != fits_hint(*best) ? fits_hint(candidate)
                                                                  : Better(candidate, *best);
    }
    if (take) {
      *best = candidate;
      best_present = present_;
      solved = true;
    }
  }
  present_ = best_present;
  return solved;
}

void HandPoseEstimator::Process(double t, const PoseObservation& observation, HandPose* pose) {
  *pose = HandPose{};
  pixel_buffer_.clear();
  for (int i = 0; i < kPosePoints; ++i) {
    present_[i] = observation.present[i];
    pixel_buffer_.push_back(observation.points[i]);
  }
  // A finger cut by the image edge ends on the edge, not at its tip. (A point outside the
  // image is no detected tip but a prediction or a synthetic projection: kept.)
  const cv::Size size = camera_.image_size;
  for (int i = 0; i < 5; ++i) {
    const cv::Point2f& p = observation.points[i];
    const bool inside = p.x >= 0 && p.y >= 0 && p.x <= size.width - 1 && p.y <= size.height - 1;
    if (size.width > 0 && inside &&
        (p.x < params_.border_px || p.y < params_.border_px ||
         p.x > size.width - 1 - params_.border_px || p.y > size.height - 1 - params_.border_px))
      present_[i] = false;
  }
  int tips = 0;
  for (int i = 0; i < 5; ++i) tips += present_[i];
  // The distance-transform palm centre drifts from the projected palm centre as the hand
  // tilts (by 5-15 px on the synthetic scenes), so it only stands in for a missing tip.
  present_[kPalmPoint] = present_[kPalmPoint] && params_.use_palm_center && tips < 5;
  if (has_distortion_) {
    cv::undistortPoints(pixel_buffer_, undistorted_buffer_, camera_.camera_matrix,
                        camera_.distortion);
    for (int i = 0; i < kPosePoints; ++i)
      normalized_[i] = {undistorted_buffer_[i].x, undistorted_buffer_[i].y};
  } else {  // the inverse of K alone (undistortPoints allocates on every call)
    for (int i = 0; i < kPosePoints; ++i) {
      const cv::Vec3d x =
          inverse_camera_matrix_ * cv::Vec3d(pixel_buffer_[i].x, pixel_buffer_[i].y, 1.0);
      normalized_[i] = {x[0] / x[2], x[1] / x[2]};
    }
  }
  int n = 0;
  for (bool p : present_) n += p;
  palm_check_px_ = observation.present[kPalmPoint] && observation.palm_radius_px > 0
                       ? params_.palm_check_radii * observation.palm_radius_px
                       : 0;
  depth_ = observation.depth;

  Candidate best;
  const bool solved = n >= 4 && SolveOrderings(observation, tips, &best);

  if (n < 4)
    pose->status = PoseStatus::kTooFewPoints;
  else if (!solved || !best.valid)
    pose->status = PoseStatus::kOutOfRange;
  else if (best.inliers < 4 || best.rms_px > params_.max_rms_px)
    pose->status = PoseStatus::kPoorFit;
  else if (!best.on_palm)
    pose->status = PoseStatus::kOffPalm;
  else
    pose->status = PoseStatus::kTracked;
  if (solved) {
    pose->raw_rvec = RvecFromRotation(best.rotation);
    pose->raw_tvec = ToCv(best.translation);
    pose->inliers = best.inliers;
    pose->reproj_px = best.rms_px;
    pose->mirror_ratio = (best.cost + 1) / (std::min(best.mirror_cost, 1e30) + 1);
    pose->mirror_deg = best.mirror_angle * 180 / M_PI;
  }
  // The gate: a recent drawn pose is where the hand can have turned from since.
  const bool recent = has_anchor_ && t - anchor_t_ <= params_.hold_s;
  bool restart = false;
  if (pose->status == PoseStatus::kTracked && params_.gate) {
    const bool could_start = best.inliers >= params_.acquire_inliers &&
                             (pose->mirror_ratio <= params_.acquire_mirror_ratio ||
                              pose->mirror_deg <= params_.acquire_mirror_deg);
    const Eigen::Quaterniond rotation(best.rotation);
    if (recent) {
      Eigen::Quaterniond from = anchor_rotation_;
      if (params_.gate_predict && params_.smooth) filter_.PredictRotation(t, &from);
      if (!WithinTurn(rotation, from, t - anchor_t_)) {
        // A fit that could start a track by itself, agreeing with the one refused the
        // frame before, is the hand having turned: it starts the track afresh.
        const bool agrees = has_refused_ && WithinTurn(rotation, refused_rotation_, t - refused_t_);
        restart = params_.gate_restart && could_start && agrees;
        if (!restart) {
          pose->status = PoseStatus::kTooFast;
          has_refused_ = could_start;
          refused_t_ = t;
          refused_rotation_ = rotation;
        }
      }
    } else if (!could_start && !StartEarned(t, best, rotation)) {
      pose->status = PoseStatus::kUnconfirmed;
    }
  }
  if (pose->status != PoseStatus::kUnconfirmed) start_count_ = 0;
  if (pose->status != PoseStatus::kTooFast) has_refused_ = false;
  if (pose->status != PoseStatus::kTracked) {
    if (++lost_frames_ > params_.max_lost_frames) ResetMotion();
    if (recent) {  // the last drawn pose stands in, less trusted as it ages
      pose->state = PoseState::kHeld;
      pose->rvec = anchor_rvec_;
      pose->tvec = anchor_tvec_;
      pose->palm_faces_camera = anchor_palm_faces_camera_;
      pose->opacity = 1 - (t - anchor_t_) / std::max(params_.hold_s, 1e-9);
      pose->confidence = anchor_confidence_ * pose->opacity;
    } else {
      has_anchor_ = false;
    }
    pose->lost = was_drawn_ && !pose->drawn();
    pose->found = !was_drawn_ && pose->drawn();
    was_drawn_ = pose->drawn();
    return;
  }
  if (lost_frames_ > params_.max_lost_frames || restart) ResetMotion();
  pose->state = PoseState::kTracked;
  pose->opacity = 1;
  pose->found = !was_drawn_;
  was_drawn_ = true;
  lost_frames_ = 0;
  has_prior_ = true;
  prior_rotation_ = Eigen::Quaterniond(best.rotation);
  for (int i = 0; i < kPosePoints; ++i)
    pose->inlier[i] = present_[i] && best.error_px[i] <= params_.inlier_px;
  pose->palm_faces_camera = PalmFacesCamera(best.rotation);
  // Five or more points that fit well are a sure pose; four, or a loose fit, less so.
  pose->confidence = (best.inliers >= 5 ? 1.0 : 0.6) *
                     std::clamp(1 - best.rms_px / (2 * params_.max_rms_px), 0.0, 1.0);
  Filter(t, best, pose);
  has_anchor_ = true;
  anchor_t_ = t;
  anchor_rotation_ = Eigen::Quaterniond(best.rotation);
  anchor_rvec_ = pose->rvec;
  anchor_tvec_ = pose->tvec;
  anchor_palm_faces_camera_ = pose->palm_faces_camera;
  anchor_confidence_ = pose->confidence;
}

bool HandPoseEstimator::WithinTurn(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                   double dt) const {
  return AngleBetween(a, b) * 180 / M_PI <=
         params_.turn_slack_deg + params_.max_turn_deg_per_s * std::max(dt, 0.0);
}

bool HandPoseEstimator::StartEarned(double t, const Candidate& best,
                                    const Eigen::Quaterniond& rotation) {
  // (A tracked fit has four inliers or more; one without a mirror needs no help.)
  if (params_.acquire_frames <= 1 || best.mirror_cost >= 1e30) {
    start_count_ = 0;
    return false;
  }
  const bool agrees = start_count_ > 0 && t - start_t_ <= params_.hold_s &&
                      WithinTurn(rotation, start_rotation_, t - start_t_);
  if (!agrees) start_count_ = 0;
  if (start_count_ == params_.acquire_frames) {  // the oldest leaves the window
    std::copy(start_lead_.begin() + 1, start_lead_.begin() + start_count_, start_lead_.begin());
    std::copy(start_cost_.begin() + 1, start_cost_.begin() + start_count_, start_cost_.begin());
    --start_count_;
  }
  start_lead_[start_count_] = best.mirror_cost - best.cost;
  start_cost_[start_count_] = best.cost + 1;
  ++start_count_;
  start_t_ = t;
  start_rotation_ = rotation;
  if (start_count_ < 2) return false;
  // One frame starts a track when (cost + 1) <= ratio (mirror + 1), i.e. when its lead is
  // at least (1 / ratio - 1) (cost + 1): the frames' leads add, against their mean cost.
  double lead = 0, cost = 0;
  for (int i = 0; i < start_count_; ++i) lead += start_lead_[i], cost += start_cost_[i];
  const double ratio = std::max(params_.acquire_mirror_ratio, 1e-9);
  return lead >= (1 / ratio - 1) * cost / start_count_;
}

void HandPoseEstimator::Project(const cv::Vec3d& rvec, const cv::Vec3d& tvec,
                                std::array<cv::Point2f, kPosePoints>* pixels) const {
  std::vector<cv::Point3d> object;
  for (const auto& p : model_points_) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, tvec, camera_.camera_matrix, camera_.distortion, image);
  for (int i = 0; i < kPosePoints; ++i) (*pixels)[i] = image[i];
}

}  // namespace handar
