// Materials as drawn: every alpha mode (opaque ignores alpha, mask cuts at the cutoff,
// blend composites back to front whatever the queue order), a whole model's opacity,
// single- and double-sided faces, vertex colours and indexed vs non-indexed geometry.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "test_scenes.h"

namespace handar {
namespace {

using testing::EmissiveMaterial;
using testing::Offscreen;
using testing::SquareModel;

const CameraIntrinsics kCamera{200, 200, 79.5, 59.5, 160, 120};
const cv::Scalar kGrey(128, 128, 128);

class MaterialTest : public ::testing::Test {
 protected:
  MaterialTest() : offscreen_({160, 120}) { offscreen_.renderer->SetCamera(kCamera, 0.05, 10); }

  // Renders the models at their poses over a grey background, at `opacity`.
  cv::Mat Render(const std::vector<std::pair<const GltfModel*, cv::Matx44d>>& models,
                 float opacity = 1.0f) {
    std::vector<std::shared_ptr<GpuModel>> gpus;
    offscreen_.renderer->BeginFrame(cv::Mat(120, 160, CV_8UC3, kGrey));
    for (const auto& [model, pose] : models) {
      gpus.push_back(offscreen_.renderer->Upload(*model));
      offscreen_.renderer->DrawModel(*gpus.back(), ModelPose(*model), pose, opacity);
    }
    offscreen_.renderer->EndFrame();
    cv::Mat frame;
    offscreen_.renderer->ReadColor(&frame);
    return frame;
  }
  cv::Mat Render(const GltfModel& model,
                 const cv::Matx44d& pose = PoseMatrix({0, 0, 0}, {0, 0, 1})) {
    return Render({{&model, pose}});
  }

  Offscreen offscreen_;
};

cv::Vec3b At(const cv::Mat& frame, int x, int y) { return frame.at<cv::Vec3b>(y, x); }

// Emissive 1 in a channel: ACES(1) = 0.80, sRGB-encoded to 231.
constexpr int kLit = 231;

TEST_F(MaterialTest, OpaqueIgnoresAlpha) {
  const cv::Mat frame =
      Render(SquareModel(0.3, EmissiveMaterial({1, 0, 0}, AlphaMode::kOpaque, 0.2f)));
  EXPECT_NEAR(At(frame, 80, 60)[2], kLit, 2);
  EXPECT_EQ(At(frame, 80, 60)[0], 0);
  EXPECT_EQ(At(frame, 2, 2), cv::Vec3b(128, 128, 128));
}

// A model fading out (a held pose, docs/pose.md): an opaque material blended over the
// background by the model's opacity, in the encoded values the framebuffer holds.
TEST_F(MaterialTest, AWholeModelFadesWithItsOpacity) {
  const GltfModel model = SquareModel(0.3, EmissiveMaterial({1, 0, 0}, AlphaMode::kOpaque));
  for (float opacity : {0.25f, 0.5f}) {
    const cv::Mat frame = Render({{&model, PoseMatrix({0, 0, 0}, {0, 0, 1})}}, opacity);
    EXPECT_NEAR(At(frame, 80, 60)[2], opacity * kLit + (1 - opacity) * 128, 3) << opacity;
    EXPECT_NEAR(At(frame, 80, 60)[0], (1 - opacity) * 128, 3) << opacity;
    EXPECT_EQ(At(frame, 2, 2), cv::Vec3b(128, 128, 128));
  }
}

TEST_F(MaterialTest, MaskCutsAtTheCutoff) {
  GltfModel model = SquareModel(0.3, EmissiveMaterial({1, 0, 0}, AlphaMode::kMask));
  // Alpha ramps 0 -> 1 from left to right in the texture: the left part is cut.
  cv::Mat ramp(4, 64, CV_8UC4);
  for (int x = 0; x < 64; ++x) ramp.col(x).setTo(cv::Scalar(255, 255, 255, x * 255.0 / 63));
  GltfTexture texture;
  texture.rgba = ramp;
  texture.min_filter = 9729;  // LINEAR: no mipmaps needed
  model.textures.push_back(texture);
  model.materials[0].base_color.texture = 0;
  for (float cutoff : {0.25f, 0.75f}) {
    model.materials[0].alpha_cutoff = cutoff;
    const cv::Mat frame = Render(model);
    // The square spans x = 80 +- 30 px; the cut is at u = cutoff.
    const int cut = static_cast<int>(std::lround(50 + 60 * cutoff));
    EXPECT_EQ(At(frame, cut - 3, 60), cv::Vec3b(128, 128, 128)) << "cutoff " << cutoff;
    EXPECT_NEAR(At(frame, cut + 3, 60)[2], kLit, 2) << "cutoff " << cutoff;
    EXPECT_EQ(At(frame, cut + 3, 60)[0], 0) << "mask output is opaque";
  }
}

TEST_F(MaterialTest, BlendCompositesBackToFrontInAnyQueueOrder) {
  const GltfModel near_red = SquareModel(0.3, EmissiveMaterial({1, 0, 0}, AlphaMode::kBlend, 0.5f));
  const GltfModel far_blue = SquareModel(0.3, EmissiveMaterial({0, 0, 1}, AlphaMode::kBlend, 0.5f));
  const cv::Matx44d near = PoseMatrix({0, 0, 0}, {0.02, 0, 0.9});
  const cv::Matx44d far = PoseMatrix({0, 0, 0}, {-0.02, 0, 1.1});
  const cv::Mat a = Render({{&near_red, near}, {&far_blue, far}});
  const cv::Mat b = Render({{&far_blue, far}, {&near_red, near}});
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0) << "the result depends on the queue order";
  // Back to front: blue over grey, then red over that (display values, alpha 0.5).
  const cv::Vec3b c = At(a, 80, 60);
  EXPECT_NEAR(c[2], 0.5 * kLit + 0.25 * 128, 3);
  EXPECT_NEAR(c[0], 0.5 * (0.5 * kLit + 0.5 * 128), 3);
}

TEST_F(MaterialTest, BlendedDrawsAfterOpaqueWithDepth) {
  // A blended square in front of an opaque one, queued first: still composited over it;
  // one behind the opaque square is hidden.
  const GltfModel glass = SquareModel(0.3, EmissiveMaterial({0, 0, 1}, AlphaMode::kBlend, 0.5f));
  const GltfModel wall = SquareModel(0.3, EmissiveMaterial({0, 1, 0}));
  const cv::Mat in_front = Render(
      {{&glass, PoseMatrix({0, 0, 0}, {0, 0, 0.9})}, {&wall, PoseMatrix({0, 0, 0}, {0, 0, 1.0})}});
  EXPECT_NEAR(At(in_front, 80, 60)[0], 0.5 * kLit, 3);
  EXPECT_NEAR(At(in_front, 80, 60)[1], 0.5 * kLit, 3);
  const cv::Mat behind = Render(
      {{&glass, PoseMatrix({0, 0, 0}, {0, 0, 1.1})}, {&wall, PoseMatrix({0, 0, 0}, {0, 0, 1.0})}});
  EXPECT_EQ(At(behind, 80, 60)[0], 0);
  EXPECT_NEAR(At(behind, 80, 60)[1], kLit, 2);
}

TEST_F(MaterialTest, BackFacesAreDrawnOnlyWhenDoubleSided) {
  GltfModel model = SquareModel(0.3, EmissiveMaterial({0, 1, 0}));
  const cv::Matx44d turned = PoseMatrix({0, M_PI, 0}, {0, 0, 1});  // its back to the camera
  EXPECT_EQ(At(Render(model, turned), 80, 60), cv::Vec3b(128, 128, 128));
  model.materials[0].double_sided = true;
  EXPECT_NEAR(At(Render(model, turned), 80, 60)[1], kLit, 2);
}

TEST_F(MaterialTest, IndexedAndNonIndexedDrawTheSame) {
  const cv::Matx44d tilted = PoseMatrix({0.3, 0.2, 0.1}, {0.01, 0, 1});
  const cv::Mat indexed = Render(SquareModel(0.3, EmissiveMaterial({1, 1, 0})), tilted);
  const cv::Mat flat = Render(SquareModel(0.3, EmissiveMaterial({1, 1, 0}), false), tilted);
  EXPECT_EQ(cv::norm(indexed, flat, cv::NORM_INF), 0);
  EXPECT_NEAR(At(indexed, 80, 60)[1], kLit, 2);
}

TEST_F(MaterialTest, VertexColoursMultiplyTheBaseColour) {
  GltfMaterial white;
  white.base_color_factor = glm::vec4(1);
  white.metallic_factor = 0;
  GltfModel model = SquareModel(0.3, white);
  model.meshes[0].primitives[0].colors.assign(4, glm::vec4(0, 1, 0, 1));  // green only
  offscreen_.renderer->SetLight(LightParams{});
  const cv::Vec3b c = At(Render(model), 80, 60);
  // Green diffuse; red and blue only from the white specular and the sky's tint.
  EXPECT_GT(c[1], 100);
  EXPECT_GT(c[1], 4 * c[0]);
  EXPECT_GT(c[1], 4 * c[2]);
}

TEST_F(MaterialTest, LightingFollowsTheKeyLight) {
  // A rough white square: brighter when the light faces it than at a grazing angle.
  GltfMaterial white;
  white.metallic_factor = 0;
  white.roughness_factor = 0.9f;
  const GltfModel model = SquareModel(0.3, white);
  LightParams light;
  light.ambient = 0;
  light.toward_light = {0, 0, -1};  // from the camera
  offscreen_.renderer->SetLight(light);
  const int facing = At(Render(model), 80, 60)[1];
  light.toward_light = {1, 0, -0.1};
  offscreen_.renderer->SetLight(light);
  const int grazing = At(Render(model), 80, 60)[1];
  EXPECT_GT(facing, grazing + 60);
}

TEST_F(MaterialTest, NormalMapsTiltTowardImageRightAndUp) {
  // Tangent-space normals (0.6, 0, 0.8) and (0, 0.6, 0.8): glTF's +X is image-right
  // and +Y image-up (texture rows run down). Each is brightest under the light it
  // leans toward.
  struct Case {
    cv::Vec4b rgba;
    cv::Vec3d toward, away;  // OpenCV camera frame: x right, y down, z forward
  };
  for (const Case& c : {Case{{204, 128, 230, 255}, {1, 0, -1}, {-1, 0, -1}},
                        Case{{128, 204, 230, 255}, {0, -1, -1}, {0, 1, -1}}}) {
    GltfMaterial rough;
    rough.metallic_factor = 0;
    rough.roughness_factor = 1;
    GltfModel model = SquareModel(0.3, rough);
    GltfTexture normal;
    normal.rgba = cv::Mat(4, 4, CV_8UC4, cv::Scalar(c.rgba[0], c.rgba[1], c.rgba[2], c.rgba[3]));
    normal.min_filter = 9729;
    model.textures.push_back(normal);
    model.materials[0].normal.texture = 0;
    testing::ComputeSquareTangents(&model);
    LightParams light;
    light.ambient = 0;
    light.toward_light = c.toward;
    offscreen_.renderer->SetLight(light);
    const int lit = At(Render(model), 80, 60)[1];
    light.toward_light = c.away;
    offscreen_.renderer->SetLight(light);
    const int unlit = At(Render(model), 80, 60)[1];
    EXPECT_GT(lit, unlit + 40) << "normal map " << c.rgba;
  }
}

}  // namespace
}  // namespace handar
