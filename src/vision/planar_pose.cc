#include "vision/planar_pose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace handar {
namespace {

// The similarity that moves points to their centroid and scales their mean distance from
// it to sqrt(2) (Hartley's normalisation of the DLT); false when they all coincide.
bool NormalisingTransform(const Eigen::Vector2d* points, int n, Eigen::Matrix3d* transform) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) centroid += points[i];
  centroid /= n;
  double mean_distance = 0;
  for (int i = 0; i < n; ++i) mean_distance += (points[i] - centroid).norm();
  mean_distance /= n;
  if (!(mean_distance > 1e-300)) return false;
  const double s = std::sqrt(2.0) / mean_distance;
  *transform << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return true;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d x = h * p.homogeneous();
  return x.head<2>() / x.z();
}

// The translation that best fits `rotation` in the linear (algebraic) sense: for each
// point X = R q + t seen at (u, v), X_x - u X_z = 0 and X_y - v X_z = 0.
Eigen::Vector3d TranslationFor(const Eigen::Matrix3d& rotation, const Eigen::Vector2d* object,
                               const Eigen::Vector2d* image, int n) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = rotation.leftCols<2>() * object[i];
    const double u = image[i].x(), v = image[i].y();
    const Eigen::Vector3d row_u(1, 0, -u), row_v(0, 1, -v);
    ata += row_u * row_u.transpose() + row_v * row_v.transpose();
    atb += row_u * (u * p.z() - p.x()) + row_v * (v * p.z() - p.y());
  }
  return ata.ldlt().solve(atb);
}

double ReprojectionCost(const PlanarPose& pose, const Eigen::Vector2d* object,
                        const Eigen::Vector2d* image, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = pose.rotation.leftCols<2>() * object[i] + pose.translation;
    if (!(x.z() > 0)) return std::numeric_limits<double>::infinity();
    sum += (x.head<2>() / x.z() - image[i]).squaredNorm();
  }
  return sum;
}

}  // namespace

bool PlanarHomography(const Eigen::Vector2d* object, const Eigen::Vector2d* image, int n,
                      Eigen::Matrix3d* homography) {
  if (n < 4 || n > kMaxPlanarPoints) return false;
  Eigen::Matrix3d to_object, to_image;
  if (!NormalisingTransform(object, n, &to_object) || !NormalisingTransform(image, n, &to_image))
    return false;
  // Each correspondence gives two rows a of the DLT; h spans the null space of sum a a^T.
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  using Vector9d = Eigen::Matrix<double, 9, 1>;
  Matrix9d normal = Matrix9d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = Apply(to_object, object[i]), p = Apply(to_image, image[i]);
    Vector9d a_u, a_v;
    a_u << -q.x(), -q.y(), -1, 0, 0, 0, p.x() * q.x(), p.x() * q.y(), p.x();
    a_v << 0, 0, 0, -q.x(), -q.y(), -1, p.y() * q.x(), p.y() * q.y(), p.y();
    normal.noalias() += a_u * a_u.transpose() + a_v * a_v.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix9d> eigen(normal);
  if (eigen.info() != Eigen::Success) return false;
  // A second (near-)null direction: the points do not fix the homography.
  const Vector9d& values = eigen.eigenvalues();
  if (!(values(1) > 1e-12 * values(8))) return false;
  const Vector9d h = eigen.eigenvectors().col(0);
  Eigen::Matrix3d normalised;
  normalised << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  *homography = to_image.inverse() * normalised * to_object;
  return std::isfinite(homography->sum()) && std::abs(homography->determinant()) > 0;
}

int SolvePlanarPose(const Eigen::Vector2d* object, const Eigen::Vector2d* image, int n,
                    std::array<PlanarPose, 2>* poses) {
  Eigen::Matrix3d h;
  if (!PlanarHomography(object, image, n, &h)) return 0;
  Eigen::Vector2d q0 = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) q0 += object[i];
  q0 /= n;
  // Where the centroid is seen, and the Jacobian of the homography there.
  const Eigen::Vector3d w = h * q0.homogeneous();
  if (!(std::abs(w.z()) > 1e-300)) return 0;
  const Eigen::Vector2d v = w.head<2>() / w.z();
  Eigen::Matrix2d jacobian;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) jacobian(r, c) = (h(r, c) - v(r) * h(2, c)) / w.z();
  // Rv turns the optical axis onto the ray through v.
  const Eigen::Matrix3d rv =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), v.homogeneous())
          .toRotationMatrix();
  Eigen::Matrix<double, 2, 3> project;
  project << 1, 0, -v.x(), 0, 1, -v.y();
  const Eigen::Matrix2d b = project * rv.leftCols<2>();
  if (!(std::abs(b.determinant()) > 1e-300)) return 0;
  const Eigen::Matrix2d a = b.inverse() * jacobian;
  // Largest singular value of the 2x2 A, in closed form.
  const double frobenius2 = a.squaredNorm(), det = a.determinant();
  const double gamma = std::sqrt(
      0.5 * (frobenius2 + std::sqrt(std::max(0.0, frobenius2 * frobenius2 - 4 * det * det))));
  if (!(gamma > 1e-300)) return 0;
  const Eigen::Matrix2d block = a / gamma;
  // The third components of the first two columns: c c^T = I - block^T block (rank one).
  const Eigen::Matrix2d rest = Eigen::Matrix2d::Identity() - block.transpose() * block;
  const Eigen::Vector2d c(std::sqrt(std::max(0.0, rest(0, 0))),
                          (rest(0, 1) < 0 ? -1.0 : 1.0) * std::sqrt(std::max(0.0, rest(1, 1))));
  for (int s = 0; s < 2; ++s) {
    const Eigen::Vector2d third = s == 0 ? c : Eigen::Vector2d(-c);
    Eigen::Matrix3d local;
    local.col(0) << block(0, 0), block(1, 0), third(0);
    local.col(1) << block(0, 1), block(1, 1), third(1);
    local.col(2) = local.col(0).cross(local.col(1));
    PlanarPose& pose = (*poses)[s];
    pose.rotation = rv * local;
    pose.translation = TranslationFor(pose.rotation, object, image, n);
    pose.cost = ReprojectionCost(pose, object, image, n);
  }
  if ((*poses)[1].cost < (*poses)[0].cost) std::swap((*poses)[0], (*poses)[1]);
  return 2;
}

}  // namespace handar
