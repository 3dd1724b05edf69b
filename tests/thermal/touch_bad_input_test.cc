// The touch detector fed directly (as a live thermal camera feeds it, without the sequence
// reader's repairs): frames that change size, no-data pixels at 0 or 65535, a frame
// wholly of one value, and frames of the wrong type give clear errors or no touch, never
// a crash.
#include <gtest/gtest.h>

#include "core/errors.h"
#include "thermal/touch_detector.h"

namespace handar {
namespace {

cv::Mat Surface(cv::Size size, double celsius) {
  return cv::Mat(size, CV_16UC1, cv::Scalar(celsius * 100 + 27315));
}

TEST(TouchDetectorBadInput, MixedSizesNoDataPixelsAndFlatFramesGiveNoTouch) {
  TouchDetector detector(TouchDetectorParams{}, 2.0);
  std::vector<TouchEvent> events;
  int reported = 0;
  double t = 0;
  for (int i = 0; i < 40; ++i, t += 1.0 / 30) {
    cv::Mat frame = Surface(i % 3 == 1 ? cv::Size(80, 60) : cv::Size(160, 120), 25);
    if (i % 4 == 0) frame(cv::Rect(10, 10, 4, 4)).setTo(0);      // dead pixels
    if (i % 4 == 2) frame(cv::Rect(30, 20, 3, 3)).setTo(65535);  // saturated pixels
    if (i % 5 == 0) frame.setTo(65535);                           // a frame of no data
    ASSERT_NO_THROW(detector.Process(frame, t, i, &events)) << i;
    reported += static_cast<int>(events.size());
  }
  // Dead and saturated pixels appear and vanish without a hand before them: not touches.
  EXPECT_EQ(reported, 0);
}

TEST(TouchDetectorBadInput, WrongFrameTypesAreInputErrors) {
  TouchDetector detector(TouchDetectorParams{}, 2.0);
  std::vector<TouchEvent> events;
  for (const cv::Mat& bad : {cv::Mat(120, 160, CV_8UC1, cv::Scalar(100)),
                             cv::Mat(120, 160, CV_16UC3, cv::Scalar(30000, 30000, 30000)),
                             cv::Mat(120, 160, CV_32F, cv::Scalar(25))}) {
    try {
      detector.Process(bad, 0, 0, &events);
      ADD_FAILURE() << "no error for type " << bad.type();
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_NE(std::string(e.what()).find("16-bit"), std::string::npos);
    }
  }
  // An empty frame too.
  EXPECT_THROW(detector.Process(cv::Mat(), 0, 0, &events), Error);
}

}  // namespace
}  // namespace handar
