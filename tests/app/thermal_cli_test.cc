// `handar synth-thermal` and `handar touch` against their contracts: the touch JSON line
// of docs/architecture.md, byte-reproducible sequences, and one error line with exit 2 for bad
// thermal input, never a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "support/cli_test.h"

namespace handar {
namespace {
namespace fs = std::filesystem;
using test::Slurp;

class ThermalCli : public test::CliTest {};

TEST_F(ThermalCli, SynthesisedTouchGivesOneDesignTouchLineAtTheTruth) {
  const std::string seq = (dir_ / "seq").string();
  ASSERT_EQ(Run("synth-thermal --out " + seq +
                " --material cardboard --frames 250 --seed 3 "
                "--prior-prints 0"),
            0)
      << err_;
  const nlohmann::json gt = nlohmann::json::parse(Slurp(fs::path(seq) / "gt.json"));
  ASSERT_EQ(gt["touches"].size(), 1u);
  ASSERT_EQ(Run("touch --thermal " + seq + " --json"), 0) << err_;
  std::istringstream lines(out_);
  std::string line;
  ASSERT_TRUE(std::getline(lines, line)) << "no touch line";
  const nlohmann::ordered_json touch = nlohmann::ordered_json::parse(line);
  std::vector<std::string> keys;
  for (const auto& item : touch.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"event", "frame", "t", "x", "y", "radius_px"}));
  EXPECT_EQ(touch["event"], "touch");
  EXPECT_LE(std::hypot(touch["x"].get<double>() - gt["touches"][0]["px"][0].get<double>(),
                       touch["y"].get<double>() - gt["touches"][0]["px"][1].get<double>()),
            1.5);
  EXPECT_GE(touch["t"].get<double>(), gt["touches"][0]["release"].get<double>());
  EXPECT_FALSE(std::getline(lines, line)) << "a second event: " << line;
}

TEST_F(ThermalCli, SameSeedWritesTheSameBytes) {
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
  ASSERT_EQ(Run("synth-thermal --out " + a + " --frames 12 --seed 9 --material glass"), 0) << err_;
  ASSERT_EQ(Run("synth-thermal --out " + b + " --frames 12 --seed 9 --material glass"), 0) << err_;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    ++files;
    EXPECT_EQ(Slurp(entry.path()), Slurp(fs::path(b) / entry.path().filename()))
        << entry.path().filename();
  }
  EXPECT_EQ(files, 12 + 3);  // frames, meta.json, timestamps.txt, gt.json
}

TEST_F(ThermalCli, BadThermalInputIsOneErrorLine) {
  ExpectInputError("touch --thermal " + (dir_ / "missing").string(), "missing");
  ExpectInputError("touch --thermal " + dir_.string(), "no PNG");
  cv::imwrite((dir_ / "f0.png").string(), cv::Mat(120, 160, CV_8UC1, cv::Scalar(9)));
  std::ofstream(dir_ / "meta.json") << R"({"fps": 9, "mm_per_px": 2})";
  ExpectInputError("touch --thermal " + dir_.string(), "16-bit");
  cv::imwrite((dir_ / "f0.png").string(), cv::Mat(120, 160, CV_16UC1, cv::Scalar(29815)));
  std::ofstream(dir_ / "meta.json") << R"({"fps": 9})";
  ExpectInputError("touch --thermal " + dir_.string(), "mm-per-px");
  // With the scale given: runs; a frame of another size is skipped with a count.
  cv::imwrite((dir_ / "f1.png").string(), cv::Mat(60, 80, CV_16UC1, cv::Scalar(29815)));
  EXPECT_EQ(Run("touch --thermal " + dir_.string() + " --mm-per-px 2 --json"), 0) << err_;
  EXPECT_NE(err_.find("skipped 1 of 2"), std::string::npos) << err_;
  ExpectInputError("synth-thermal --out " + (dir_ / "x").string() + " --material lava", "lava");
}

}  // namespace
}  // namespace handar
