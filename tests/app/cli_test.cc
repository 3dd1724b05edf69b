// The `handar` binary against its documented contracts: exit codes, the one-line
// "handar: error: ..." on stderr, the detect JSON line, and config round trips. Runs the
// built binary (HANDAR_BINARY) with stdout and stderr captured to files.
#include "support/cli_test.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace handar {
namespace {

namespace fs = std::filesystem;

const std::string kDigitFive = std::string(HANDAR_TEST_DATA) + "/sign-digits/5/IMG_1123.JPG";

struct RunResult : test::CliRun {
  std::vector<std::string> out_lines, err_lines;
};

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class Cli : public test::CliTest {
 protected:
  // Runs handar with the given (already quoted) arguments.
  RunResult Handar(const std::string& args) const {
    RunResult run;
    static_cast<test::CliRun&>(run) = CliTest::Handar(args);
    run.out_lines = Lines(run.out);
    run.err_lines = Lines(run.err);
    return run;
  }

  fs::path Path(const std::string& name) const { return dir_ / name; }  // a path, not a string
  std::string Write(const std::string& name, const std::string& content) const {
    std::ofstream(Path(name), std::ios::binary) << content;
    return Path(name).string();
  }
  std::string WriteImage(const std::string& name, const cv::Mat& image) const {
    EXPECT_TRUE(cv::imwrite(Path(name).string(), image)) << name;
    return Path(name).string();
  }
};

std::string Describe(const RunResult& run) {
  return "exit " + std::to_string(run.exit_code) + "\nstdout:\n" + run.out + "stderr:\n" + run.err;
}

// Bad input: exit 2, exactly one stderr line "handar: error: ..." naming `path`, and no
// result line for it on stdout.
void ExpectBadInput(const RunResult& run, const std::string& mentions) {
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  ASSERT_EQ(run.err_lines.size(), 1u) << Describe(run);
  EXPECT_EQ(run.err_lines[0].rfind("handar: error: ", 0), 0u) << run.err_lines[0];
  EXPECT_NE(run.err_lines[0].find(mentions), std::string::npos)
      << "'" << run.err_lines[0] << "' does not name " << mentions;
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

bool IsPoint(const nlohmann::json& p) {
  return p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number();
}

// One detect line with the documented contract fields.
void ExpectDetectLine(const nlohmann::json& line, const std::string& image, int width, int height) {
  ASSERT_TRUE(line.is_object()) << line;
  EXPECT_EQ(line.value("image", ""), image);
  EXPECT_EQ(line.value("width", -1), width);
  EXPECT_EQ(line.value("height", -1), height);
  ASSERT_TRUE(line.contains("ms") && line["ms"].is_number()) << line;
  EXPECT_GE(line["ms"].get<double>(), 0);
  ASSERT_TRUE(line.contains("hands") && line["hands"].is_array()) << line;
  for (const nlohmann::json& hand : line["hands"]) {
    SCOPED_TRACE(hand.dump());
    ASSERT_TRUE(hand.is_object());
    ASSERT_TRUE(hand.contains("side") && hand["side"].is_string());
    const std::string side = hand["side"];
    EXPECT_TRUE(side == "left" || side == "right" || side == "unknown") << side;
    ASSERT_TRUE(hand.contains("area") && hand["area"].is_number());
    EXPECT_GT(hand["area"].get<double>(), 0);
    EXPECT_LE(hand["area"].get<double>(), width * height);
    ASSERT_TRUE(hand.contains("bbox") && hand["bbox"].is_array() && hand["bbox"].size() == 4);
    for (const auto& v : hand["bbox"]) ASSERT_TRUE(v.is_number_integer());
    const int x = hand["bbox"][0], y = hand["bbox"][1], w = hand["bbox"][2], h = hand["bbox"][3];
    EXPECT_GE(x, 0);
    EXPECT_GE(y, 0);
    EXPECT_GT(w, 0);
    EXPECT_GT(h, 0);
    EXPECT_LE(x + w, width);
    EXPECT_LE(y + h, height);
    ASSERT_TRUE(hand.contains("palm") && IsPoint(hand["palm"]));
    const double px = hand["palm"][0], py = hand["palm"][1];
    EXPECT_TRUE(px >= x && px <= x + w && py >= y && py <= y + h) << "palm outside the bbox";
    ASSERT_TRUE(hand.contains("palm_radius") && hand["palm_radius"].is_number());
    EXPECT_GT(hand["palm_radius"].get<double>(), 0);
    ASSERT_TRUE(hand.contains("fingertips") && hand["fingertips"].is_array());
    EXPECT_LE(hand["fingertips"].size(), 5u);
    for (const auto& tip : hand["fingertips"]) {
      ASSERT_TRUE(IsPoint(tip)) << tip;
      EXPECT_GE(tip[0].get<double>(), -0.5);
      EXPECT_GE(tip[1].get<double>(), -0.5);
      EXPECT_LE(tip[0].get<double>(), width - 0.5);
      EXPECT_LE(tip[1].get<double>(), height - 0.5);
    }
  }
}

nlohmann::json ParseLine(const std::string& line) {
  try {
    return nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "not JSON: " << line << " (" << e.what() << ")";
    return nullptr;
  }
}

TEST_F(Cli, VersionPrintsAVersion) {
  const RunResult run = Handar("--version");
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  EXPECT_TRUE(std::regex_match(run.out_lines[0], std::regex(R"(handar \d+\.\d+\.\d+.*)")))
      << run.out_lines[0];
  EXPECT_TRUE(run.err.empty()) << Describe(run);
}

TEST_F(Cli, EverySubcommandHasHelp) {
  for (const std::string command : {"detect", "config", "bench"}) {
    const RunResult run = Handar(command + " --help");
    EXPECT_EQ(run.exit_code, 0) << command << "\n" << Describe(run);
    EXPECT_NE(run.out.find("Usage"), std::string::npos) << Describe(run);
    EXPECT_NE(run.out.find("--config"), std::string::npos) << Describe(run);
    EXPECT_TRUE(run.err.empty()) << Describe(run);
  }
  const RunResult detect = Handar("detect --help");
  EXPECT_NE(detect.out.find("--json"), std::string::npos);
  EXPECT_EQ(Handar("--help").exit_code, 0);
}

// The benchmarks that check what they run on (the bench frame's hand found with five
// fingers, the shipped store classifying it zoom_in, poses and touches found) run once each
// without an error, and one repetition reports each run's time.
TEST_F(Cli, BenchRunsOnTheShippedDataWithoutError) {
  const RunResult run = Handar("bench --filter " + Quote("hand_features|gesture|pose|touch") +
                               " --repetitions 1 --json");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(run.err.empty()) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  const nlohmann::json out = nlohmann::json::parse(run.out_lines[0]);
  std::vector<std::string> names;
  for (const auto& b : out.at("benchmarks")) {
    names.push_back(b.at("name"));
    EXPECT_GT(b.at("median_ms").get<double>(), 0) << names.back();
    EXPECT_EQ(b.at("repetitions"), 1);
  }
  for (const std::string name : {"hand_features/640x480", "gesture_scores_50_templates/640x480",
                                 "gesture_stage_50_templates/640x480", "pose/clean",
                                 "pose/one_outlier", "touch_detector/160x120"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

TEST_F(Cli, UnknownSubcommandIsAUsageError) {
  const RunResult run = Handar("frobnicate");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  ASSERT_EQ(run.err_lines.size(), 1u) << Describe(run);
  EXPECT_EQ(run.err_lines[0].rfind("handar: error: ", 0), 0u) << run.err_lines[0];
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

TEST_F(Cli, UnknownSubcommandIsNamed) { ExpectBadInput(Handar("frobnicate"), "frobnicate"); }

TEST_F(Cli, UnknownTopLevelOptionIsNamed) {
  ExpectBadInput(Handar("--frobnicate"), "--frobnicate");
}

TEST_F(Cli, UnknownOptionAndMissingArgumentsAreUsageErrors) {
  ExpectBadInput(Handar("detect --frobnicate " + Quote(kDigitFive)), "--frobnicate");
  ExpectBadInput(Handar("detect"), "images");  // the required IMAGE... is missing
  for (const std::string args : {"", "--frobnicate"}) {
    const RunResult run = Handar(args);
    EXPECT_EQ(run.exit_code, 2) << Describe(run);
    ASSERT_EQ(run.err_lines.size(), 1u) << Describe(run);
    EXPECT_EQ(run.err_lines[0].rfind("handar: error: ", 0), 0u);
    EXPECT_TRUE(run.out.empty());
  }
}

TEST_F(Cli, DetectJsonOnASignDigitPhoto) {
  const RunResult run = Handar("detect --json " + Quote(kDigitFive));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(run.err.empty()) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  const nlohmann::json line = ParseLine(run.out_lines[0]);
  ExpectDetectLine(line, kDigitFive, 100, 100);
  ASSERT_EQ(line["hands"].size(), 1u) << line;
}

TEST_F(Cli, DetectCountsTheFingersOfDigitFive) {
  const RunResult run = Handar("detect --json " + Quote(kDigitFive));
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  const nlohmann::json line = ParseLine(run.out_lines[0]);
  ASSERT_EQ(line["hands"].size(), 1u) << line;
  EXPECT_EQ(line["hands"][0]["fingertips"].size(), 5u) << line;
}

TEST_F(Cli, DetectWithoutJsonPrintsOneSummaryLinePerImage) {
  const RunResult run = Handar("detect " + Quote(kDigitFive) + " " + Quote(kDigitFive));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 2u) << Describe(run);
  EXPECT_EQ(run.out_lines[0].rfind(kDigitFive + ": ", 0), 0u) << run.out_lines[0];
}

TEST_F(Cli, MissingFile) {
  const std::string path = Path("no-such-image.jpg").string();
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, ZeroByteFile) {
  const std::string path = Write("empty.jpg", "");
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, TruncatedJpeg) {
  const std::string jpeg = test::Slurp(kDigitFive);
  ASSERT_GT(jpeg.size(), 200u);
  const std::string path = Write("truncated.jpg", jpeg.substr(0, 200));
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, TruncatedPng) {
  std::vector<uchar> png;
  cv::Mat noise(120, 160, CV_8UC3);
  cv::randu(noise, 0, 256);
  ASSERT_TRUE(cv::imencode(".png", noise, png));
  const std::string path =
      Write("truncated.png", std::string(png.begin(), png.begin() + png.size() / 2));
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, Directory) {
  ExpectBadInput(Handar("detect --json " + Quote(dir_.string())), dir_.string());
}

TEST_F(Cli, NotAnImage) {
  const std::string path = Write("notes.jpg", "this is not an image\n");
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, GrayscalePng) {
  // Skin needs chrominance: an 8-bit grey image is refused (io/image_io.h).
  cv::Mat grey(120, 160, CV_8UC1, cv::Scalar(90));
  const std::string path = WriteImage("grey.png", grey);
  ASSERT_EQ(cv::imread(path, cv::IMREAD_UNCHANGED).channels(), 1);
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, SixteenBitPng) {
  cv::Mat deep(120, 160, CV_16UC3, cv::Scalar(20000, 30000, 40000));
  const std::string path = WriteImage("deep.png", deep);
  ASSERT_EQ(cv::imread(path, cv::IMREAD_UNCHANGED).depth(), CV_16U);
  ExpectBadInput(Handar("detect --json " + Quote(path)), path);
}

TEST_F(Cli, AllSkinImage) {
  const std::string path =
      WriteImage("skin.png", cv::Mat(200, 200, CV_8UC3, cv::Scalar(105, 140, 196)));
  const RunResult run = Handar("detect --json " + Quote(path));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(run.err.empty()) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  const nlohmann::json line = ParseLine(run.out_lines[0]);
  ExpectDetectLine(line, path, 200, 200);
  // The whole frame is one region touching every border: no fingertips in it.
  for (const auto& hand : line["hands"]) EXPECT_TRUE(hand["fingertips"].empty()) << hand;
}

TEST_F(Cli, NoSkinImage) {
  const std::string path =
      WriteImage("grey.png", cv::Mat(200, 200, CV_8UC3, cv::Scalar(128, 128, 128)));
  const RunResult run = Handar("detect --json " + Quote(path));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(run.err.empty()) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  const nlohmann::json line = ParseLine(run.out_lines[0]);
  ExpectDetectLine(line, path, 200, 200);
  EXPECT_TRUE(line["hands"].empty()) << line;  // grey: Cb = Cr = 128, outside the box
}

TEST_F(Cli, BadImageAmongGoodOnes) {
  // Each image gets its own line; the bad one its error line; the exit code is 2.
  const std::string bad = Path("missing.png").string();
  const RunResult run =
      Handar("detect --json " + Quote(kDigitFive) + " " + Quote(bad) + " " + Quote(kDigitFive));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 2u) << Describe(run);
  for (const std::string& l : run.out_lines) ExpectDetectLine(ParseLine(l), kDigitFive, 100, 100);
  ASSERT_EQ(run.err_lines.size(), 1u) << Describe(run);
  EXPECT_EQ(run.err_lines[0].rfind("handar: error: ", 0), 0u);
  EXPECT_NE(run.err_lines[0].find(bad), std::string::npos);
}

TEST_F(Cli, ConfigDumpRoundTrips) {
  const RunResult dump = Handar("config --dump");
  EXPECT_EQ(dump.exit_code, 0) << Describe(dump);
  EXPECT_TRUE(dump.err.empty()) << Describe(dump);
  nlohmann::json config;
  ASSERT_NO_THROW(config = nlohmann::json::parse(dump.out)) << dump.out;
  ASSERT_TRUE(config.is_object());
  for (const char* section : {"features", "skin", "hands", "fingertips", "identity", "tracker"})
    EXPECT_TRUE(config.contains(section) && config[section].is_object()) << section;
  EXPECT_EQ(config["skin"]["cb_min"], 77);  // the default box of SkinParams

  const std::string path = Write("config.json", dump.out);
  const RunResult check = Handar("config --config " + Quote(path));
  EXPECT_EQ(check.exit_code, 0) << Describe(check);
  EXPECT_TRUE(check.err.empty()) << Describe(check);
  // ...and drives detect.
  const RunResult detect =
      Handar("detect --json --config " + Quote(path) + " " + Quote(kDigitFive));
  EXPECT_EQ(detect.exit_code, 0) << Describe(detect);
  ASSERT_EQ(detect.out_lines.size(), 1u) << Describe(detect);
  ExpectDetectLine(ParseLine(detect.out_lines[0]), kDigitFive, 100, 100);
}

TEST_F(Cli, ConfigChangesTheResult) {
  // A box that excludes all skin: the same photo has no hand.
  nlohmann::json config = {{"skin", {{"cr_min", 250}, {"cr_max", 255}}}};
  const std::string path = Write("no-skin.json", config.dump());
  const RunResult run = Handar("detect --json --config " + Quote(path) + " " + Quote(kDigitFive));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  ASSERT_EQ(run.out_lines.size(), 1u) << Describe(run);
  EXPECT_TRUE(ParseLine(run.out_lines[0])["hands"].empty()) << run.out_lines[0];
}

TEST_F(Cli, ConfigUnknownKeyIsNamed) {
  const std::string path = Write("bad.json", R"({"skin":{"cb_minimum":3}})");
  ExpectBadInput(Handar("config --config " + Quote(path)), "skin.cb_minimum");
  ExpectBadInput(Handar("detect --json --config " + Quote(path) + " " + Quote(kDigitFive)),
                 "skin.cb_minimum");
}

TEST_F(Cli, ConfigOutOfRangeValueIsNamed) {
  const std::string path = Write("bad.json", R"({"skin":{"cb_min":300}})");
  ExpectBadInput(Handar("config --config " + Quote(path)), "skin.cb_min");
  const std::string inverted = Write("inverted.json", R"({"skin":{"cr_min":170,"cr_max":140}})");
  ExpectBadInput(Handar("config --config " + Quote(inverted)), "skin.cr_min");
}

TEST_F(Cli, ConfigThatIsNotJsonOrMissing) {
  const std::string path = Write("broken.json", "{\"skin\": {");
  ExpectBadInput(Handar("config --config " + Quote(path)), path);
  const std::string missing = Path("missing.json").string();
  ExpectBadInput(Handar("config --config " + Quote(missing)), missing);
}

}  // namespace
}  // namespace handar
