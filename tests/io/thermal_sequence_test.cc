// The thermal sequence reader and writer against the on-disk format of docs/architecture.md, and
// every way a folder can be wrong: clear errors or skipped frames with a count.
#include "io/thermal_sequence.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.h"

namespace handar {
namespace {
namespace fs = std::filesystem;

class ThermalSequence : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handar_seq_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void WritePng(const std::string& name, const cv::Mat& image) {
    ASSERT_TRUE(cv::imwrite((dir_ / name).string(), image));
  }
  void Text(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  static cv::Mat Celsius(double c, cv::Size size = {16, 12}) {
    return cv::Mat(size, CV_16UC1, cv::Scalar(CelsiusToCentikelvin(c)));
  }
  int ExitCodeOf(const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      message_ = e.what();
      return static_cast<int>(e.code());
    }
    return 0;
  }
  fs::path dir_;
  std::string message_;
};

TEST_F(ThermalSequence, WriterAndReaderRoundTripFramesTimesAndMeta) {
  {
    ThermalSequenceWriter writer(dir_.string(), {48.0, 1.75});
    for (int i = 0; i < 3; ++i) writer.Write(Celsius(20 + i), 0.5 + i / 48.0);
    writer.Finish();
  }
  ThermalSequenceSource source(dir_.string());
  EXPECT_EQ(source.FrameCount(), 3);
  EXPECT_DOUBLE_EQ(*source.meta().fps, 48.0);
  EXPECT_DOUBLE_EQ(*source.meta().mm_per_px, 1.75);
  Frame frame;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.Read(frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.t, 0.5 + i / 48.0, 1e-6);  // timestamps.txt, not fps
    EXPECT_EQ(frame.image.type(), CV_16UC1);
    EXPECT_NEAR(CentikelvinToCelsius(frame.image.at<uint16_t>(3, 3)), 20 + i, 0.01);
  }
  EXPECT_FALSE(source.Read(frame));
  EXPECT_EQ(source.skips().Total(), 0);
  for (const auto& entry : fs::directory_iterator(dir_))  // no temp file left behind
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(ThermalSequence, FpsGivesTimesAndFramesAreSortedByName) {
  WritePng("b.png", Celsius(30));
  WritePng("a.png", Celsius(10));
  Text("meta.json", R"({"fps": 9})");
  ThermalSequenceSource source(dir_.string());
  EXPECT_FALSE(source.meta().mm_per_px.has_value());
  Frame frame;
  ASSERT_TRUE(source.Read(frame));
  EXPECT_NEAR(CentikelvinToCelsius(frame.image.at<uint16_t>(0, 0)), 10, 0.01);
  ASSERT_TRUE(source.Read(frame));
  EXPECT_NEAR(frame.t, 1.0 / 9, 1e-12);
}

TEST_F(ThermalSequence, EmptyFolderMissingFolderAndNoTimesAreInputErrors) {
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);
  EXPECT_NE(message_.find("no PNG"), std::string::npos) << message_;
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s((dir_ / "missing").string()); }), 2);
  WritePng("a.png", Celsius(20));
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);  // no meta.json
  EXPECT_NE(message_.find("fps"), std::string::npos) << message_;
  Text("meta.json", R"({"fps": -3})");
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);
  Text("meta.json", "{not json");
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);
  Text("meta.json", R"({"fps": 9})");
  Text("timestamps.txt", "0.0\n0.1\n");  // two times for one frame
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);
  Text("timestamps.txt", "zero\n");
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);
}

TEST_F(ThermalSequence, EightBitFirstFrameIsAnErrorLaterOnesAreSkipped) {
  Text("meta.json", R"({"fps": 9})");
  WritePng("a.png", cv::Mat(12, 16, CV_8UC1, cv::Scalar(100)));
  EXPECT_EQ(ExitCodeOf([&] { ThermalSequenceSource s(dir_.string()); }), 2);
  EXPECT_NE(message_.find("16-bit"), std::string::npos) << message_;
  WritePng("a.png", Celsius(20));
  WritePng("b.png", cv::Mat(12, 16, CV_8UC3, cv::Scalar(1, 2, 3)));
  WritePng("c.png", Celsius(21, {20, 12}));  // another size
  WritePng("d.png", Celsius(22));
  Text("e.png", "garbage");
  ThermalSequenceSource source(dir_.string());
  Frame frame;
  std::vector<int64_t> kept;
  while (source.Read(frame)) kept.push_back(frame.index);
  EXPECT_EQ(kept, (std::vector<int64_t>{0, 3}));
  EXPECT_EQ(source.skips().wrong_format, 1);
  EXPECT_EQ(source.skips().wrong_size, 1);
  EXPECT_EQ(source.skips().unreadable, 1);
  EXPECT_EQ(source.skips().Total(), 3);
  EXPECT_FALSE(source.skips().Describe().empty());
}

TEST_F(ThermalSequence, NoDataPixelsAreRepairedOrTheFrameSkipped) {
  Text("meta.json", R"({"fps": 9})");
  cv::Mat first = Celsius(20, {40, 30}), dead = Celsius(25, {40, 30}),
          broken = Celsius(25, {40, 30});
  first.at<uint16_t>(1, 1) = 0;            // repaired from the median of the frame
  dead.at<uint16_t>(5, 5) = 65535;         // repaired from the previous frame
  broken(cv::Rect(0, 0, 40, 3)).setTo(0);  // 10 % of the frame: skipped
  WritePng("a.png", first);
  WritePng("b.png", dead);
  WritePng("c.png", broken);
  ThermalSequenceSource source(dir_.string());
  Frame frame;
  ASSERT_TRUE(source.Read(frame));
  EXPECT_EQ(frame.image.at<uint16_t>(1, 1), first.at<uint16_t>(0, 0));
  ASSERT_TRUE(source.Read(frame));
  EXPECT_EQ(frame.image.at<uint16_t>(5, 5), first.at<uint16_t>(0, 0));
  EXPECT_FALSE(source.Read(frame));
  EXPECT_EQ(source.skips().invalid, 1);
  EXPECT_EQ(source.skips().repaired_pixels, 2);
}

}  // namespace
}  // namespace handar
