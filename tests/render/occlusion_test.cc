// Hands in front of the model (Renderer::SetOccluder), the contact shadow and
// multisampled anti-aliasing, on squares whose every pixel is known.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "render/contact_shadow.h"
#include "render/gltf_model.h"
#include "render/renderer.h"
#include "test_scenes.h"

namespace handar {
namespace {

const CameraIntrinsics kCamera{300, 300, 159.5, 119.5, 320, 240};
const cv::Vec3b kGrey(90, 100, 110);

// A saturated white square of 0.2 m at 0.5 m: 120 px wide, centred on the image.
struct SquareScene {
  explicit SquareScene(int msaa = 0)
      : square(testing::SquareModel(0.2, testing::EmissiveMaterial({10, 10, 10}))) {
    context = CreateOsmesaContext({320, 240});
    RendererOptions options;
    options.msaa_samples = msaa;
    renderer = std::make_unique<Renderer>(context.get(), options);
    renderer->SetCamera(kCamera, 0.05, 10);
    gpu = renderer->Upload(square);
  }
  cv::Mat Draw(const cv::Vec3d& rvec, const cv::Mat& depth = cv::Mat(),
               const cv::Mat& coverage = cv::Mat()) {
    renderer->BeginFrame(background);
    if (!depth.empty()) renderer->SetOccluder(depth, coverage);
    renderer->DrawModel(*gpu, ModelPose(square), PoseMatrix(rvec, {0, 0, 0.5}));
    renderer->EndFrame();
    cv::Mat frame;
    renderer->ReadColor(&frame);
    return frame;
  }
  cv::Mat background{240, 320, CV_8UC3, cv::Scalar(kGrey)};
  GltfModel square;
  std::unique_ptr<RenderContext> context;
  std::unique_ptr<Renderer> renderer;
  std::shared_ptr<GpuModel> gpu;
};

TEST(Occluder, NearerPixelsHideTheModelAndFartherOnesDoNot) {
  SquareScene scene;
  // Left half: a hand at 0.3 m, in front of the square; right half: at 0.7 m, behind it.
  cv::Mat depth(240, 320, CV_32F, cv::Scalar(0.7f));
  depth.colRange(0, 160).setTo(0.3f);
  cv::Mat coverage(240, 320, CV_8U, cv::Scalar(255));
  const cv::Mat frame = scene.Draw({0, 0, 0}, depth, coverage);
  EXPECT_EQ(frame.at<cv::Vec3b>(120, 120), kGrey);                      // hidden
  EXPECT_EQ(frame.at<cv::Vec3b>(120, 200), cv::Vec3b(255, 255, 255));  // in front of the hand
  EXPECT_EQ(frame.at<cv::Vec3b>(10, 10), kGrey);                        // background stays

  // No coverage, or no depth, occludes nothing; half coverage blends half.
  coverage.colRange(0, 130).setTo(0);
  coverage.colRange(130, 160).setTo(128);
  depth.rowRange(0, 120).setTo(0);
  const cv::Mat soft = scene.Draw({0, 0, 0}, depth, coverage);
  EXPECT_EQ(soft.at<cv::Vec3b>(150, 110), cv::Vec3b(255, 255, 255));   // coverage 0
  EXPECT_EQ(soft.at<cv::Vec3b>(100, 140), cv::Vec3b(255, 255, 255));   // depth 0
  const cv::Vec3b half = soft.at<cv::Vec3b>(150, 140);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(half[c], (255 + kGrey[c]) / 2.0, 2) << c;

  // The occluder lasts one frame.
  const cv::Mat next = scene.Draw({0, 0, 0});
  EXPECT_EQ(next.at<cv::Vec3b>(120, 120), cv::Vec3b(255, 255, 255));
}

TEST(Occluder, WrongSizeOrTypeIsAnInputError) {
  SquareScene scene;
  scene.renderer->BeginFrame(scene.background);
  const cv::Mat coverage(240, 320, CV_8U, cv::Scalar(255));
  EXPECT_THROW(scene.renderer->SetOccluder(cv::Mat(240, 320, CV_8U), coverage), Error);
  EXPECT_THROW(scene.renderer->SetOccluder(cv::Mat(100, 100, CV_32F), coverage), Error);
  scene.renderer->EndFrame();
}

// Pixels whose colour is neither the background's nor the square's.
int MixedPixels(const cv::Mat& frame) {
  int mixed = 0;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const cv::Vec3b p = frame.at<cv::Vec3b>(y, x);
      if (p != kGrey && p != cv::Vec3b(255, 255, 255)) ++mixed;
    }
  return mixed;
}

TEST(Multisampling, SmoothsTheEdgesOfATurnedSquare) {
  SquareScene aliased(0), smooth(4);
  EXPECT_EQ(aliased.renderer->msaa_samples(), 0);
  EXPECT_EQ(smooth.renderer->msaa_samples(), 4);
  const cv::Vec3d turned(0, 0, 0.5);  // about 29 degrees in the image plane
  const cv::Mat hard = aliased.Draw(turned), soft = smooth.Draw(turned);
  EXPECT_EQ(MixedPixels(hard), 0);
  // The square's outline is about 4 x 120 px long: most edge pixels are partly covered.
  EXPECT_GT(MixedPixels(soft), 300);
  // The same square: coverage agrees within the edge pixels' share.
  cv::Mat hard_grey, soft_grey;
  cv::cvtColor(hard, hard_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(soft, soft_grey, cv::COLOR_BGR2GRAY);
  EXPECT_NEAR(cv::sum(hard_grey)[0] / cv::sum(soft_grey)[0], 1.0, 0.005);
  // Depth is resolved for reading too.
  cv::Mat depth;
  smooth.renderer->ReadDepth(&depth);
  EXPECT_NEAR(depth.at<float>(120, 160), 0.5f, 1e-3f);
  EXPECT_EQ(depth.at<float>(5, 5), 0.0f);
}

TEST(Multisampling, HidesBehindAnOccluderAsWithout) {
  SquareScene smooth(4);
  cv::Mat depth(240, 320, CV_32F, cv::Scalar(0.3f));
  const cv::Mat coverage(240, 320, CV_8U, cv::Scalar(255));
  const cv::Mat frame = smooth.Draw({0, 0, 0.5}, depth, coverage);
  EXPECT_EQ(cv::norm(frame, smooth.background, cv::NORM_INF), 0);
}

TEST(ContactShadow, IsDarkestUnderTheBaseAndFadesAway) {
  const GltfModel teapot = LoadGltf(DataPath("assets/models/teapot.glb"));
  const ContactShadowImage shadow = MakeContactShadow(teapot, ModelPose(teapot), 64);
  ASSERT_EQ(shadow.rgba.size(), cv::Size(64, 64));
  cv::Mat planes[4];
  cv::split(shadow.rgba, planes);
  EXPECT_EQ(cv::countNonZero(planes[0]), 0);  // black
  const cv::Mat& alpha = planes[3];
  EXPECT_GT(alpha.at<uchar>(32, 32), 150);    // under the pot's body
  EXPECT_LT(alpha.at<uchar>(1, 1), 5);        // the padding fades to nothing
  EXPECT_LT(shadow.x0, shadow.x1);
  EXPECT_NEAR(shadow.x1 - shadow.x0, shadow.z1 - shadow.z0, 1e-5);
}

TEST(ContactShadow, DarkensThePlaneAroundTheModelOnly) {
  testing::Offscreen offscreen({320, 240});
  offscreen.renderer->SetCamera(kCamera, 0.05, 10);
  const GltfModel teapot = LoadGltf(DataPath("assets/models/teapot.glb"));
  const auto gpu = offscreen.renderer->Upload(teapot);
  const ModelPose pose(teapot);
  // Looking down at the pot (0.21 m long) from above and in front, 0.6 m away.
  const cv::Matx44d place = PoseMatrix({-2.3, 0, 0}, {0, 0, 0.6});
  const cv::Mat white(240, 320, CV_8UC3, cv::Scalar::all(200));
  cv::Mat plain, shaded;
  for (int pass = 0; pass < 2; ++pass) {
    offscreen.renderer->BeginFrame(white);
    if (pass == 1) offscreen.renderer->DrawContactShadow(*gpu, pose, place, 0.8f);
    offscreen.renderer->DrawModel(*gpu, pose, place);
    offscreen.renderer->EndFrame();
    offscreen.renderer->ReadColor(pass == 0 ? &plain : &shaded);
  }
  cv::Mat darker;
  cv::compare(cv::abs(plain - shaded), 0, darker, cv::CMP_GT);
  cv::cvtColor(darker, darker, cv::COLOR_BGR2GRAY);
  const int changed = cv::countNonZero(darker);
  EXPECT_GT(changed, 200);
  EXPECT_LT(changed, 320 * 240 / 4);
  EXPECT_EQ(plain.at<cv::Vec3b>(5, 5), shaded.at<cv::Vec3b>(5, 5));
  EXPECT_LE(cv::sum(shaded)[0], cv::sum(plain)[0]);
}

}  // namespace
}  // namespace handar
