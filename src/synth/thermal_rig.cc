#include "synth/thermal_rig.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace handar {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr double kCardboardC = 24.0;  // room temperature cardboard
constexpr double kScreenC = 36.0;     // the warm screen behind the holes
constexpr double kNetdK = 0.05;

CameraModel Camera(cv::Size size, double f, double k1, double k2) {
  CameraModel camera;
  camera.image_size = size;
  camera.camera_matrix =
      cv::Matx33d(f, 0, size.width / 2.0 - 0.5 + 1.3, 0, f, size.height / 2.0 - 0.5 - 0.8, 0, 0, 1);
  camera.distortion = (cv::Mat_<double>(5, 1) << k1, k2, 0, 0, 0);
  return camera;
}

bool InsideImage(const CameraModel& camera, const RigidPose& pose,
                 const std::vector<cv::Point3f>& points, double margin_px) {
  std::vector<cv::Point2f> pixels;
  cv::projectPoints(points, pose.Rvec(), pose.translation, camera.camera_matrix, camera.distortion,
                    pixels);
  for (size_t i = 0; i < points.size(); ++i) {
    if (pose.Apply(cv::Vec3d(points[i].x, points[i].y, points[i].z))[2] <= 0) return false;
    if (pixels[i].x < margin_px || pixels[i].y < margin_px ||
        pixels[i].x > camera.image_size.width - 1 - margin_px ||
        pixels[i].y > camera.image_size.height - 1 - margin_px)
      return false;
  }
  return true;
}

void AddNoise(cv::Mat* image, double sigma, SceneRandom* random) {
  for (auto it = image->begin<float>(); it != image->end<float>(); ++it)
    *it += static_cast<float>(random->Normal(0, sigma));
}

}  // namespace

ThermalRig SimulatedThermalRig() {
  ThermalRig rig;
  rig.visible = Camera({640, 480}, 600, -0.08, 0.05);
  rig.thermal = Camera({160, 120}, 147.4, -0.12, 0.0);
  rig.visible_to_thermal =
      RigidPose::FromRvecTvec({0.4 * kDegree, -1.5 * kDegree, 0.3 * kDegree}, {-30, 2, 1});
  return rig;
}

cv::Mat RenderPlane(const CameraModel& camera, const RigidPose& surface_to_camera,
                    const cv::Mat& texture, const cv::Rect2d& texture_area_mm, double background,
                    int supersample) {
  const int width = camera.image_size.width * supersample;
  const int height = camera.image_size.height * supersample;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<size_t>(width) * height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      pixels.emplace_back((u + 0.5f) / supersample - 0.5f, (v + 0.5f) / supersample - 0.5f);
  std::vector<cv::Point2f> normalized;
  cv::undistortPoints(pixels, normalized, camera.camera_matrix, camera.distortion);
  const RigidPose camera_to_surface = surface_to_camera.Inverse();
  const cv::Vec3d origin = camera_to_surface.translation;
  const double texels_x = texture.cols / texture_area_mm.width;
  const double texels_y = texture.rows / texture_area_mm.height;
  cv::Mat map_x(height, width, CV_32F), map_y(height, width, CV_32F);
  for (int i = 0; i < width * height; ++i) {
    const cv::Vec3d ray =
        camera_to_surface.rotation * cv::Vec3d(normalized[i].x, normalized[i].y, 1);
    const double s = -origin[2] / ray[2];
    float tx = -1e6f, ty = -1e6f;  // off the texture: background
    if (ray[2] != 0 && s > 0) {
      tx = static_cast<float>((origin[0] + s * ray[0] - texture_area_mm.x) * texels_x - 0.5);
      ty = static_cast<float>((origin[1] + s * ray[1] - texture_area_mm.y) * texels_y - 0.5);
    }
    map_x.at<float>(i) = tx;
    map_y.at<float>(i) = ty;
  }
  cv::Mat source, rendered, out;
  texture.convertTo(source, CV_32F);
  cv::remap(source, rendered, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(background));
  cv::resize(rendered, out, camera.image_size, 0, 0, cv::INTER_AREA);
  return out;
}

cv::Mat CalibrationPatternTexture(const BoardSpec& board, double px_per_mm, cv::Rect2d* area_mm) {
  const int squares_x = board.inner_corners.width + 1, squares_y = board.inner_corners.height + 1;
  const double s = board.square_mm;
  // One square of cardboard around the squares; the first inner corner is the origin.
  *area_mm = cv::Rect2d(-2 * s, -2 * s, (squares_x + 2) * s, (squares_y + 2) * s);
  const int side = static_cast<int>(std::lround(s * px_per_mm));
  cv::Mat texture((squares_y + 2) * side, (squares_x + 2) * side, CV_32F, cv::Scalar(1));
  for (int row = 0; row < squares_y; ++row)
    for (int column = 0; column < squares_x; ++column)
      if ((row + column) % 2 == 0)
        texture(cv::Rect((column + 1) * side, (row + 1) * side, side, side)).setTo(0);
  return texture;
}

RigidPose RandomBoardPose(const ThermalRig& rig, const BoardSpec& board, SceneRandom* random) {
  const std::vector<cv::Point3f> corners = BoardCorners(board);
  const cv::Point2d centre((board.inner_corners.width - 1) * board.square_mm / 2,
                           (board.inner_corners.height - 1) * board.square_mm / 2);
  for (;;) {
    const RigidPose board_to_visible =
        LookAtSurface(centre, random->Uniform(300, 500), random->Uniform(0, 35),
                      random->Uniform(0, 360), random->Uniform(-15, 15));
    // Shift the board across the view so the views differ in where the corners fall.
    RigidPose shifted = board_to_visible;
    shifted.translation += cv::Vec3d(random->Uniform(-60, 60), random->Uniform(-45, 45), 0);
    const RigidPose board_to_thermal = rig.visible_to_thermal.Compose(shifted);
    if (InsideImage(rig.visible, shifted, corners, 40) &&
        InsideImage(rig.thermal, board_to_thermal, corners, 10))
      return shifted;
  }
}

CalibrationPair RenderCalibrationPair(const ThermalRig& rig, const BoardSpec& board,
                                      const RigidPose& board_to_visible, SceneRandom* random) {
  cv::Rect2d area;
  const cv::Mat cardboard = CalibrationPatternTexture(board, 4.0, &area);
  CalibrationPair pair;
  pair.board_to_visible = board_to_visible;
  // Visible: light cardboard (200), dark screen in the holes (35), a grey room around.
  cv::Mat visible = RenderPlane(rig.visible, board_to_visible, cardboard, area, 0.6, 2);
  visible = visible * 165.0 + 35.0;
  pair.visible = VisibleFrame(visible, 2.0, random);
  // Thermal: the screen's warmth through the holes, optics blur, NETD noise.
  const RigidPose board_to_thermal = rig.visible_to_thermal.Compose(board_to_visible);
  cv::Mat thermal = RenderPlane(rig.thermal, board_to_thermal, cardboard, area, 0.9, 4);
  thermal = thermal * (kCardboardC - kScreenC) + kScreenC;
  cv::GaussianBlur(thermal, thermal, cv::Size(0, 0), 0.6);
  AddNoise(&thermal, kNetdK, random);
  thermal.convertTo(pair.thermal, CV_16U, 100.0, 27315.0);
  return pair;
}

RigidPose LookAtSurface(const cv::Point2d& look_at_mm, double distance_mm, double tilt_deg,
                        double azimuth_deg, double roll_deg) {
  // The camera starts fronto-parallel (its axes along the surface's: x right, y down, z
  // into the surface), is tilted about an axis in the surface plane, then rolled.
  const double a = azimuth_deg * kDegree;
  const cv::Vec3d tilt_axis(std::cos(a), std::sin(a), 0);
  cv::Matx33d tilt, roll;
  cv::Rodrigues(tilt_axis * (tilt_deg * kDegree), tilt);
  cv::Rodrigues(cv::Vec3d(0, 0, roll_deg * kDegree), roll);
  const cv::Matx33d camera_to_surface = tilt * roll;  // columns: camera axes in the surface
  const cv::Vec3d axis = camera_to_surface * cv::Vec3d(0, 0, 1);
  const cv::Vec3d centre = cv::Vec3d(look_at_mm.x, look_at_mm.y, 0) - distance_mm * axis;
  RigidPose pose;
  pose.rotation = camera_to_surface.t();
  pose.translation = -(pose.rotation * centre);
  return pose;
}

cv::Mat VisibleFrame(const cv::Mat& rendered, double noise_sigma, SceneRandom* random) {
  cv::Mat noisy = rendered.clone();
  AddNoise(&noisy, noise_sigma, random);
  cv::Mat frame;
  noisy.convertTo(frame, CV_8U);
  return frame;
}

}  // namespace handar
