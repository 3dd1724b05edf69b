// Background pools as a user gives them (`handar synth --background DIR`) and `handar
// eval-hands` and `eval-pose --seeds` over one: a folder is its photos in name order, a bad
// folder or photo is one error line before anything is written, and the evaluations'
// tables count the frames.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "app/pool_runs.h"
#include "core/paths.h"
#include "support/cli_test.h"

namespace handar {
namespace {

namespace fs = std::filesystem;
using test::Slurp;

class PoolCli : public test::CliTest {
 protected:
  // A pool of two bundled photos (copied) in dir_/pool.
  fs::path Pool() const {
    const fs::path pool = dir_ / "pool";
    fs::create_directories(pool);
    for (const char* name : {"starry_night.jpg", "board.jpg"})
      fs::copy_file(DataPath(std::string("assets/backgrounds/") + name), pool / name);
    return pool;
  }
};

TEST_F(PoolCli, AFolderIsItsPhotosInNameOrder) {
  const fs::path pool = Pool();
  const std::string options = " --frames 2 --seed 5";
  ASSERT_EQ(Handar("synth --out " + Path("by_folder") + " --background " + pool.string() + options)
                .exit_code,
            0);
  ASSERT_EQ(
      Handar("synth --out " + Path("by_files") + " --background " + (pool / "board.jpg").string() +
             " " + (pool / "starry_night.jpg").string() + options)
          .exit_code,
      0);
  EXPECT_EQ(Slurp(dir_ / "by_folder" / "frames" / "000001.png"),
            Slurp(dir_ / "by_files" / "frames" / "000001.png"));
  EXPECT_FALSE(Slurp(dir_ / "by_folder" / "gt.jsonl").empty());
}

TEST_F(PoolCli, BadPoolsAreOneErrorLineAndWriteNothing) {
  fs::create_directories(dir_ / "empty");
  test::WriteFile(dir_ / "empty" / "notes.txt", "no photos here\n");
  fs::create_directories(dir_ / "fake");
  test::WriteFile(dir_ / "fake" / "photo.jpg", "this is text, not a JPEG\n");
  fs::create_directories(dir_ / "tiny");
  cv::imwrite((dir_ / "tiny" / "small.png").string(),
              cv::Mat(32, 32, CV_8UC3, cv::Scalar(9, 9, 9)));
  const std::pair<const char*, const char*> cases[] = {
      {"empty", "no image files"}, {"fake", "photo.jpg"}, {"tiny", "too small"}};
  for (const auto& [folder, mentions] : cases)
    for (const std::string command :
         {"synth --frames 1", "eval-hands --frames 1 --seeds 1", "eval-pose --frames 1 --seeds 1"}) {
      const fs::path out = dir_ / (std::string("out_") + folder);
      ExpectInputError(
          command + " --out " + out.string() + " --background " + (dir_ / folder).string(),
          mentions);
      EXPECT_FALSE(fs::exists(out)) << command << " " << folder;
    }
  ExpectInputError("eval-hands --seeds 9-3 --out " + Path("out_seeds"), "--seeds");
  ExpectInputError("eval-pose --seeds 9-3 --out " + Path("out_seeds"), "--seeds");
  ExpectInputError("eval-pose --out " + Path("out_seeds"), "either --scenes or --seeds");
  ExpectInputError("eval-pose --hands-alone --scenes " + Path("x") + " --out " + Path("out_seeds"),
                   "--hands-alone needs --seeds");
  ExpectInputError("eval-pose --seeds 3 --scenes " + Path("x") + " --out " + Path("out_seeds"),
                   "either --scenes or --seeds");
  EXPECT_FALSE(fs::exists(dir_ / "out_seeds"));
}

// Seed 104 places the hand with fingers beyond the image from its first frame: the
// untracked frames showing fewer than four fingertips are counted as the truth tells them.
TEST_F(PoolCli, EvalHandsCountsTheFramesShowingFewTips) {
  ASSERT_EQ(Run("eval-hands --background " + Pool().string() +
                " --seeds 104 --sequence static --frames 3 --composites 0 --out " + Path("few")),
            0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "few" / "summary.json"));
  std::istringstream lines(Slurp(dir_ / "few" / "frames.jsonl"));
  int frames = 0, few = 0;
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json f = nlohmann::json::parse(line);
    ++frames;
    int in_view = 0;
    for (const auto& tip : f["truth"])
      in_view += tip["extended"].get<bool>() && tip["visible"].get<bool>();
    few += in_view < 4 && !f["tracked"].get<bool>();
  }
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(few, 3);
  int counted = 0;
  for (const auto& [status, row] : summary["untracked"].items())
    counted += row["few_in_view"].get<int>();
  EXPECT_EQ(counted, few);
  EXPECT_NE(out_.find("| under four tips in view |"), std::string::npos) << out_;
}

TEST_F(PoolCli, EvalHandsCountsTheFramesOfEveryRun) {
  const fs::path pool = Pool();
  // Two seeds, two kinds: four runs of 3 frames, the two photos in turn; the skin tones of
  // seed 3 are types 1 and 2, those of seed 4 shifted by one, types 2 and 3.
  ASSERT_EQ(
      Run("eval-hands --background " + pool.string() +
          " --seeds 3-4 --sequence static --sequence smooth --frames 3 --composites 0 "
          "--run-frames 'static s3' --out " +
          Path("eval")),
      0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "eval" / "summary.json"));
  EXPECT_EQ(summary["runs"], 4);
  EXPECT_EQ(summary["all"]["frames_in_view"], 12);
  EXPECT_EQ(summary["by_photo"]["board.jpg"]["frames_in_view"], 6);
  EXPECT_EQ(summary["by_photo"]["starry_night.jpg"]["frames_in_view"], 6);
  EXPECT_EQ(summary["by_sequence"]["static"]["frames_in_view"], 6);
  ASSERT_EQ(summary["by_skin_tone"].size(), 3u);
  EXPECT_EQ(summary["by_skin_tone"]["type 1"]["frames_in_view"], 3);
  EXPECT_EQ(summary["by_skin_tone"]["type 2"]["frames_in_view"], 6);
  EXPECT_EQ(summary["by_skin_tone"]["type 3"]["frames_in_view"], 3);
  // Photos without skin-coloured regions: the hand is found in every frame.
  EXPECT_EQ(summary["all"]["hand_found"], 1.0);
  EXPECT_NE(out_.find("| all runs | 12 |"), std::string::npos) << out_;
  EXPECT_EQ(Slurp(dir_ / "eval" / "table.md"), out_);
  const cv::Mat mosaic = cv::imread((dir_ / "eval" / "worst.png").string());
  EXPECT_EQ(mosaic.cols, 4 * 320);
  EXPECT_EQ(mosaic.rows, 240);
  EXPECT_FALSE(fs::exists(dir_ / "eval" / "before-after.png"));
  EXPECT_FALSE(summary.contains("composites"));
  EXPECT_FALSE(fs::exists(dir_ / "eval" / "composites-worst.png"));
  // One line per frame in view, whose counts add up to the summary's.
  std::istringstream lines(Slurp(dir_ / "eval" / "frames.jsonl"));
  int frames = 0, found = 0, tracked = 0;
  // frames, under four tips in view, no hand, tips there, other side
  std::map<std::string, std::array<int, 5>> untracked;
  int few_in_view = 0;
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json f = nlohmann::json::parse(line);
    ++frames;
    found += f["hand_found"].get<bool>();
    tracked += f["tracked"].get<bool>();
    int in_view = 0;
    for (const auto& tip : f["truth"])
      in_view += tip["extended"].get<bool>() && tip["visible"].get<bool>();
    if (!f["tracked"].get<bool>()) {
      std::array<int, 5>& u = untracked[f["status"].get<std::string>()];
      ++u[0];
      u[1] += in_view < 4;
      few_in_view += in_view < 4;
      u[2] += !f["hand_found"].get<bool>();
      u[3] += f["hand_found"].get<bool>() && f["matched"].get<int>() >= 4 &&
              f["spurious"].get<int>() == 0;
      u[4] += !f["hand"].is_null() && f["hand"]["side"] == "right";
    }
    ASSERT_EQ(f["truth"].size(), 5u);
    int matched = 0;
    for (const auto& tip : f["truth"]) matched += tip["matched"].get<bool>();
    EXPECT_EQ(matched, f["matched"].get<int>());
    EXPECT_EQ(f["hand"].is_null(), !f["hand_found"].get<bool>());
  }
  EXPECT_EQ(frames, 12);
  EXPECT_EQ(found, 12);
  EXPECT_NEAR(tracked / 12.0, summary["all"]["pose_tracked"].get<double>(), 1e-3);
  // Why no pose: the untracked frames by status, as the frame lines tell them.
  ASSERT_EQ(summary["untracked"].size(), untracked.size());
  int untracked_frames = 0;
  for (const auto& [status, row] : summary["untracked"].items())
    untracked_frames += row["frames"].get<int>();
  EXPECT_EQ(untracked_frames, frames - tracked);
  for (const auto& [status, u] : untracked) {
    const nlohmann::json& row = summary["untracked"][status];
    EXPECT_EQ(row["frames"], u[0]) << status;
    EXPECT_EQ(row["few_in_view"], u[1]) << status;
    EXPECT_EQ(row["no_hand"], u[2]) << status;
    EXPECT_EQ(row["tips_there"], u[3]) << status;
    EXPECT_EQ(row["other_side"], u[4]) << status;
  }
  EXPECT_EQ(few_in_view, 0);  // these runs show every fingertip
  // --run-frames: every frame of the one run named so, at the frame's size.
  std::vector<fs::path> runs;
  for (const auto& entry : fs::directory_iterator(dir_ / "eval" / "runs")) runs.push_back(entry);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_NE(runs[0].filename().string().find("static s3"), std::string::npos);
  for (const char* name : {"f000.png", "f001.png", "f002.png"}) {
    const cv::Mat frame = cv::imread((runs[0] / name).string());
    EXPECT_EQ(frame.size(), cv::Size(640, 480)) << name;
  }
  EXPECT_FALSE(fs::exists(runs[0] / "f003.png"));
}

// Real hands pasted over the pool: each composite counted once overall and once by its
// finger count, judged by both configs; bad counts and hand folders are one error line.
TEST_F(PoolCli, EvalHandsPastesRealHandsOverThePool) {
  const fs::path pool = Pool();
  test::WriteFile(dir_ / "loose.json", R"({"skin": {"cr_min": 120}})");
  ASSERT_EQ(Run("eval-hands --background " + pool.string() +
                " --seeds 3 --sequence static --frames 1 --composites 40 --baseline " +
                Path("loose.json") + " --out " + Path("eval")),
            0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "eval" / "summary.json"));
  EXPECT_EQ(summary["composites"]["composites"], 40);
  EXPECT_EQ(summary["composites_baseline"]["composites"], 40);
  int sum = 0;
  for (const auto& [name, t] : summary["composites_by_fingers"].items())
    sum += t["composites"].get<int>();
  EXPECT_EQ(sum, 40);
  // Hands 0-39 in name order are digits 0 and 1 (32 and 31 photos): no finger, then one.
  EXPECT_EQ(summary["composites_by_fingers"]["0 fingers"]["composites"], 32);
  EXPECT_EQ(summary["composites_by_fingers"]["1 fingers"]["composites"], 8);
  // Over two photos without skin-coloured regions, and without faces (34 of 40 found).
  EXPECT_GE(summary["composites"]["hand_found"].get<double>(), 0.8);
  EXPECT_EQ(summary["composites"]["face_frames"], 0);
  EXPECT_NE(out_.find("| real hands | 40 |"), std::string::npos) << out_;
  const std::string scenes = " --background " + pool.string() + " --seeds 3 --frames 1";
  ExpectInputError("eval-hands --composites -3 --out " + Path("bad") + scenes, "--composites");
  fs::create_directories(dir_ / "no_digits");
  ExpectInputError("eval-hands --hands " + Path("no_digits") + " --out " + Path("bad") + scenes,
                   "no_digits");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// The labelled faces in view and how many the face detector held, frame by frame: over a
// photo whose face is labelled (tests/data/faces), in the view of seed 26 (most seeds zoom
// into the small photo past its face), the cascade's finer pyramid step finds it at the
// first search and holds it; with faces off none is held. A bad label file is one error
// line before anything is written.
TEST_F(PoolCli, EvalHandsCountsTheLabelledFacesTheDetectorHolds) {
  const fs::path pool = dir_ / "faces";
  fs::create_directories(pool);
  fs::copy_file(DataPath("tests/data/faces/dahlgren.jpg"), pool / "dahlgren.jpg");
  test::WriteFile(dir_ / "faces.tsv", "dahlgren.jpg\t63,49,110,110\n");
  test::WriteFile(dir_ / "fine.json", R"({"faces": {"scale_step": 1.1}})");
  test::WriteFile(dir_ / "off.json", R"({"faces": {"enabled": false}})");
  const std::string scenes = " --background " + pool.string() + " --face-labels " +
                             Path("faces.tsv") + " --seeds 26 --sequence static --frames 6 " +
                             "--composites 0";
  ASSERT_EQ(Run("eval-hands --config " + Path("fine.json") + scenes + " --out " + Path("on")), 0)
      << err_;
  EXPECT_NE(out_.find("| faces | labelled faces in view"), std::string::npos) << out_;
  ASSERT_EQ(Run("eval-hands --config " + Path("off.json") + scenes + " --out " + Path("off")), 0)
      << err_;
  const nlohmann::json on = nlohmann::json::parse(Slurp(dir_ / "on" / "summary.json"))["all"];
  const nlohmann::json off = nlohmann::json::parse(Slurp(dir_ / "off" / "summary.json"))["all"];
  EXPECT_EQ(on["labelled_faces_in_view"], 6);
  EXPECT_EQ(on["labelled_faces_found"], 6);
  EXPECT_EQ(off["labelled_faces_in_view"], 6);
  EXPECT_EQ(off["labelled_faces_found"], 0);
  test::WriteFile(dir_ / "bad.tsv", "dahlgren.jpg\t63,49,110\n");
  ExpectInputError("eval-hands --face-labels " + Path("bad.tsv") + " --background " +
                       pool.string() + " --seeds 500 --frames 1 --out " + Path("bad"),
                   "bad.tsv");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// --hands-alone: the rendered hands over flat grey, so the chain sees their exact masks.
// Over a portrait (skin and a face beside the hand) the room is gone from the frames and
// nothing but the hand is reported; the frames written show the grey where the room was.
TEST_F(PoolCli, EvalHandsWithTheHandsAloneSeesNoRoom) {
  const fs::path pool = dir_ / "portrait";
  fs::create_directories(pool);
  fs::copy_file(DataPath("tests/data/faces/dahlgren.jpg"), pool / "dahlgren.jpg");
  ASSERT_EQ(Run("eval-hands --hands-alone --background " + pool.string() +
                " --seeds 26 --sequence static --frames 4 --composites 0 --run-frames s26 --out " +
                Path("alone")),
            0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "alone" / "summary.json"));
  EXPECT_EQ(summary["hands_alone"], true);
  EXPECT_EQ(summary["all"]["frames_in_view"], 4);
  EXPECT_EQ(summary["all"]["false_hand_frames"], 0);
  EXPECT_EQ(summary["all"]["hand_found"], 1.0);
  const fs::path runs = dir_ / "alone" / "runs";
  ASSERT_TRUE(fs::is_directory(runs));
  const fs::path run = fs::directory_iterator(runs)->path();
  const cv::Mat frame = cv::imread((run / "f000.png").string());
  ASSERT_FALSE(frame.empty());
  // The top-left corner lies far from the hand: the grey, untouched by the overlays.
  EXPECT_EQ(frame.at<cv::Vec3b>(2, 2), kHandsAloneGrey);
  // The pose over the same runs: flagged in its summary, every frame judged.
  ASSERT_EQ(Run("eval-pose --hands-alone --background " + pool.string() +
                " --seeds 26 --sequence static --frames 4 --out " + Path("pose")),
            0)
      << err_;
  const nlohmann::json pose = nlohmann::json::parse(Slurp(dir_ / "pose" / "summary.json"));
  EXPECT_EQ(pose["hands_alone"], true);
  EXPECT_EQ(pose["all"]["frames_in_view"], 4);
}

// A baseline config runs beside the one under test over the same frames: its figures are
// those of a run of its own, and its worst frames stand beside the same frames after.
TEST_F(PoolCli, ABaselineRunsBesideTheConfigUnderTest) {
  const fs::path pool = Pool();
  test::WriteFile(dir_ / "loose.json", R"({"skin": {"cr_min": 120}})");
  const std::string scenes = " --background " + pool.string() +
                             " --seeds 3-3 --sequence static --frames 3 --composites 0";
  ASSERT_EQ(Run("eval-hands --config " + Path("loose.json") + scenes + " --out " + Path("alone")),
            0)
      << err_;
  ASSERT_EQ(Run("eval-hands --baseline " + Path("loose.json") + scenes + " --out " + Path("both")),
            0)
      << err_;
  const nlohmann::json alone = nlohmann::json::parse(Slurp(dir_ / "alone" / "summary.json"));
  const nlohmann::json both = nlohmann::json::parse(Slurp(dir_ / "both" / "summary.json"));
  EXPECT_EQ(both["baseline"], alone["all"]);
  EXPECT_NE(out_.find("| loose.json | 3 |"), std::string::npos) << out_;
  const cv::Mat pairs = cv::imread((dir_ / "both" / "before-after.png").string());
  EXPECT_EQ(pairs.cols, 4 * 320);
  EXPECT_EQ(pairs.rows, 240);
  ExpectInputError("eval-hands --baseline " + Path("missing.json") + scenes + " --out " +
                       Path("bad"),
                   "missing.json");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// The pose over the same kind of runs: every frame counted once per group, and over two
// plain photos the hand is followed without a flip. The baseline (the pose without gate,
// palm check and hold) holds no pose, and the worst run is plotted before and after.
TEST_F(PoolCli, EvalPoseCountsTheFramesAndFlipsOfEveryRun) {
  const fs::path pool = Pool();
  ASSERT_EQ(Run("eval-pose --background " + pool.string() +
                " --seeds 3-4 --sequence static --sequence smooth --frames 12 --baseline " +
                DataPath("assets/configs/pose-ungated.json") + " --out " + Path("pose")),
            0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "pose" / "summary.json"));
  EXPECT_EQ(summary["runs"], 4);
  EXPECT_EQ(summary["all"]["frames_in_view"], 48);
  EXPECT_EQ(summary["by_photo"]["board.jpg"]["frames_in_view"], 24);
  EXPECT_EQ(summary["by_sequence"]["smooth"]["runs"], 2);
  EXPECT_EQ(summary["by_skin_tone"]["type 2"]["frames_in_view"], 24);
  EXPECT_EQ(summary["all"]["flips"], 0);
  EXPECT_GE(summary["all"]["tracked"].get<int>(), 40);
  EXPECT_LT(summary["all"]["median_rotation_deg"].get<double>(), 5.0);
  EXPECT_GE(summary["all"]["p99_rotation_deg"].get<double>(),
            summary["all"]["p90_rotation_deg"].get<double>());
  EXPECT_EQ(summary["baseline"]["held"], 0);
  EXPECT_EQ(summary["baseline"]["frames_in_view"], 48);
  EXPECT_NE(out_.find("| all runs | 4 | 48 |"), std::string::npos) << out_;
  EXPECT_NE(out_.find("| pose-ungated.json | 4 | 48 |"), std::string::npos) << out_;
  EXPECT_EQ(Slurp(dir_ / "pose" / "table.md"), out_);
  const cv::Mat plot = cv::imread((dir_ / "pose" / "worst-run.png").string());
  EXPECT_EQ(plot.cols, 900);
  EXPECT_EQ(plot.rows, 2 * (220 + 50) + 40);  // two panels: before and after
}

// A store against synthetic right hands: every frame in view counted once frame by frame,
// the live protocol from --settle on; over two plain photos the shipped store names the
// open hand in most frames. Bad options are one error line.
TEST_F(PoolCli, EvalGesturesCountsEveryFrameUnderBothProtocols) {
  const fs::path pool = Pool();
  ASSERT_EQ(Run("eval-gestures --background " + pool.string() +
                " --seeds 3-4 --gesture zoom_in --gesture none --frames 12 --settle 4 --out " +
                Path("eval")),
            0)
      << err_;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "eval" / "summary.json"));
  EXPECT_EQ(summary["runs"], 4);
  const nlohmann::json& store = summary["templates"];
  EXPECT_EQ(store["frame_by_frame"]["command_frames"], 24);
  EXPECT_EQ(store["frame_by_frame"]["none_frames"], 24);
  EXPECT_EQ(store["live"]["command_frames"], 16);
  EXPECT_EQ(store["live"]["none_frames"], 16);
  EXPECT_EQ(store["live_frames"], 32);
  EXPECT_EQ(store["by_gesture"]["zoom_in"]["frame_by_frame"]["command_frames"], 24);
  EXPECT_GE(store["frame_by_frame"]["right"].get<double>(), 0.5);
  EXPECT_EQ(Slurp(dir_ / "eval" / "table.md"), out_);
  const std::string base = " --background " + pool.string() + " --seeds 3 --out " + Path("bad");
  ExpectInputError("eval-gestures --frames 5 --settle 5" + base, "--settle");
  ExpectInputError("eval-gestures --gesture wave" + base, "--gesture");
  ExpectInputError("eval-gestures --templates " + Path("no_store") + base, "no_store");
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

}  // namespace
}  // namespace handar
