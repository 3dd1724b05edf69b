#include "vision/planar_pose.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>

namespace handar {
namespace {

// Similarity that moves the points' centroid to the origin and their mean distance to
// sqrt(2) (Hartley's normalisation, which keeps the DLT well conditioned).
Eigen::Matrix3d Normalisation(const Eigen::Vector2d* p, int n) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) centroid += p[i];
  centroid /= n;
  double spread = 0;
  for (int i = 0; i < n; ++i) spread += (p[i] - centroid).norm();
  spread /= n;
  const double s = spread > 0 ? std::sqrt(2.0) / spread : 1.0;
  Eigen::Matrix3d t;
  t << s, 0, -s * centroid.x(), 0, s, -s * centroid.y(), 0, 0, 1;
  return t;
}

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

// Points (after Normalisation) spread in two directions, not along one line.
bool SpreadInTwoDirections(const Eigen::Matrix3d& normalisation, const Eigen::Vector2d* p, int n) {
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d q = (normalisation * p[i].homogeneous()).head<2>();
    scatter += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  return eigen.eigenvalues()(0) > 1e-6 * eigen.eigenvalues()(1);
}

}  // namespace

int PlanarPoseStarts(const Eigen::Vector2d* plane, const Eigen::Vector2d* image, int n,
                     std::array<Eigen::Matrix3d, 2>* rotations,
                     std::array<Eigen::Vector3d, 2>* translations) {
  if (n < 4) return 0;
  using Matrix9d = Eigen::Matrix<double, 9, 9>;
  const Eigen::Matrix3d tp = Normalisation(plane, n), ti = Normalisation(image, n);
  if (!SpreadInTwoDirections(tp, plane, n) || !SpreadInTwoDirections(ti, image, n)) return 0;
  Matrix9d normal = Matrix9d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = tp * plane[i].homogeneous();
    const Eigen::Vector3d u = ti * image[i].homogeneous();
    Eigen::Matrix<double, 9, 1> a, b;
    a << x.x(), x.y(), 1, 0, 0, 0, -u.x() * x.x(), -u.x() * x.y(), -u.x();
    b << 0, 0, 0, x.x(), x.y(), 1, -u.y() * x.x(), -u.y() * x.y(), -u.y();
    normal.noalias() += a * a.transpose() + b * b.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Matrix9d> eigen(normal);
  if (eigen.info() != Eigen::Success) return 0;
  const Eigen::Matrix<double, 9, 1> h = eigen.eigenvectors().col(0);  // smallest eigenvalue
  Eigen::Matrix3d hn;
  hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d homography = ti.inverse() * hn * tp;
  // H ~ [r1 r2 t]: the scale from the two rotation columns, its sign from t_z > 0.
  double scale = 0.5 * (homography.col(0).norm() + homography.col(1).norm());
  if (!(scale > 1e-12)) return 0;
  if (homography(2, 2) < 0) scale = -scale;
  const Eigen::Vector3d r1 = homography.col(0) / scale, r2 = homography.col(1) / scale;
  const Eigen::Vector3d t = homography.col(2) / scale;
  if (!(t.z() > 0)) return 0;
  Eigen::Matrix3d r;
  r << r1, r2, r1.cross(r2);
  (*rotations)[0] = NearestRotation(r);
  (*translations)[0] = t;
  // The mirror: the plane normal reflected about the line of sight to the plane's origin.
  const Eigen::Vector3d normal_cam = (*rotations)[0].col(2), sight = t.normalized();
  const Eigen::Vector3d mirrored = 2 * normal_cam.dot(sight) * sight - normal_cam;
  const Eigen::Vector3d axis = normal_cam.cross(mirrored);
  const double angle = std::atan2(axis.norm(), normal_cam.dot(mirrored));
  if (!(axis.norm() > 1e-12)) return 1;  // seen head-on: the two coincide
  (*rotations)[1] = Eigen::AngleAxisd(angle, axis.normalized()) * (*rotations)[0];
  (*translations)[1] = t;
  return 2;
}

}  // namespace handar
