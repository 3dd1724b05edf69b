// record-templates from a frame source: an image folder stands in for the camera (the
// same OpenFrameSource path a webcam or video file takes), then classify with the store.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "support/cli_test.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> Photos(int digit) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(std::string(HANDAR_TEST_DATA) + "/sign-digits/" +
                                              std::to_string(digit)))
    files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

class RecordFromSource : public handar::test::CliTest {
 protected:
  // A folder of frames: photos 0..7 of `digit` with a frame without a hand as the fourth.
  fs::path Folder(int digit) {
    const fs::path folder = dir_ / ("digit" + std::to_string(digit));
    fs::create_directories(folder);
    const auto photos = Photos(digit);
    int k = 0;
    for (int i = 0; i < 8; ++i, ++k) {
      if (k == 3) cv::imwrite((folder / "f03.png").string(), cv::Mat(100, 100, CV_8UC3, 90)), ++k;
      const cv::Mat photo = cv::imread(photos[i]);
      char name[16];
      std::snprintf(name, sizeof name, "f%02d.png", k);
      cv::imwrite((folder / name).string(), photo);
    }
    return folder;
  }

  // Exit code; stdout and stderr in out_ and err_.
  int Record(const std::string& name, const fs::path& folder, const std::string& extra = "") {
    return Run("record-templates --no-window --name " + name + " --out " +
               (dir_ / "store").string() + " --camera " + folder.string() +
               " --frames 6 --countdown 0.05" + extra);
  }
};

TEST_F(RecordFromSource, CountsDownSkipsPoorFramesAndTheStoreClassifies) {
  const fs::path open = Folder(5), fist = Folder(0);
  ASSERT_EQ(Record("zoom_in", open), 0) << err_;
  const std::string err = err_;
  // 30 frames a second: the first two fall in the 0.05 s countdown, the blank is skipped.
  EXPECT_NE(err.find("show 'zoom_in' in 1"), std::string::npos) << err;
  EXPECT_NE(err.find("skipping frame 3: no hand found"), std::string::npos) << err;
  EXPECT_NE(out_.find("zoom_in_1.png: template 'zoom_in' from 6 frame(s)"), std::string::npos);
  ASSERT_EQ(Record("zoom_out", fist), 0) << err_;
  // Again for a name: another template, nothing replaced.
  ASSERT_EQ(Record("zoom_in", open), 0);
  EXPECT_TRUE(fs::exists(dir_ / "store" / "zoom_in_1.png"));
  EXPECT_TRUE(fs::exists(dir_ / "store" / "zoom_in_2.png"));
  const std::string index = handar::test::Slurp(dir_ / "store" / "index.json");
  EXPECT_NE(index.find("\"frames\": 6"), std::string::npos) << index;

  // Photos the templates were not made from.
  std::string images;
  for (int digit : {5, 0})
    for (int i = 8; i < 13; ++i) images += " " + Photos(digit)[i];
  ASSERT_EQ(Run("classify --json --templates " + (dir_ / "store").string() + images), 0) << err_;
  std::istringstream in(out_);
  std::string line;
  int lines = 0, right = 0;
  while (std::getline(in, line)) {
    ++lines;
    right += line.find(lines <= 5 ? "\"label\":\"zoom_in\"" : "\"label\":\"zoom_out\"") !=
             std::string::npos;
  }
  EXPECT_EQ(lines, 10);
  EXPECT_GE(right, 8);
}

TEST_F(RecordFromSource, PerTemplateMakesOneTemplateForEveryKUsableFrames) {
  // Six usable frames, three to a template (the blank frame is not one of them).
  ASSERT_EQ(Record("zoom_in", Folder(5), " --per-template 3"), 0) << err_;
  EXPECT_NE(out_.find("zoom_in_1.png: template 'zoom_in' from 3 frame(s)"), std::string::npos)
      << out_;
  EXPECT_NE(out_.find("zoom_in_2.png: template 'zoom_in' from 3 frame(s)"), std::string::npos)
      << out_;
  EXPECT_FALSE(fs::exists(dir_ / "store" / "zoom_in_3.png"));
  // Seven photos, three to a template: the last one alone is under half a group.
  const auto photos = Photos(0);
  std::string images;
  for (int i = 0; i < 7; ++i) images += " " + photos[i];
  ASSERT_EQ(Run("record-templates --name zoom_out --per-template 3 --out " +
                (dir_ / "store").string() + " --images" + images),
            0)
      << err_;
  EXPECT_NE(err_.find("dropping the last 1 frame(s): fewer than half of 3 per template"),
            std::string::npos)
      << err_;
  EXPECT_NE(out_.find("zoom_out_2.png: template 'zoom_out' from 3 image(s)"), std::string::npos)
      << out_;
  EXPECT_FALSE(fs::exists(dir_ / "store" / "zoom_out_3.png"));
  const std::string index = handar::test::Slurp(dir_ / "store" / "index.json");
  size_t groups = 0;
  for (size_t at = index.find("\"frames\": 3"); at != std::string::npos;
       at = index.find("\"frames\": 3", at + 1))
    ++groups;
  EXPECT_EQ(groups, 4u) << index;
  // One usable photo is under half of a group of four: an error, the store unchanged.
  EXPECT_EQ(Run("record-templates --name zoom_out --per-template 4 --out " +
                (dir_ / "store").string() + " --images " + photos[7]),
            2);
  EXPECT_NE(err_.find("handar: error: only 1 usable frame(s)"), std::string::npos) << err_;
  EXPECT_EQ(handar::test::Slurp(dir_ / "store" / "index.json"), index);
  EXPECT_EQ(Run("record-templates --name a --per-template -1 --out " + (dir_ / "store").string() +
                " --images " + photos[7]),
            2);
  EXPECT_NE(err_.find("--per-template must be 1 or more"), std::string::npos) << err_;
}

TEST_F(RecordFromSource, ASourceWithoutAHandIsAnErrorAndWritesNothing) {
  const fs::path blank = dir_ / "blank";
  fs::create_directories(blank);
  for (const char* name : {"a.png", "b.png"})
    cv::imwrite((blank / name).string(), cv::Mat(100, 100, CV_8UC3, 90));
  EXPECT_EQ(Record("zoom_in", blank), 2);
  EXPECT_NE(err_.find("handar: error: no usable hand"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "store" / "index.json"));
  EXPECT_EQ(Record("zoom_in", dir_ / "missing"), 2);
  // --camera without --frames, and both sources at once, are usage errors.
  EXPECT_EQ(Run("record-templates --name a --out " + (dir_ / "store").string() + " --camera " +
                blank.string()),
            2);
}

// The live flow: `run --record-gesture` (and the t key) over a recorded video of each
// gesture: a countdown, then 30 usable frames into five templates in the user's store; the
// photos not recorded are then classified with that store.
TEST_F(RecordFromSource, RunRecordsGesturesLiveThatThenClassify) {
  const auto video = [&](int digit) {
    const fs::path folder = dir_ / ("video" + std::to_string(digit));
    fs::create_directories(folder);
    const auto photos = Photos(digit);
    for (int i = 0; i < 48; ++i) {
      char name[16];
      std::snprintf(name, sizeof name, "f%03d.png", i);
      cv::imwrite((folder / name).string(), cv::imread(photos[i % 20]));
    }
    return folder;
  };
  const std::string store = (dir_ / "mine").string();
  const std::string common = " --headless --record-templates " + store + " --record-countdown 0.2";
  ASSERT_EQ(Run("run --camera " + video(2).string() + common + " --record-gesture rotate_y"), 0)
      << err_;
  EXPECT_NE(err_.find("gestures from the shipped store"), std::string::npos) << err_;
  EXPECT_NE(err_.find("5 template(s) of rotate_y -> " + store), std::string::npos) << err_;
  // The t key after frame 2 starts the same recording under --record-name.
  ASSERT_EQ(Run("run --camera " + video(5).string() + common +
                " --record-name zoom_in --script 2:t"),
            0)
      << err_;
  EXPECT_NE(err_.find("5 template(s) of zoom_in -> " + store), std::string::npos) << err_;
  // A store that cannot take the templates is said on a line and left as it was.
  fs::create_directories(dir_ / "broken");
  std::ofstream(dir_ / "broken" / "index.json") << "not json";
  ASSERT_EQ(Run("run --camera " + video(2).string() + " --headless --record-countdown 0.2 " +
                "--record-gesture rotate_y --record-templates " + (dir_ / "broken").string()),
            0)
      << err_;
  EXPECT_NE(err_.find("the recorded rotate_y is not saved"), std::string::npos) << err_;
  EXPECT_EQ(handar::test::Slurp(dir_ / "broken" / "index.json"), "not json");
  // Photos 20 on of each digit were never recorded.
  for (const auto& [digit, name] : {std::pair{2, "rotate_y"}, std::pair{5, "zoom_in"}}) {
    const auto photos = Photos(digit);
    std::string images;
    for (size_t i = 20; i < photos.size(); ++i) images += " " + photos[i];
    ASSERT_EQ(Run("classify --templates " + store + images), 0) << err_;
    size_t right = 0;
    for (size_t at = out_.find(std::string(": ") + name); at != std::string::npos;
         at = out_.find(std::string(": ") + name, at + 1))
      ++right;
    EXPECT_GE(right, photos.size() - 20 - 1) << out_;
  }
}

}  // namespace
