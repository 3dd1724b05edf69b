// `handar synth` as a user runs it: the output folder's layout and gt.jsonl lines, a fixed
// seed giving byte-identical files, and bad options as one clear error line.
#include <gtest/gtest.h>

#include <cstdlib>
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

class SynthCli : public test::CliTest {
 protected:
  // Runs handar with `args`; returns the exit code, stderr in *err.
  int Handar(const std::string& args, std::string* err = nullptr) const {
    const test::CliRun run = test::RunHandar(args, dir_);
    if (err) *err = run.err;
    return run.exit_code;
  }
};

TEST_F(SynthCli, WritesFramesMasksAndOneGtLinePerFrame) {
  const fs::path out = dir_ / "run";
  ASSERT_EQ(Handar("synth --out " + out.string() + " --frames 4 --seed 9 --marker"), 0);
  std::ifstream gt(out / "gt.jsonl");
  int lines = 0;
  for (std::string line; std::getline(gt, line); ++lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], lines);
    for (const char* key : {"image", "intrinsics", "rvec", "tvec", "fingertips_2d", "fingertips_3d",
                            "palm_2d", "gesture", "marker"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["fingertips_2d"].size(), 5u);
    EXPECT_TRUE(j["gesture"].is_null());  // the marker hand shows no command
    EXPECT_EQ(j["side"], "left");
    EXPECT_EQ(j["marker"]["id"], 7);
    const std::string image = j["image"];
    const cv::Mat frame = cv::imread((out / image).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat mask =
        cv::imread((out / "masks" / fs::path(image).filename()).string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(frame.type(), CV_8UC3);
    EXPECT_EQ(frame.cols, j["intrinsics"]["width"].get<int>());
    EXPECT_EQ(mask.type(), CV_8UC1);
    EXPECT_GT(cv::countNonZero(mask), 1000);
  }
  EXPECT_EQ(lines, 4);
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().extension() == ".tmp", false) << entry.path();
}

TEST_F(SynthCli, AFixedSeedGivesByteIdenticalOutput) {
  const std::string options = " --frames 3 --seed 42 --sequence two-hands --marker";
  ASSERT_EQ(Handar("synth --out " + (dir_ / "a").string() + options), 0);
  ASSERT_EQ(Handar("synth --out " + (dir_ / "b").string() + options), 0);
  ASSERT_EQ(Handar("synth --out " + (dir_ / "c").string() +
                   " --frames 3 --seed 43 "
                   "--sequence two-hands --marker"),
            0);
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "a")) {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), dir_ / "a");
    EXPECT_EQ(Slurp(entry.path()), Slurp(dir_ / "b" / relative)) << relative;
    ++compared;
  }
  EXPECT_EQ(compared, 7);  // 3 frames, 3 masks, gt.jsonl
  EXPECT_NE(Slurp(dir_ / "a" / "gt.jsonl"), Slurp(dir_ / "c" / "gt.jsonl"));
  EXPECT_NE(Slurp(dir_ / "a" / "frames" / "000001.png"),
            Slurp(dir_ / "c" / "frames" / "000001.png"));
}

TEST_F(SynthCli, GestureScenesShowTheRightHand) {
  const fs::path out = dir_ / "g";
  ASSERT_EQ(Handar("synth --out " + out.string() + " --frames 2 --gesture rotate_y"), 0);
  std::ifstream gt(out / "gt.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(gt, line));
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_EQ(j["gesture"], "rotate_y");
  EXPECT_EQ(j["side"], "right");
  EXPECT_EQ(j["pose"], "two_fingers");
  EXPECT_EQ(j["extended"], nlohmann::json::parse("[false,true,true,false,false]"));
}

TEST_F(SynthCli, BadOptionsAreOneErrorLine) {
  const std::string out = " --out " + (dir_ / "bad").string();
  test::WriteFile(dir_ / "a_file.txt", "not a folder\n");  // a file where the folder belongs
  for (const std::string& args :
       {"synth" + out + " --gesture wave", "synth" + out + " --sequence spiral",
        "synth" + out + " --frames 0", "synth" + out + " --size 640by480",
        "synth" + out + " --skin-tone 9", "synth" + out + " --background /no/such.jpg",
        "synth" + out + " --gesture zoom_in --marker", std::string("synth --frames 3"),
        "synth --out " + (dir_ / "a_file.txt").string() + " --frames 1"}) {
    std::string err;
    EXPECT_EQ(Handar(args, &err), 2) << args;
    EXPECT_EQ(err.rfind("handar: error: ", 0), 0u) << args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "gt.jsonl"));
}

}  // namespace
}  // namespace handar
