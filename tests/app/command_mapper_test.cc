// The command mapper against hand-computed transforms: rates per second whatever the
// frame rate, rotation about the named axis, clamped zoom, stalls, reset.
#include "app/command_mapper.h"

#include <gtest/gtest.h>

#include <cmath>

namespace handar {
namespace {

ModelTransform RunFor(const std::string& command, double seconds, double fps,
                      const CommandMapperParams& params = {}) {
  CommandMapper mapper(params);
  const int frames = static_cast<int>(std::lround(seconds * fps));
  for (int i = 0; i <= frames; ++i) mapper.Process(command, i / fps);
  return mapper.transform();
}

TEST(CommandMapper, ZoomIsPerSecondWhateverTheFrameRate) {
  CommandMapperParams params;
  params.zoom_per_s = 1.5;
  for (double fps : {10.0, 30.0, 60.0, 144.0}) {
    EXPECT_NEAR(RunFor("zoom_in", 1.0, fps, params).scale, 1.5, 1e-9) << fps;
    EXPECT_NEAR(RunFor("zoom_out", 2.0, fps, params).scale, 1 / 2.25, 1e-9) << fps;
  }
}

TEST(CommandMapper, ZoomStaysWithinItsLimits) {
  CommandMapperParams params;
  params.max_scale = 2;
  params.min_scale = 0.5;
  EXPECT_DOUBLE_EQ(RunFor("zoom_in", 10, 30, params).scale, 2);
  EXPECT_DOUBLE_EQ(RunFor("zoom_out", 10, 30, params).scale, 0.5);
}

TEST(CommandMapper, RotatesAboutTheNamedAxis) {
  CommandMapperParams params;
  params.rotate_deg_per_s = 90;
  // One second at 90 deg/s about z: x → y, y → -x.
  const cv::Matx33d rz = RunFor("rotate_z", 1.0, 30, params).rotation;
  const cv::Matx33d expected_z(0, -1, 0, 1, 0, 0, 0, 0, 1);
  const cv::Matx33d rx = RunFor("rotate_x", 1.0, 60, params).rotation;
  const cv::Matx33d expected_x(1, 0, 0, 0, 0, -1, 0, 1, 0);
  const cv::Matx33d ry = RunFor("rotate_y", 2.0, 25, params).rotation;  // 180 degrees
  const cv::Matx33d expected_y(-1, 0, 0, 0, 1, 0, 0, 0, -1);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(rz.val[i], expected_z.val[i], 1e-9);
    EXPECT_NEAR(rx.val[i], expected_x.val[i], 1e-9);
    EXPECT_NEAR(ry.val[i], expected_y.val[i], 1e-9);
  }
}

TEST(CommandMapper, TranslatesAndResets) {
  CommandMapperParams params;
  params.translate_mm_per_s = 40;
  CommandMapper mapper(params);
  for (int i = 0; i <= 15; ++i) mapper.Process(std::string("translate_y-"), i / 30.0);
  EXPECT_NEAR(mapper.transform().translation_mm[1], -20, 1e-9);
  EXPECT_NEAR(mapper.transform().Matrix()(1, 3), -20, 1e-9);
  for (int i = 16; i <= 30; ++i) mapper.Process(std::string("zoom_in"), i / 30.0);
  EXPECT_GT(mapper.transform().scale, 1);
  mapper.Process(std::string("reset"), 1.1);
  EXPECT_EQ(mapper.transform().scale, 1);
  EXPECT_EQ(mapper.transform().translation_mm, cv::Vec3d(0, 0, 0));
}

TEST(CommandMapper, NoCommandOrUnknownNamesLeaveTheModel) {
  CommandMapper mapper(CommandMapperParams{});
  mapper.Process(std::nullopt, 0);
  mapper.Process(std::string("wave"), 0.5);
  mapper.Process(std::nullopt, 1.0);
  EXPECT_EQ(mapper.transform().scale, 1);
  EXPECT_FALSE(CommandMapper::IsCommand("wave"));
  EXPECT_FALSE(CommandMapper::IsCommand("rotate_w"));
  EXPECT_TRUE(CommandMapper::IsCommand("translate_x+"));
}

TEST(CommandMapper, AStallCountsAsTheLongestStep) {
  CommandMapperParams params;
  params.zoom_per_s = 2;
  params.max_step_s = 0.2;
  CommandMapper mapper(params);
  mapper.Process(std::string("zoom_in"), 0);
  mapper.Process(std::string("zoom_in"), 5);  // five seconds without a frame
  EXPECT_NEAR(mapper.transform().scale, std::pow(2.0, 0.2), 1e-9);
}

}  // namespace
}  // namespace handar
