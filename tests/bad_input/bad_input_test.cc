// The bad-input suite: every `handar` subcommand run on broken inputs (zero-byte and
// truncated files, wrong image depths, NaN/Inf and overflowing numbers, huge dimensions,
// directories where files belong and files where folders belong, unreadable files, a full
// disk for outputs). Each case must give the documented exit code (2 bad input, 1 runtime
// failure), exactly one "handar: error: ..." line naming the culprit (any other stderr line
// is one of handar's own "handar: ..." notes), and leave no output file that looks
// complete and no temporary file behind.
//
// The cases are one table (kCases); add a row for each new subcommand or input. {F} is the
// folder of broken fixtures (fixtures.h; under ctest written once for all cases), {O} an
// empty output folder per case.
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
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixtures.h"
#include "support/cli_test.h"

#ifndef HANDAR_BINARY
#error "HANDAR_BINARY must be defined by the build"
#endif

namespace handar {
namespace {

namespace fs = std::filesystem;

const std::string& kData = kBadInputData;
const std::string& kDigit = kBadInputDigit;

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
    // OpenCV 4.6's YAML reader loops for ever on these (libFuzzer, contact_camera); the
    // grammar check refuses them first, at the line that leaves the subset.
    {"pose_yaml_opencv_loops_on", "pose --images {F}/frames --intrinsics {F}/yaml_hang.yml", 2,
     "yaml_hang.yml: line 1:"},
    {"pose_yaml_opencv_loops_on_after_a_valid_directive",
     "pose --images {F}/frames --intrinsics {F}/yaml_hang_body.yml", 2,
     "yaml_hang_body.yml: line 2:"},
    {"pose_xml_camera_file", "pose --images {F}/frames --intrinsics {F}/camera.xml", 2,
     "camera.xml: line 1: an XML FileStorage file"},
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

// Scratch space of this process (case outputs, the full-disk mount), removed at exit.
const fs::path& Scratch() {
  struct Dir {
    fs::path path = fs::temp_directory_path() / ("handar_bad_input_" + std::to_string(getpid()));
    Dir() {
      fs::remove_all(path);
      fs::create_directories(path);
    }
    ~Dir() {  // kept when a case failed, for a look at its outputs
      std::error_code ec;
      if (::testing::UnitTest::GetInstance()->Passed()) fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

// The fixtures ctest wrote once (HANDAR_BAD_INPUT_FIXTURES, see CMakeLists.txt), else
// (the executable run by hand) written for this process under Scratch().
const fs::path& Fixtures() {
  static const fs::path dir = [] {
    if (const char* shared = std::getenv("HANDAR_BAD_INPUT_FIXTURES")) {
      if (!fs::exists(fs::path(shared) / "complete"))
        throw std::runtime_error(std::string(shared) + " lacks the fixtures (bad_input_fixtures)");
      return fs::path(shared);
    }
    return BuildBadInputFixtures(Scratch() / "fixtures");
  }();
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

// How gtest, and so ctest's list of tests, shows a case: by its name, not its bytes.
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, OneErrorLineDocumentedExitCodeNoPartialOutput) {
  const Case& c = GetParam();
  const fs::path out = Scratch() / ("out_" + std::string(c.name));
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
  const fs::path out = Scratch() / "unreadable_out";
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
    mount_ = Scratch() / "full_disk";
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
    const fs::path log = Scratch() / "full_disk_log";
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
