// Widgets drawn on the located surface against hand-computed pixels: a key on a surface
// facing the camera 500 mm away at f = 500 px (1 px per mm) covers exactly the pixels its
// rectangle does, with depth 500 mm; on a tilted surface its outline's corners land where
// cv::projectPoints puts them; a press lights the key, a slider shows its value as a bar;
// without a surface pose the layout falls back to the corner panel. Read back from OSMesa.
#include "app/widget_view.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "render/render_context.h"
#include "render/renderer.h"

namespace handar {
namespace {

const CameraIntrinsics kCamera{500, 500, 319.5, 239.5, 640, 480};

struct Rendered {
  cv::Mat color, depth;
};

Rendered Render(const WidgetLayout& layout, const SurfaceMapping* surface,
                const std::vector<WidgetPress>& presses = {}) {
  const auto context = CreateOsmesaContext({kCamera.width, kCamera.height});
  Renderer renderer(context.get());
  renderer.SetCamera(kCamera, 10, 10000);
  WidgetView view(kCamera);
  Overlay overlay;
  view.Add(layout, surface, presses, {}, presses.empty() ? 0 : presses.back().t, &overlay);
  EXPECT_EQ(view.on_surface(), surface && surface->surface_to_visible);
  renderer.BeginFrame(cv::Mat(kCamera.height, kCamera.width, CV_8UC3, cv::Scalar(0, 0, 0)));
  renderer.DrawOverlay(overlay);
  renderer.EndFrame();
  Rendered r;
  renderer.ReadColor(&r.color);
  renderer.ReadDepth(&r.depth);
  return r;
}

SurfaceMapping SurfaceAt(const RigidPose& surface_to_visible) {
  SurfaceMapping surface;
  surface.surface_to_visible = surface_to_visible;
  return surface;
}

// Pixels the widgets drew (anything brighter than the black background).
cv::Mat Drawn(const cv::Mat& color) {
  cv::Mat grey, mask;
  cv::cvtColor(color, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 10, 255, cv::THRESH_BINARY);
  return mask;
}

TEST(WidgetView, KeyFacingTheCameraCoversItsRectangleAtOnePixelPerMm) {
  const WidgetLayout layout{"one", {{"k", "button", {100, 50, 50, 40}, "K"}}};
  // Surface origin at (-120, -80, 500) in the camera: surface (x, y) is seen at pixel
  // (x - 120 + 319.5, y - 80 + 239.5). The key is drawn inset by kGapMm = 1 mm on each
  // side, x 101..149 and y 51..89 mm: pixels whose centres lie inside are columns
  // 301..348 (300.5 to 348.5) and rows 211..248 (210.5 to 248.5).
  const SurfaceMapping surface = SurfaceAt({cv::Matx33d::eye(), {-120, -80, 500}});
  const Rendered r = Render(layout, &surface);
  const cv::Rect box = cv::boundingRect(Drawn(r.color));
  EXPECT_NEAR(box.x, 301, 1);
  EXPECT_NEAR(box.y, 211, 1);
  EXPECT_NEAR(box.br().x - 1, 348, 1);
  EXPECT_NEAR(box.br().y - 1, 248, 1);
  EXPECT_GE(cv::countNonZero(Drawn(r.color)), 47 * 37);  // filled, not an outline
  // In the surface plane: 500 mm along the optical axis.
  EXPECT_NEAR(r.depth.at<float>(230, 325), 500, 0.5);
  // The label is on the face: bright text pixels (over the dark key) in the key's middle.
  cv::Mat grey, text;
  cv::cvtColor(r.color(box), grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, text, 128, 255, cv::THRESH_BINARY);
  EXPECT_GT(cv::countNonZero(text), 30);
  const cv::Rect text_box = cv::boundingRect(text);
  EXPECT_NEAR(text_box.x + text_box.width / 2.0, box.width / 2.0, 3);
  EXPECT_NEAR(text_box.y + text_box.height / 2.0, box.height / 2.0, 3);
}

TEST(WidgetView, KeyCornersOnATiltedSurfaceLandWhereTheyProject) {
  const WidgetLayout layout{"one", {{"k", "button", {0, 0, 60, 40}, "K"}}};
  const cv::Vec3d rvec(0.5, -0.35, 0.2), tvec(-20, -10, 420);
  const SurfaceMapping surface = SurfaceAt(RigidPose::FromRvecTvec(rvec, tvec));
  const Rendered r = Render(layout, &surface);
  std::vector<cv::Point3d> corners{{1, 1, 0}, {59, 1, 0}, {59, 39, 0}, {1, 39, 0}};
  std::vector<cv::Point2d> expected;
  const cv::Matx33d k(kCamera.fx, 0, kCamera.cx, 0, kCamera.fy, kCamera.cy, 0, 0, 1);
  cv::projectPoints(corners, rvec, tvec, k, cv::noArray(), expected);
  // The drawn region's outline, reduced to its four corners.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(Drawn(r.color), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  std::vector<cv::Point> quad;
  cv::approxPolyDP(contours[0], quad, 2.0, true);
  ASSERT_EQ(quad.size(), 4u);
  for (const cv::Point2d& e : expected) {
    double nearest = 1e9;
    for (const cv::Point& q : quad) nearest = std::min(nearest, cv::norm(cv::Point2d(q) - e));
    // A contour runs through the outermost covered pixel centres, which at an acute
    // corner can sit a pixel or two inside it.
    EXPECT_LT(nearest, 2.0) << e;
  }
  // Covered pixels against the projected quad filled (1/256 px vertices): they differ only
  // along its edges (the perimeter here is ~270 px).
  std::vector<cv::Point> polygon;
  for (const cv::Point2d& e : expected)
    polygon.emplace_back(cvRound(e.x * 256), cvRound(e.y * 256));
  cv::Mat filled = cv::Mat::zeros(kCamera.height, kCamera.width, CV_8UC1);
  cv::fillConvexPoly(filled, polygon, cv::Scalar(255), cv::LINE_8, 8);
  cv::Mat differ;
  cv::bitwise_xor(filled, Drawn(r.color), differ);
  EXPECT_LT(cv::countNonZero(differ), 150);
  EXPECT_GT(cv::countNonZero(filled), 2000);  // 2402: a real quad, not a sliver
  // Depth at the key's centre is the centre's distance along the optical axis.
  const cv::Vec3d centre = RigidPose::FromRvecTvec(rvec, tvec).Apply({30, 20, 0});
  std::vector<cv::Point2d> centre_px;
  cv::projectPoints(std::vector<cv::Point3d>{{30, 20, 0}}, rvec, tvec, k, cv::noArray(), centre_px);
  EXPECT_NEAR(r.depth.at<float>(cvRound(centre_px[0].y), cvRound(centre_px[0].x)), centre[2], 1.0);
}

TEST(WidgetView, PressLightsTheKeyAndASliderShowsItsValue) {
  const WidgetLayout layout{"mixed",
                            {{"a", "button", {0, 0, 40, 40}, "A"},
                             {"b", "button", {40, 0, 40, 40}, "B"},
                             {"s", "slider", {0, 50, 100, 20}, "S"}}};
  const SurfaceMapping surface = SurfaceAt({cv::Matx33d::eye(), {-50, -35, 500}});
  // Surface (x, y) at pixel (x - 50 + 319.5, y - 35 + 239.5).
  const auto pixel = [](double x, double y) {
    return cv::Point(cvRound(x + 269.5), cvRound(y + 204.5));
  };
  const std::vector<WidgetPress> presses{{"b", 3, 1.0, {60, 20}, std::nullopt},
                                         {"s", 3, 1.0, {25, 60}, 0.25}};
  const Rendered r = Render(layout, &surface, presses);
  const cv::Vec3b a = r.color.at<cv::Vec3b>(pixel(5, 5)), b = r.color.at<cv::Vec3b>(pixel(45, 5));
  EXPECT_GT(b[1], b[0] + 60) << b;            // lit: green
  EXPECT_LT(std::abs(a[1] - a[0]), 30) << a;  // not lit: grey
  // The bar fills the slider's first quarter (x 1..25.75 mm of the inset track).
  const cv::Vec3b filled = r.color.at<cv::Vec3b>(pixel(10, 53)),
                  empty = r.color.at<cv::Vec3b>(pixel(60, 53));
  EXPECT_GT(filled[2], filled[0] + 60) << filled;  // orange over the track
  EXPECT_LT(std::abs(empty[2] - empty[0]), 30) << empty;
}

TEST(WidgetView, OnAMeshTheQuadLiesAtTheMeshsHeightUnderTheWidget) {
  // A box top 20 mm toward the camera (z = -20) over x, y in [0, 100].
  const SurfaceMesh box{{{0, 0, -20}, {100, 0, -20}, {100, 100, -20}, {0, 100, -20}},
                        {{0, 1, 2}, {0, 2, 3}}};
  const RigidPose pose = RigidPose::FromRvecTvec({0.3, 0.1, 0}, {-50, -50, 400});
  const Widget key{"k", "button", {10, 20, 30, 25}, "K"};
  const OverlayWidget on_box = WidgetView::SurfaceQuad(key, pose, box);
  EXPECT_LT(cv::norm(on_box.tvec - pose.Apply({25, 32.5, -20})), 1e-9);
  EXPECT_LT(cv::norm(on_box.rvec - pose.Rvec()), 1e-9);
  EXPECT_FLOAT_EQ(on_box.size.width, 30 - 2 * WidgetView::kGapMm);
  EXPECT_FLOAT_EQ(on_box.size.height, 25 - 2 * WidgetView::kGapMm);
  // Off the mesh (and on the plane) it lies at z = 0.
  const Widget beside{"b", "button", {200, 20, 30, 25}, "B"};
  EXPECT_LT(cv::norm(WidgetView::SurfaceQuad(beside, pose, box).tvec - pose.Apply({215, 32.5, 0})),
            1e-9);
}

TEST(WidgetView, WithoutASurfacePoseTheLayoutIsTheCornerPanel) {
  const WidgetLayout layout{"one", {{"k", "button", {100, 50, 50, 40}, "K"}}};
  const SurfaceMapping no_pose;  // a surface for the thermal camera only
  const Rendered r = Render(layout, &no_pose);
  const cv::Rect box = cv::boundingRect(Drawn(r.color));
  // 1.5 px per mm, 10 px from the lower right corner: 75 x 60 px ending at (629, 469).
  EXPECT_NEAR(box.br().x, 630, 3);
  EXPECT_NEAR(box.br().y, 470, 3);
  EXPECT_NEAR(box.width, 75, 4);
  EXPECT_NEAR(box.height, 60, 4);
  EXPECT_FLOAT_EQ(r.depth.at<float>(box.y + box.height / 2, box.x + box.width / 2), 0);
}

}  // namespace
}  // namespace handar
