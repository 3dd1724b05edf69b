// The bad-input suite: every `handar` subcommand run on broken inputs (zero-byte and
// truncated files, wrong image depths, NaN/Inf and overflowing numbers, huge dimensions,
// directories where files belong and files where folders belong, unreadable files, a full
// disk for outputs). Each case must give the documented exit code (2 bad input, 1 runtime
// failure), exactly one "handar: error: ..." line naming the culprit (any other stderr line
// is one of handar's own "handar: ..." notes), and leave no output file that looks
// complete and no temporary file behind.
//
// The cases are one table (kCases); add a row for each new subcommand or input. {F} is the
// folder of broken fixtures written once per run (Fixtures()), {O} an empty output folder
// per case.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_test.h"

#ifndef HANDAR_BINARY
#error "HANDAR_BINARY must be defined by the build"
#endif

namespace handar {
namespace {

namespace fs = std::filesystem;

const std::string kData = HANDAR_TEST_DATA;
const std::string kSource = HANDAR_SOURCE_DIR;
const std::string kDigit = kData + "/sign-digits/5/IMG_1123.JPG";

struct Case {
  const char* name;
  const char* args;                      // {F}: fixtures, {O}: this case's output folder
  int exit_code;                         // 2 bad input, 1 runtime failure
  const char* mention;                   // the error line names this
  std::vector<const char*> absent = {};  // outputs (under {O}) that must not exist
};

// --- The table ---------------------------------------------------------------------
const std::vector<Case> kCases = {
    // detect: images that are not colour images.
    {"detect_zero_byte", "detect {F}/zero.png", 2, "zero.png"},
    {"detect_truncated_png", "detect {F}/truncated.png", 2, "truncated.png"},
    {"detect_truncated_jpeg", "detect {F}/truncated.jpg", 2, "truncated.jpg"},
    {"detect_directory", "detect {F}/folder.png", 2, "folder.png"},
    {"detect_grey_png", "detect {F}/grey.png", 2, "grey.png"},
    {"detect_16bit_png", "detect {F}/sixteen.png", 2, "sixteen.png"},
    {"detect_huge_dimensions", "detect {F}/huge.png", 2, "huge.png"},
    {"detect_text_file", "detect {F}/text.jpg", 2, "text.jpg"},
    // classify: broken template stores.
    {"classify_no_index", "classify --templates {F}/empty {DIGIT}", 2, "index.json"},
    {"classify_zero_byte_index", "classify --templates {F}/tpl_zero {DIGIT}", 2, "index.json"},
    {"classify_truncated_index", "classify --templates {F}/tpl_truncated {DIGIT}", 2, "index.json"},
    {"classify_overflowing_number", "classify --templates {F}/tpl_overflow {DIGIT}", 2,
     "index.json"},
    {"classify_missing_png", "classify --templates {F}/tpl_missing {DIGIT}", 2, "gone.png"},
    {"classify_png_of_wrong_size", "classify --templates {F}/tpl_wrong_size {DIGIT}", 2,
     "small.png"},
    {"classify_templates_is_a_file", "classify --templates {F}/zero.png {DIGIT}", 2, "zero.png"},
    // record-templates: names and outputs.
    {"record_name_escapes_the_store",
     "record-templates --name ../escape --out {O}/t --images {DIGIT}",
     2,
     "../escape",
     {"t/index.json", "escape_1.png"}},
    {"record_out_is_a_file", "record-templates --name a --out {F}/zero.png --images {DIGIT}", 2,
     "zero.png"},
    {"record_only_bad_images",
     "record-templates --name a --out {O}/t --images {F}/zero.png",
     2,
     "zero.png",
     {"t/index.json"}},
    // pose: calibration files, hand models, frame folders.
    {"pose_nan_in_camera_matrix", "pose --images {F}/frames --intrinsics {F}/nan.yml", 2,
     "nan.yml"},
    {"pose_inf_in_camera_matrix", "pose --images {F}/frames --intrinsics {F}/inf.yml", 2,
     "inf.yml"},
    {"pose_nan_in_distortion", "pose --images {F}/frames --intrinsics {F}/nan_distortion.yml", 2,
     "nan_distortion.yml"},
    {"pose_zero_image_size", "pose --images {F}/frames --intrinsics {F}/zero_size.yml", 2,
     "zero_size.yml"},
    {"pose_huge_image_size", "pose --images {F}/frames --intrinsics {F}/huge_size.yml", 2,
     "frames"},
    {"pose_zero_byte_yaml", "pose --images {F}/frames --intrinsics {F}/zero.yml", 2, "zero.yml"},
    {"pose_truncated_yaml", "pose --images {F}/frames --intrinsics {F}/truncated.yml", 2,
     "truncated.yml"},
    {"pose_yaml_is_a_directory", "pose --images {F}/frames --intrinsics {F}/empty", 2, "empty"},
    {"pose_hand_model_overflow",
     "pose --images {F}/frames --intrinsics {F}/good.yml --hand-model {F}/hand_overflow.json", 2,
     "hand_overflow.json"},
    {"pose_hand_model_zero_byte",
     "pose --images {F}/frames --intrinsics {F}/good.yml --hand-model {F}/zero.json", 2,
     "zero.json"},
    {"pose_hand_model_directory",
     "pose --images {F}/frames --intrinsics {F}/good.yml --hand-model {F}/empty", 2, "empty"},
    {"pose_empty_folder", "pose --images {F}/empty --intrinsics {F}/good.yml", 2, "empty"},
    {"pose_16bit_frames", "pose --images {F}/frames16 --intrinsics {F}/good.yml", 2, "frames16"},
    // calibrate-camera, calibrate-hand.
    {"calibrate_zero_byte_images",
     "calibrate-camera --images {F}/zero.png {F}/zero.png {F}/zero.png --board 9x6 --square-mm 25 "
     "--out {O}/cam.yml",
     2,
     "usable",
     {"cam.yml"}},
    {"calibrate_board_0x0",
     "calibrate-camera --images {DIGIT} --board 0x0 --square-mm 25 --out {O}/cam.yml",
     2,
     "board",
     {"cam.yml"}},
    {"calibrate_huge_board",
     "calibrate-camera --images {DIGIT} --board 100000x100000 --square-mm 25 --out {O}/cam.yml",
     2,
     "board",
     {"cam.yml"}},
    {"calibrate_nan_square",
     "calibrate-camera --images {DIGIT} --board 9x6 --square-mm nan --out {O}/cam.yml",
     2,
     "square-mm",
     {"cam.yml"}},
    {"calibrate_hand_nan_intrinsics",
     "calibrate-hand --images {DIGIT} --intrinsics {F}/nan.yml --board 9x6 --square-mm 25 --out "
     "{O}/hand.json",
     2,
     "nan.yml",
     {"hand.json"}},
    // touch: thermal folders.
    {"touch_not_a_folder", "touch --thermal {F}/zero.png", 2, "zero.png"},
    {"touch_empty_folder", "touch --thermal {F}/empty --mm-per-px 2", 2, "empty"},
    {"touch_zero_byte_frame", "touch --thermal {F}/th_zero", 2, "frame_000000.png"},
    {"touch_8bit_frame", "touch --thermal {F}/th_8bit", 2, "frame_000000.png"},
    {"touch_huge_frame", "touch --thermal {F}/th_huge", 2, "frame_000000.png"},
    {"touch_meta_overflow", "touch --thermal {F}/th_meta_overflow", 2, "meta.json"},
    {"touch_meta_nan", "touch --thermal {F}/th_meta_nan", 2, "meta.json"},
    {"touch_meta_negative_fps", "touch --thermal {F}/th_meta_negative", 2, "meta.json"},
    {"touch_timestamps_nan", "touch --thermal {F}/th_stamps_nan", 2, "timestamps.txt"},
    {"touch_timestamps_short", "touch --thermal {F}/th_stamps_short", 2, "timestamps.txt"},
    {"touch_nan_scale", "touch --thermal {F}/th_good --mm-per-px nan", 2, "mm-per-px"},
    // synth, synth-thermal.
    {"synth_out_is_a_file", "synth --out {F}/zero.png --frames 1", 2, "zero.png"},
    {"synth_huge_size",
     "synth --out {O}/s --frames 1 --size 100000x100000",
     2,
     "width",
     {"s/gt.jsonl"}},
    {"synth_zero_frames", "synth --out {O}/s --frames 0", 2, "frames", {"s/gt.jsonl"}},
    {"synth_zero_byte_background",
     "synth --out {O}/s --frames 1 --background {F}/zero.png",
     2,
     "zero.png",
     {"s/gt.jsonl"}},
    {"synth_directory_background",
     "synth --out {O}/s --frames 1 --background {F}/folder.png",
     2,
     "folder.png",
     {"s/gt.jsonl"}},
    {"synth_thermal_out_is_a_file", "synth-thermal --out {F}/zero.png --frames 2", 2, "zero.png"},
    {"synth_thermal_nan_fps",
     "synth-thermal --out {O}/t --frames 2 --fps nan",
     2,
     "fps",
     {"t/gt.json"}},
    {"synth_thermal_nan_scale",
     "synth-thermal --out {O}/t --frames 2 --mm-per-px nan",
     2,
     "mm-per-px",
     {"t/gt.json"}},
    // config files.
    {"config_zero_byte", "config --config {F}/zero.json", 2, "zero.json"},
    {"config_truncated", "config --config {F}/config_truncated.json", 2, "config_truncated.json"},
    {"config_overflowing_number", "config --config {F}/config_overflow.json", 2,
     "config_overflow.json"},
    {"config_nan_literal", "config --config {F}/config_nan.json", 2, "config_nan.json"},
    {"config_wrong_type", "config --config {F}/config_wrong_type.json", 2, "cb_min"},
    {"config_is_a_directory", "config --config {F}/empty", 2, "empty"},
    // replay: models and calibration.
    {"replay_zero_byte_model",
     "replay --images {F}/frames --intrinsics {F}/good.yml --out {O}/r --model {F}/zero.glb",
     2,
     "zero.glb",
     {"r/events.jsonl", "r/replay.mp4"}},
    {"replay_truncated_model",
     "replay --images {F}/frames --intrinsics {F}/good.yml --out {O}/r --model {F}/truncated.glb",
     2,
     "truncated.glb",
     {"r/events.jsonl", "r/replay.mp4"}},
    {"replay_nan_intrinsics",
     "replay --images {F}/frames --intrinsics {F}/nan.yml --out {O}/r",
     2,
     "nan.yml",
     {"r/events.jsonl", "r/replay.mp4"}},
    // eval-pose: broken ground truth.
    {"eval_pose_no_ground_truth",
     "eval-pose --scenes {F}/empty --out {O}/e",
     2,
     "gt.jsonl",
     {"e/summary.json"}},
    {"eval_pose_gt_not_json",
     "eval-pose --scenes {F}/gt_not_json --out {O}/e",
     2,
     "gt.jsonl",
     {"e/summary.json"}},
    {"eval_pose_gt_wrong_types",
     "eval-pose --scenes {F}/gt_wrong_types --out {O}/e",
     2,
     "gt.jsonl",
     {"e/summary.json"}},
    {"eval_pose_gt_missing_fields",
     "eval-pose --scenes {F}/gt_missing --out {O}/e",
     2,
     "gt.jsonl",
     {"e/summary.json"}},
    // render-snapshots: a report folder that is a file.
    {"render_snapshots_report_is_a_file", "render-snapshots --report {F}/zero.png", 2, "zero.png"},
};

// --- Fixtures ------------------------------------------------------------------------
using test::Slurp;

void Write(const fs::path& path, const std::string& content) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << content;
}

uint32_t Crc32(const std::string& bytes) {
  uint32_t crc = 0xffffffffu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string BigEndian(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A PNG whose header claims `side` x `side` pixels (depth `depth`, grey or RGB) and
// whose data is far too short.
std::string HugePng(uint32_t side, int depth, int colour_type) {
  const auto chunk = [](const std::string& type, const std::string& data) {
    return BigEndian(static_cast<uint32_t>(data.size())) + type + data +
           BigEndian(Crc32(type + data));
  };
  std::string ihdr = BigEndian(side) + BigEndian(side);
  ihdr += {static_cast<char>(depth), static_cast<char>(colour_type), 0, 0, 0};
  // A stored (uncompressed) zlib block of 16 zero bytes.
  const std::string idat = std::string("\x78\x01\x01\x10\x00\xef\xff", 7) + std::string(16, '\0') +
                           std::string("\x00\x10\x00\x01", 4);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) +
         chunk("IEND", "");
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void WriteThermalFrames(const fs::path& dir, int count) {
  fs::create_directories(dir);
  for (int i = 0; i < count; ++i)
    cv::imwrite((dir / ("frame_00000" + std::to_string(i) + ".png")).string(),
                cv::Mat(24, 32, CV_16UC1, cv::Scalar(29815 + i)));
}

fs::path BuildFixtures(const fs::path& f) {
  fs::remove_all(f);
  fs::create_directories(f / "empty");
  fs::create_directories(f / "folder.png");
  for (const char* name : {"zero.png", "zero.jpg", "zero.yml", "zero.json", "zero.glb"})
    Write(f / name, "");
  const cv::Mat photo = cv::imread(kDigit, cv::IMREAD_COLOR);
  std::vector<uchar> png;
  cv::imencode(".png", photo, png);
  Write(f / "truncated.png", std::string(png.begin(), png.begin() + png.size() / 2));
  const std::string jpeg = Slurp(kDigit);
  Write(f / "truncated.jpg", jpeg.substr(0, jpeg.size() / 2));
  Write(f / "text.jpg", "this is not an image\n");
  cv::Mat grey;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  cv::imwrite((f / "grey.png").string(), grey);
  cv::Mat sixteen;
  photo.convertTo(sixteen, CV_16UC3, 257);
  cv::imwrite((f / "sixteen.png").string(), sixteen);
  Write(f / "huge.png", HugePng(100000, 8, 2));
  Write(f / "unreadable.png", std::string(png.begin(), png.end()));
  chmod((f / "unreadable.png").c_str(), 0);

  // Template stores.
  const std::string index = Slurp(kSource + "/templates/index.json");
  Write(f / "tpl_zero/index.json", "");
  Write(f / "tpl_truncated/index.json", index.substr(0, index.size() / 2));
  Write(f / "tpl_overflow/index.json",
        R"({"templates":[{"name":"a","file":"a_1.png","frames":1e999}]})");
  Write(f / "tpl_missing/index.json",
        R"({"templates":[{"name":"a","file":"gone.png","frames":1}]})");
  Write(f / "tpl_wrong_size/index.json",
        R"({"templates":[{"name":"a","file":"small.png","frames":1}]})");
  cv::imwrite((f / "tpl_wrong_size/small.png").string(), cv::Mat(8, 8, CV_8UC1, cv::Scalar(9)));

  // Camera files and hand models.
  const std::string yml = Slurp(kData + "/chessboard/left_intrinsics.yml");
  Write(f / "good.yml", yml);
  const std::string fx = "5.3591573396163199e+02, 0., 3.4228315473308373e+02";
  Write(f / "nan.yml", Replace(yml, fx, ".nan, 0., 3.4228315473308373e+02"));
  Write(f / "inf.yml", Replace(yml, fx, ".inf, 0., 3.4228315473308373e+02"));
  Write(f / "nan_distortion.yml", Replace(yml, "-2.6637260909660682e-01", ".nan"));
  Write(f / "zero_size.yml", Replace(yml, "image_width: 640", "image_width: 0"));
  Write(f / "huge_size.yml", Replace(yml, "image_width: 640", "image_width: 1000000000"));
  Write(f / "truncated.yml", yml.substr(0, yml.find("distortion_coefficients") + 30));
  Write(f / "hand_overflow.json",
        R"({"format":"handar-hand-model","version":1,"side":"left","units":"mm",)"
        R"("palm_center":[0,0,0],"fingertips":[[1e999,0,0],[0,1,0],[0,2,0],[0,3,0],[0,4,0]]})");
  const std::string glb = Slurp(kSource + "/assets/models/panels.glb");
  Write(f / "truncated.glb", glb.substr(0, glb.size() / 3));

  // Frame folders: one colour frame of the calibrated size, 16-bit frames.
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(90, 100, 110));
  fs::create_directories(f / "frames");
  cv::imwrite((f / "frames/000000.png").string(), frame);
  fs::create_directories(f / "frames16");
  cv::Mat frame16;
  frame.convertTo(frame16, CV_16UC3, 257);
  cv::imwrite((f / "frames16/000000.png").string(), frame16);

  // Thermal folders.
  const std::string meta = R"({"fps":9,"mm_per_px":2})";
  WriteThermalFrames(f / "th_good", 2);
  Write(f / "th_good/meta.json", meta);
  Write(f / "th_zero/frame_000000.png", "");
  Write(f / "th_zero/meta.json", meta);
  fs::create_directories(f / "th_8bit");
  cv::imwrite((f / "th_8bit/frame_000000.png").string(), grey);
  Write(f / "th_8bit/meta.json", meta);
  Write(f / "th_huge/frame_000000.png", HugePng(100000, 16, 0));
  Write(f / "th_huge/meta.json", meta);
  for (const auto& [dir, content] : std::vector<std::pair<std::string, std::string>>{
           {"th_meta_overflow", R"({"fps":1e999,"mm_per_px":2})"},
           {"th_meta_nan", R"({"fps":NaN,"mm_per_px":2})"},
           {"th_meta_negative", R"({"fps":-9,"mm_per_px":2})"}}) {
    WriteThermalFrames(f / dir, 2);
    Write(f / dir / "meta.json", content);
  }
  WriteThermalFrames(f / "th_stamps_nan", 2);
  Write(f / "th_stamps_nan/meta.json", R"({"mm_per_px":2})");
  Write(f / "th_stamps_nan/timestamps.txt", "nan\n0.1\n");
  WriteThermalFrames(f / "th_stamps_short", 2);
  Write(f / "th_stamps_short/meta.json", R"({"mm_per_px":2})");
  Write(f / "th_stamps_short/timestamps.txt", "0\n");

  // Config files.
  Write(f / "config_truncated.json", R"({"skin": {"cb_min": )");
  Write(f / "config_overflow.json", R"({"skin": {"cb_min": 1e999}})");
  Write(f / "config_nan.json", R"({"skin": {"cb_min": NaN}})");
  Write(f / "config_wrong_type.json", R"({"skin": {"cb_min": "low"}})");

  // Ground truth for eval-pose.
  Write(f / "gt_not_json/gt.jsonl", "{\"frame\":0,\n");
  Write(
      f / "gt_wrong_types/gt.jsonl",
      R"({"frame":0,"image":"x.png","intrinsics":{"fx":"a","fy":1,"cx":1,"cy":1,"width":64,"height":48}})"
      "\n");
  Write(f / "gt_missing/gt.jsonl", R"({"frame":0,"image":"x.png"})"
                                   "\n");
  return f;
}

const fs::path& Fixtures() {
  static const fs::path dir =
      BuildFixtures(fs::temp_directory_path() / ("handar_bad_input_" + std::to_string(getpid())));
  return dir;
}

// --- Running a case ------------------------------------------------------------------
std::string Substitute(std::string args, const fs::path& out) {
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"{F}", Fixtures().string()}, {"{O}", out.string()}, {"{DIGIT}", kDigit}})
    for (size_t at; (at = args.find(key)) != std::string::npos;)
      args.replace(at, key.size(), value);
  return args;
}

using RunResult = test::CliRun;

RunResult Handar(const std::string& args, const fs::path& dir) {
  return test::RunHandar(args, dir);
}

// The contract of one failed run: exit code, one error line naming `mention`, every
// other stderr line one of handar's own, no temporary file left under `out`.
void ExpectOneErrorLine(const RunResult& run, int exit_code, const std::string& mention,
                        const fs::path& out) {
  const std::string context = "exit " + std::to_string(run.exit_code) + "\nstderr:\n" + run.err;
  EXPECT_EQ(run.exit_code, exit_code) << context;
  std::istringstream lines(run.err);
  int errors = 0;
  for (std::string line; std::getline(lines, line);) {
    EXPECT_EQ(line.rfind("handar: ", 0), 0u) << "a stderr line not from handar: " << line;
    if (line.rfind("handar: error: ", 0) == 0) {
      ++errors;
      EXPECT_NE(line.find(mention), std::string::npos)
          << "'" << line << "' does not name " << mention;
    }
  }
  EXPECT_EQ(errors, 1) << context;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(out, ec);
       it != fs::recursive_directory_iterator(); ++it)
    EXPECT_NE(it->path().extension(), ".tmp") << "temporary file left: " << it->path();
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, OneErrorLineDocumentedExitCodeNoPartialOutput) {
  const Case& c = GetParam();
  const fs::path out = Fixtures().parent_path() /
                       ("handar_bad_input_out_" + std::to_string(getpid()) + "_" + c.name);
  fs::remove_all(out);
  fs::create_directories(out);
  const RunResult run = Handar(Substitute(c.args, out), out);
  ExpectOneErrorLine(run, c.exit_code, Substitute(c.mention, out), out);
  for (const char* file : c.absent) EXPECT_FALSE(fs::exists(out / file)) << file << " was written";
  if (!HasFailure()) fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           return std::string(param.param.name);
                         });

TEST(BadInputFiles, UnreadableFile) {
  const fs::path file = Fixtures() / "unreadable.png";
  if (access(file.c_str(), R_OK) == 0)
    GTEST_SKIP() << "running as root: a mode-000 file stays readable, nothing to test";
  const fs::path out = Fixtures() / "unreadable_out";
  fs::create_directories(out);
  ExpectOneErrorLine(Handar("detect " + file.string(), out), 2, "unreadable.png", out);
  ExpectOneErrorLine(Handar("config --config " + file.string(), out), 2, "unreadable.png", out);
}

// --- A full disk ----------------------------------------------------------------------
// A 256 KiB tmpfs filled to the last byte. Needs mount(2) (root with CAP_SYS_ADMIN);
// skipped with a message elsewhere.
class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    mount_ = Fixtures().parent_path() / ("handar_full_disk_" + std::to_string(getpid()));
    fs::create_directories(mount_);
    if (mount("tmpfs", mount_.c_str(), "tmpfs", 0, "size=256k") != 0) {
      fs::remove(mount_);
      GTEST_SKIP() << "cannot mount a small tmpfs here (" << std::strerror(errno)
                   << "): the full-disk cases need root with CAP_SYS_ADMIN";
    }
    mounted_ = true;
    std::ofstream filler(mount_ / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (filler.write(block.data(), block.size())) {
    }
  }
  void TearDown() override {
    if (mounted_) umount2(mount_.c_str(), MNT_DETACH);
    std::error_code ec;
    fs::remove_all(mount_, ec);
  }

  // Runs `args` ({O} is the full disk) and checks the runtime failure contract.
  void ExpectWriteFailure(const std::string& args, const std::vector<std::string>& absent) {
    SCOPED_TRACE(args);
    const fs::path log = Fixtures() / "full_disk_log";
    fs::create_directories(log);
    std::string command = args;
    for (size_t at; (at = command.find("{O}")) != std::string::npos;)
      command.replace(at, 3, mount_.string());
    ExpectOneErrorLine(Handar(Substitute(command, log), log), 1, mount_.string(), mount_);
    for (const std::string& file : absent)
      EXPECT_FALSE(fs::exists(mount_ / file)) << file << " was written";
  }

  fs::path mount_;
  bool mounted_ = false;
};

TEST_F(FullDisk, Synth) { ExpectWriteFailure("synth --out {O}/s --frames 2", {"s/gt.jsonl"}); }

TEST_F(FullDisk, SynthThermal) {
  ExpectWriteFailure("synth-thermal --out {O}/t --frames 4", {"t/gt.json", "t/meta.json"});
}

TEST_F(FullDisk, RecordTemplates) {
  ExpectWriteFailure("record-templates --name a --out {O}/tpl --images {DIGIT}",
                     {"tpl/index.json", "tpl/a_1.png"});
}

TEST_F(FullDisk, CalibrateCamera) {
  const std::string boards = kData + "/chessboard/";
  ExpectWriteFailure("calibrate-camera --images " + boards + "left01.jpg " + boards +
                         "left02.jpg " + boards + "left03.jpg " + boards +
                         "left04.jpg --board 9x6 --square-mm 25 "
                         "--out {O}/cam.yml",
                     {"cam.yml"});
}

}  // namespace
}  // namespace handar
