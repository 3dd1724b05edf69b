// BoxBlur3 against cv::blur(3x3, BORDER_REPLICATE): identical floats on temperature
// contrasts as the touch detector makes them (16-bit centikelvin frames, simulated and
// random, converted to K about a surface temperature), on sizes down to one pixel.
#include "thermal/box_blur.h"

#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgproc.hpp>

#include "synth/thermal_protocol.h"
#include "synth/thermal_scene.h"

namespace handar {
namespace {

void ExpectSameAsOpenCv(const cv::Mat& frame, float surface_ck, BoxBlur3* ours) {
  cv::Mat contrast, expected, blurred;
  frame.convertTo(contrast, CV_32F, 0.01, -surface_ck * 0.01);
  cv::blur(contrast, expected, {3, 3}, {-1, -1}, cv::BORDER_REPLICATE);
  ours->Apply(contrast, &blurred);
  ASSERT_EQ(blurred.size(), expected.size());
  EXPECT_EQ(std::memcmp(blurred.data, expected.data, expected.total() * sizeof(float)), 0)
      << "largest difference " << cv::norm(blurred, expected, cv::NORM_INF);
}

TEST(BoxBlur3, MatchesCvBlurOnSimulatedThermalFrames) {
  ThermalSceneSpec spec =
      ProtocolSequence(SimulatedUsers()[0], "paper", ProtocolAction::kTouch, 21);
  spec.frames = 60;
  ThermalSceneSimulator sim(spec);
  BoxBlur3 ours;
  cv::Mat frame;
  double t;
  int frames = 0;
  while (sim.Next(&frame, &t)) {
    double mean = cv::mean(frame)[0];
    ExpectSameAsOpenCv(frame, static_cast<float>(mean), &ours);
    ++frames;
  }
  EXPECT_EQ(frames, 60);
}

TEST(BoxBlur3, MatchesCvBlurOnRandomFramesAndSmallSizes) {
  BoxBlur3 ours;
  cv::RNG rng(5);
  for (const cv::Size size : {cv::Size(160, 120), cv::Size(17, 9), cv::Size(2, 3), cv::Size(1, 5),
                              cv::Size(4, 1), cv::Size(1, 1)}) {
    SCOPED_TRACE(testing::Message() << size);
    cv::Mat frame(size, CV_16UC1);
    rng.fill(frame, cv::RNG::UNIFORM, 29000, 31500);
    ExpectSameAsOpenCv(frame, 30000.0f, &ours);
    ExpectSameAsOpenCv(frame, 30415.0f, &ours);
  }
}

}  // namespace
}  // namespace handar
