// Ground truth of the synthetic scenes is consistent with itself and with the pixels:
// fingertips_3d projected with the intrinsics and pose give fingertips_2d; visible tips
// lie on the hand's mask; frames do not depend on render order; the ArUco marker is
// found by OpenCV where the ground truth puts its corners.
#include "synth/scene_generator.h"

#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "synth/background_pool.h"
#include "support/cli_test.h"

namespace handar {
namespace {

SynthParams Scene(const std::string& sequence, const std::string& gesture = "") {
  SynthParams p;
  p.sequence = sequence;
  p.gesture = gesture;
  return p;
}

// Reads a point list of the gt line back, as a consumer of gt.jsonl would.
template <class P>
std::vector<P> Points(const nlohmann::ordered_json& list) {
  std::vector<P> out;
  for (const auto& p : list) {
    if constexpr (std::is_same_v<P, cv::Point3d>)
      out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    else
      out.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  return out;
}

cv::Vec3d Vec(const nlohmann::ordered_json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

struct Case {
  std::string sequence, gesture;
  bool marker;
};

const Case kCases[] = {{"smooth", "", true},      {"fast", "", false},
                       {"flip", "", false},       {"leave", "", false},
                       {"two-hands", "", true},   {"static", "zoom_out", false},
                       {"smooth", "none", false}, {"smooth", "rotate_y", false}};

TEST(SceneGenerator, ProjectedFingertipsMatchTheirImagePositions) {
  int checked = 0;
  for (const Case& c : kCases) {
    SynthParams params = Scene(c.sequence, c.gesture);
    params.marker = c.marker;
    SceneGenerator generator(params, 11);
    cv::Mat bgr, mask;
    FrameTruth truth;
    for (int frame : {0, 37, 71}) {
      generator.Render(frame, &bgr, &mask, &truth);
      const nlohmann::ordered_json line = TruthToJson(truth, "x.png");
      const auto& k = line["intrinsics"];
      const cv::Matx33d camera(k["fx"].get<double>(), 0, k["cx"].get<double>(), 0,
                               k["fy"].get<double>(), k["cy"].get<double>(), 0, 0, 1);
      for (const auto& hand : line["hands"]) {
        std::vector<cv::Point3d> tips = Points<cv::Point3d>(hand["fingertips_3d"]);
        tips.emplace_back(0, 0, 0);  // the palm centre, the frame's origin
        std::vector<cv::Point2d> expected = Points<cv::Point2d>(hand["fingertips_2d"]);
        expected.push_back(
            Points<cv::Point2d>(nlohmann::ordered_json::array({hand["palm_2d"]}))[0]);
        std::vector<cv::Point2d> projected;
        cv::projectPoints(tips, Vec(hand["rvec"]), Vec(hand["tvec"]), camera, cv::noArray(),
                          projected);
        for (size_t i = 0; i < tips.size(); ++i, ++checked)
          EXPECT_LT(cv::norm(projected[i] - expected[i]), 0.1)
              << c.sequence << " frame " << frame << " point " << i;
      }
      // The top level repeats the main hand.
      EXPECT_EQ(line["fingertips_2d"], line["hands"][0]["fingertips_2d"]);
      if (c.marker) {
        const auto& m = line["marker"];
        const double h = m["size_mm"].get<double>() / 2;
        const std::vector<cv::Point3d> corners = {{-h, h, 0}, {h, h, 0}, {h, -h, 0}, {-h, -h, 0}};
        std::vector<cv::Point2d> projected;
        cv::projectPoints(corners, Vec(m["rvec"]), Vec(m["tvec"]), camera, cv::noArray(),
                          projected);
        const std::vector<cv::Point2d> expected = Points<cv::Point2d>(m["corners_2d"]);
        for (size_t i = 0; i < 4; ++i) EXPECT_LT(cv::norm(projected[i] - expected[i]), 0.1);
      } else {
        EXPECT_TRUE(line["marker"].is_null());
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(SceneGenerator, VisibleFingertipsLieOnTheMask) {
  int visible = 0, hidden = 0;
  for (const Case& c : kCases) {
    SceneGenerator generator(Scene(c.sequence, c.gesture), 5);
    cv::Mat bgr, mask;
    FrameTruth truth;
    for (int frame = 0; frame < 90; frame += 15) {
      generator.Render(frame, &bgr, &mask, &truth);
      ASSERT_EQ(mask.type(), CV_8UC1);
      ASSERT_EQ(mask.size(), bgr.size());
      for (const HandTruth& h : truth.hands)
        for (size_t f = 0; f < 5; ++f) {
          if (!h.visible[f]) {
            ++hidden;
            continue;
          }
          ++visible;
          const cv::Point p(static_cast<int>(std::lround(h.fingertips_2d[f].x)),
                            static_cast<int>(std::lround(h.fingertips_2d[f].y)));
          EXPECT_EQ(mask.at<uchar>(p), 255) << c.sequence << " frame " << frame << " finger " << f;
        }
    }
  }
  EXPECT_GT(visible, 150);
  EXPECT_GT(hidden, 10);  // the leave, flip and fist frames hide some
}

TEST(SceneGenerator, FramesDoNotDependOnRenderOrder) {
  SynthParams params = Scene("two-hands");
  params.marker = true;
  SceneGenerator a(params, 3), b(params, 3);
  cv::Mat first, mask, other, again;
  FrameTruth truth, truth_again;
  a.Render(12, &first, &mask, &truth);
  a.Render(4, &other, &mask, &truth_again);
  a.Render(12, &again, &mask, &truth_again);
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0);
  b.Render(12, &again, &mask, &truth_again);
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0);
  EXPECT_EQ(TruthToJson(truth, "f").dump(), TruthToJson(truth_again, "f").dump());
  EXPECT_GT(cv::norm(first, other, cv::NORM_L1), 0);
}

TEST(SceneGenerator, TheSeedDrawsTheRun) {
  SceneGenerator a(Scene("smooth"), 1), b(Scene("smooth"), 2);
  EXPECT_NE(a.camera().fx, b.camera().fx);
  for (const SceneGenerator* g : {&a, &b}) {
    // A webcam of 50-65 degrees horizontal field of view, principal point near the centre.
    EXPECT_GE(g->camera().fx, 500);
    EXPECT_LE(g->camera().fx, 800);
    EXPECT_NEAR(g->camera().cx, 319.5, 13);
  }
}

TEST(SceneGenerator, TheMarkerIsFoundWhereTheTruthPutsIt) {
  SynthParams params = Scene("smooth");
  params.marker = true;
  params.tilt_max_deg = 25;
  params.distance_min_mm = 350;
  params.noise_max = 2;
  params.jpeg_probability = 0;
  SceneGenerator generator(params, 8);
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  int found = 0;
  cv::Mat bgr, mask;
  FrameTruth truth;
  for (int frame = 0; frame < 60; frame += 10) {
    generator.Render(frame, &bgr, &mask, &truth);
    ASSERT_TRUE(truth.marker.has_value());
    std::vector<int> ids;
    std::vector<std::vector<cv::Point2f>> corners;
    cv::aruco::detectMarkers(bgr, dictionary, corners, ids);
    for (size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] != params.marker_id) continue;
      ++found;
      for (size_t k = 0; k < 4; ++k)
        EXPECT_LT(cv::norm(cv::Point2d(corners[i][k]) - truth.marker->corners_2d[k]), 2.0)
            << "frame " << frame << " corner " << k;
    }
  }
  EXPECT_GE(found, 5);
}

// "cycle": one command after another, each held 1.5 s (45 frames at 30 fps), never the
// same twice in a row, labelled once the 0.3 s blend is done and unlabelled during it.
TEST(SceneGenerator, ACycleShowsOneCommandAfterAnother) {
  SceneGenerator generator(Scene("smooth", "cycle"), 21);
  cv::Mat bgr, mask;
  FrameTruth truth;
  std::vector<std::string> segments(4);
  for (int i = 0; i < 180; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    const HandTruth& hand = truth.hands.front();
    EXPECT_EQ(hand.side, HandSide::kRight);
    const int into = i % 45;
    if (i >= 45 && into < 9) {
      EXPECT_EQ(hand.gesture, "") << i;  // blending
    }
    if (into < 10) continue;
    ASSERT_FALSE(hand.gesture.empty()) << i;
    if (segments[i / 45].empty()) segments[i / 45] = hand.gesture;
    EXPECT_EQ(hand.gesture, segments[i / 45]) << i;
  }
  for (int k = 1; k < 4; ++k) EXPECT_NE(segments[k], segments[k - 1]) << k;
}

TEST(SceneGenerator, BadParamsAreInputErrors) {
  SynthParams p = Scene("spiral");
  EXPECT_THROW(SceneGenerator(p, 1), Error);
  p = Scene("smooth");
  p.distance_min_mm = 800;
  EXPECT_THROW(SceneGenerator(p, 1), Error);
  p = Scene("smooth");
  p.backgrounds = {"/nonexistent/photo.jpg"};
  EXPECT_THROW(SceneGenerator(p, 1), Error);
}

}  // namespace
}  // namespace handar

namespace handar {
namespace {

using PhotoMapping = test::CliTest;

// A red box on a grey photo lands where PhotoToFrame() says, whatever the run's crop,
// scale and mirroring: red inside the mapped box, grey just outside it (off the hands).
TEST_F(PhotoMapping, PhotoBoxesLandWherePhotoToFrameSays) {
  cv::Mat photo(600, 800, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Rect red(300, 200, 100, 80);
  photo(red).setTo(cv::Scalar(0, 0, 255));
  const std::string path = Path("photo.png");
  ASSERT_TRUE(cv::imwrite(path, photo));
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    SynthParams params;
    params.sequence = "static";
    params.backgrounds = {path};
    SceneGenerator generator(params, seed);
    EXPECT_EQ(generator.background_photo(), path);
    cv::Mat bgr, mask;
    FrameTruth truth;
    generator.Render(0, &bgr, &mask, &truth);
    const cv::Rect2d box = generator.PhotoToFrame(red);
    const auto is_red = [&](int x, int y) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      return p[2] > 150 && p[1] < 100;
    };
    int inside = 0, outside = 0, checked_in = 0, checked_out = 0;
    for (int y = 0; y < bgr.rows; y += 2)
      for (int x = 0; x < bgr.cols; x += 2) {
        if (mask.at<uint8_t>(y, x)) continue;
        const cv::Point2d p(x + 0.5, y + 0.5);
        const cv::Rect2d in(box.x + 3, box.y + 3, box.width - 6, box.height - 6);
        const cv::Rect2d out(box.x - 3, box.y - 3, box.width + 6, box.height + 6);
        if (in.contains(p)) ++checked_in, inside += is_red(x, y);
        if (!out.contains(p)) ++checked_out, outside += is_red(x, y);
      }
    EXPECT_GT(checked_in, 100) << "seed " << seed;
    EXPECT_EQ(inside, checked_in) << "seed " << seed;
    EXPECT_EQ(outside, 0) << "seed " << seed;
  }
}

// The face labels name photos of the pool, and a malformed line is one clear error.
TEST_F(PhotoMapping, FaceLabelsNamePoolPhotosAndBadLinesAreErrors) {
  const auto labels = LoadFaceLabels();
  EXPECT_GE(labels.size(), 20u);
  const std::string pool = test::Slurp(DataPath("assets/background_pool.tsv"));
  for (const auto& [name, faces] : labels) {
    const size_t split = name.find("__");
    ASSERT_NE(split, std::string::npos) << name;
    const std::string package = name.substr(0, split), file = name.substr(split + 2);
    EXPECT_NE(pool.find("\t" + package + "\t"), std::string::npos) << name;
    EXPECT_NE(pool.find("/" + file + "\t"), std::string::npos) << name;
    EXPECT_FALSE(faces.empty()) << name;
  }
  test::WriteFile(Path("bad.tsv"), "# header\na.jpg\t1,2,3\n");
  EXPECT_THROW(LoadFaceLabels(Path("bad.tsv")), Error);
  test::WriteFile(Path("bad.tsv"), "a.jpg\t1,2,3,0\n");
  EXPECT_THROW(LoadFaceLabels(Path("bad.tsv")), Error);
  EXPECT_THROW(LoadFaceLabels(Path("missing.tsv")), Error);
  test::WriteFile(Path("good.tsv"), "a.jpg\t1,2,3,4 5,6,7,8\n");
  const auto good = LoadFaceLabels(Path("good.tsv"));
  ASSERT_EQ(good.at("a.jpg").size(), 2u);
  EXPECT_EQ(good.at("a.jpg")[1], cv::Rect(5, 6, 7, 8));
}

}  // namespace
}  // namespace handar
