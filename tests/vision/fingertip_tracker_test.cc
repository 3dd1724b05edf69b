// Fingertip tracking (eq. 5 of 004 with gating, births and deaths) on a synthetic
// sequence with known fingers, and the One Euro filter that smooths the tracks.
#include "vision/fingertip_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "core/paths.h"
#include "synth/silhouette.h"
#include "vision/hand_features.h"
#include "vision/one_euro.h"

namespace handar {
namespace {

// --- One Euro filter -------------------------------------------------------------

TEST(OneEuroFilter, ConstantInputStaysConstant) {
  OneEuroFilter filter{OneEuroParams{}};
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(filter.Filter(42.5, i / 30.0), 42.5) << i;
}

TEST(OneEuroFilter, FirstStepsByHand) {
  // min_cutoff 1 Hz, beta 0.1, derivative cut-off 1 Hz; samples (t, x): (0, 0), (0.1, 10),
  // (0.2, 10). alpha(fc, dt) = 1 / (1 + tau / dt), tau = 1 / (2 pi fc).
  OneEuroFilter filter{OneEuroParams{1.0, 0.1, 1.0}};
  EXPECT_DOUBLE_EQ(filter.Filter(0, 0.0), 0.0);  // the first sample passes through
  // dx = 100/s; alpha_d = 1 / (1 + 0.159155 / 0.1) = 0.385870 -> dx_hat = 38.5870;
  // fc = 1 + 0.1 * 38.5870 = 4.85870 Hz -> alpha = 0.753258 -> x = 7.53258.
  EXPECT_NEAR(filter.Filter(10, 0.1), 7.5325751811, 1e-8);
  // dx = (10 - 7.53258) / 0.1 = 24.674; dx_hat = 38.5870 + 0.385870 * (24.674 - 38.5870)
  // = 33.2185; fc = 4.32185 Hz -> alpha = 0.730857 -> x = 7.53258 + 0.730857 * 2.46742.
  EXPECT_NEAR(filter.Filter(10, 0.2), 9.3359097510, 1e-8);
}

TEST(OneEuroFilter, WithoutSpeedTermItIsAFirstOrderLowPass) {
  // beta 0: a fixed exponential smoother with alpha = 1 / (1 + tau / dt).
  const double fc = 1.5, dt = 1 / 30.0;
  const double alpha = 1 / (1 + 1 / (2 * M_PI * fc) / dt);
  OneEuroFilter filter{OneEuroParams{fc, 0.0, 1.0}};
  filter.Filter(0, 0);
  double expected = 0;
  for (int i = 1; i < 20; ++i) {
    expected += alpha * (1 - expected);
    EXPECT_NEAR(filter.Filter(1, i * dt), expected, 1e-12) << i;
  }
}

TEST(OneEuroFilter, StepIsFollowedWithLag) {
  OneEuroFilter filter{OneEuroParams{}};
  double t = 0;
  for (int i = 0; i < 30; ++i, t += 1 / 30.0) filter.Filter(0, t);
  double previous = 0;
  int frames_to_90 = -1;
  for (int i = 0; i < 60; ++i, t += 1 / 30.0) {
    const double y = filter.Filter(100, t);
    EXPECT_GT(y, previous) << "not rising at frame " << i;
    EXPECT_LT(y, 100) << "no lag at frame " << i;
    if (i == 0) {
      EXPECT_LT(y, 90) << "the step passed almost unfiltered";
    }
    if (frames_to_90 < 0 && y >= 90) frames_to_90 = i;
    previous = y;
  }
  // The speed term opens the cut-off: 90 % within a few frames (a 1.5 Hz low pass
  // alone would take ~8), and the output settles at the step.
  EXPECT_GE(frames_to_90, 1);
  EXPECT_LE(frames_to_90, 6);
  EXPECT_GT(previous, 99.9);
}

TEST(OneEuroFilter, JitterOnAStaticValueIsReduced) {
  OneEuroFilter filter{OneEuroParams{}};
  cv::RNG rng(3);
  double in_sum = 0, in_sq = 0, out_sum = 0, out_sq = 0;
  const int n = 3000, warmup = 30;
  for (int i = 0; i < n; ++i) {
    const double x = 200 + rng.gaussian(1.0);
    const double y = filter.Filter(x, i / 30.0);
    if (i < warmup) continue;
    in_sum += x, in_sq += x * x, out_sum += y, out_sq += y * y;
  }
  const int m = n - warmup;
  const double in_var = in_sq / m - (in_sum / m) * (in_sum / m);
  const double out_var = out_sq / m - (out_sum / m) * (out_sum / m);
  // A 1.5 Hz low pass at 30 fps (alpha 0.24) keeps alpha / (2 - alpha) = 14 % of
  // white-noise variance; the speed term adds a little.
  EXPECT_LT(out_var / in_var, 0.25);
  EXPECT_GT(out_var / in_var, 0.05);
  EXPECT_NEAR(out_sum / m, 200, 0.1);
}

TEST(OneEuroFilter, RepeatedTimestampReturnsTheLastValueAndResetRestarts) {
  OneEuroFilter filter{OneEuroParams{}};
  filter.Filter(0, 0);
  const double y = filter.Filter(10, 0.1);
  EXPECT_DOUBLE_EQ(filter.Filter(50, 0.1), y);
  EXPECT_DOUBLE_EQ(filter.Filter(50, 0.05), y);
  filter.Reset();
  EXPECT_DOUBLE_EQ(filter.Filter(-7, 0.2), -7);
}

// --- Tracking a synthetic sequence -----------------------------------------------

constexpr int kFrames = 200;
constexpr double kFps = 30;
constexpr double kMatchPx = 6;

// The hand at frame i: a smooth Lissajous path, rotation within ±40 deg, and fingers
// folding and unfolding (deaths and births).
SilhouetteSpec SequenceSpec(int i) {
  const double t = i / kFps;
  SilhouetteSpec spec;
  spec.size = {640, 480};
  spec.palm_radius = 50;
  spec.palm_center = {320 + 60 * std::sin(2 * M_PI * t / 4), 270 + 20 * std::sin(2 * M_PI * t / 3)};
  spec.rotation_deg = 40 * std::sin(2 * M_PI * t / 5);
  spec.side = HandSide::kRight;
  auto folded = [&](int from, int to) { return i >= from && i < to; };
  spec.extended = {!folded(150, 175), !folded(100, 125), true, !folded(40, 70),
                   !(folded(20, 32) || folded(160, 190))};
  return spec;
}

const cv::Mat& Background() {
  // The sky of home.jpg: no skin-coloured pixels (see fingertips_test.cc).
  static const cv::Mat background = [] {
    const cv::Mat photo = cv::imread(DataPath("assets/backgrounds/home.jpg"));
    return photo.empty() ? photo : cv::Mat(photo(cv::Rect(0, 0, 256, 160)).clone());
  }();
  return background;
}

TEST(FingertipTracker, NoIdSwapsOnAMovingRotatingHand) {
  ASSERT_FALSE(Background().empty());
  HandFeatureExtractor extractor{HandFeatureParams{}};
  const FingertipTrackerParams params;
  HandTracker tracker{params};

  std::map<int, int> finger_of_id;        // track id -> truth finger it was seen on
  std::array<int, 5> last_id, last_seen;  // per truth finger, in the current visible run
  last_id.fill(-1);
  last_seen.fill(-1000);
  int truth_tips = 0, matched_tips = 0, id_changes = 0;
  std::ostringstream log;

  for (int i = 0; i < kFrames; ++i) {
    const double t = i / kFps;
    const SilhouetteSpec spec = SequenceSpec(i);
    cv::Mat mask;
    const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
    const cv::Mat frame = PaintSkin(mask, Background(), cv::Scalar(105, 140, 196), 2.0, i);
    std::vector<Hand> hands;
    extractor.Process(frame, &hands);
    ASSERT_EQ(hands.size(), 1u) << "frame " << i;
    // The tracker filters positions in place; map the raw detections to the truth.
    std::vector<cv::Point2f> raw;
    for (const Fingertip& tip : hands[0].fingertips) raw.push_back(tip.position);
    tracker.Process(t, &hands);
    ASSERT_EQ(hands.size(), 1u);
    const std::vector<Fingertip>& tips = hands[0].fingertips;
    ASSERT_EQ(tips.size(), std::min<size_t>(raw.size(), FingertipTracker::kMaxTips));

    std::set<int> ids;
    for (const Fingertip& tip : tips) {
      EXPECT_GE(tip.id, 0) << "frame " << i;
      EXPECT_TRUE(ids.insert(tip.id).second) << "id " << tip.id << " twice in frame " << i;
    }
    truth_tips += static_cast<int>(truth.fingertips.size());
    for (size_t f = 0; f < truth.fingertips.size(); ++f) {
      const int finger = static_cast<int>(truth.fingers[f]);
      int best = -1;
      double best_distance = kMatchPx;
      for (size_t k = 0; k < tips.size(); ++k) {
        const double d = cv::norm(cv::Point2d(raw[k]) - truth.fingertips[f]);
        if (d < best_distance) best = static_cast<int>(k), best_distance = d;
      }
      if (best < 0) continue;
      ++matched_tips;
      const int id = tips[best].id;
      // An id belongs to one finger for its whole life.
      const auto [it, inserted] = finger_of_id.emplace(id, finger);
      EXPECT_EQ(it->second, finger) << "id " << id << " moved from " << kFingerNames[it->second]
                                    << " to " << kFingerNames[finger] << " at frame " << i;
      // While a finger stays visible (a miss shorter than the track's survival does not
      // interrupt it) it keeps its id.
      const bool continuous = last_seen[finger] >= i - 1 - params.max_missed_frames;
      if (continuous && last_id[finger] != id) {
        ++id_changes;
        log << kFingerNames[finger] << " id " << last_id[finger] << " -> " << id << " at frame "
            << i << "\n";
      }
      last_id[finger] = id;
      last_seen[finger] = i;
    }
    // A folded finger ends its visible run.
    for (int f = 0; f < 5; ++f)
      if (!spec.extended[f]) last_seen[f] = -1000;
  }
  EXPECT_EQ(id_changes, 0) << log.str();
  // Most tips were found, so the check above was not vacuous; and fingers that fold and
  // come back got new ids (births), so more ids than fingers exist.
  EXPECT_GT(matched_tips, 0.9 * truth_tips) << matched_tips << " of " << truth_tips;
  EXPECT_GT(finger_of_id.size(), 5u);
}

Hand HandWithTips(cv::Point2f palm, const std::vector<cv::Point2f>& tips) {
  Hand hand;
  hand.palm_center = palm;
  hand.palm_radius = 40;
  hand.wrist_direction = {0, 1};
  for (const cv::Point2f& p : tips) {
    Fingertip tip;
    tip.position = p;
    hand.fingertips.push_back(tip);
  }
  return hand;
}

TEST(FingertipTracker, IdsFollowTipsRelativeToThePalm) {
  // The hand moves 30 px per frame (more than the tips are apart): displacements are
  // taken relative to the palm, so ids follow their fingers, whatever the input order.
  FingertipTracker tracker{FingertipTrackerParams{}};
  const std::vector<cv::Point2f> offsets = {{-60, -80}, {-20, -110}, {20, -115}, {60, -90}};
  std::vector<int> first_ids;
  for (int i = 0; i < 10; ++i) {
    const cv::Point2f palm(100 + 30.0f * i, 200);
    std::vector<cv::Point2f> tips;
    for (const cv::Point2f& o : offsets) tips.push_back(palm + o);
    if (i % 2) std::reverse(tips.begin(), tips.end());
    Hand hand = HandWithTips(palm, tips);
    tracker.Process(i / 30.0, &hand);
    ASSERT_EQ(hand.fingertips.size(), 4u);
    std::vector<int> ids(4);
    for (int k = 0; k < 4; ++k) ids[i % 2 ? 3 - k : k] = hand.fingertips[k].id;
    if (i == 0) first_ids = ids;
    EXPECT_EQ(ids, first_ids) << "frame " << i;
  }
  EXPECT_EQ(std::set<int>(first_ids.begin(), first_ids.end()).size(), 4u);
}

TEST(FingertipTracker, BirthsDeathsAndTheDisplacementBound) {
  FingertipTrackerParams params;
  params.max_missed_frames = 2;
  FingertipTracker tracker{params};
  const cv::Point2f palm(300, 300);
  const cv::Point2f a = palm + cv::Point2f(-30, -100), b = palm + cv::Point2f(30, -100);
  Hand hand = HandWithTips(palm, {a, b});
  tracker.Process(0.0, &hand);
  const int id_a = hand.fingertips[0].id, id_b = hand.fingertips[1].id;
  EXPECT_NE(id_a, id_b);
  // b unseen for two frames survives; seen again it keeps its id.
  for (int i = 1; i <= 2; ++i) {
    hand = HandWithTips(palm, {a});
    tracker.Process(i / 30.0, &hand);
    EXPECT_EQ(hand.fingertips[0].id, id_a);
  }
  hand = HandWithTips(palm, {a, b});
  tracker.Process(3 / 30.0, &hand);
  EXPECT_EQ(hand.fingertips[1].id, id_b);
  // Unseen for three frames it dies: coming back it is a birth with a new id.
  for (int i = 4; i <= 6; ++i) {
    hand = HandWithTips(palm, {a});
    tracker.Process(i / 30.0, &hand);
  }
  hand = HandWithTips(palm, {a, b});
  tracker.Process(7 / 30.0, &hand);
  EXPECT_EQ(hand.fingertips[0].id, id_a);
  const int reborn = hand.fingertips[1].id;
  EXPECT_NE(reborn, id_b);
  EXPECT_NE(reborn, id_a);
  // A jump beyond max_displacement (0.9 palm radii = 36 px) relative to the palm is not
  // the same tip: the old track misses, the tip is born again.
  hand = HandWithTips(palm, {a, b + cv::Point2f(0, 50)});
  tracker.Process(8 / 30.0, &hand);
  EXPECT_EQ(hand.fingertips[0].id, id_a);
  EXPECT_NE(hand.fingertips[1].id, reborn);
}

TEST(FingertipTracker, OutputPositionsAreFiltered) {
  FingertipTracker tracker{FingertipTrackerParams{}};
  const cv::Point2f palm(300, 300);
  Hand hand = HandWithTips(palm, {{300, 200}});
  tracker.Process(0.0, &hand);
  EXPECT_EQ(hand.fingertips[0].position, cv::Point2f(300, 200));
  hand = HandWithTips(palm, {{304, 200}});  // 4 px of jitter
  tracker.Process(1 / 30.0, &hand);
  EXPECT_GT(hand.fingertips[0].position.x, 300.0f);
  EXPECT_LT(hand.fingertips[0].position.x, 302.0f);
  EXPECT_FLOAT_EQ(hand.fingertips[0].position.y, 200.0f);
}

TEST(HandTracker, TwoHandsKeepTheirOwnIds) {
  HandTracker tracker{FingertipTrackerParams{}};
  std::vector<int> left_ids, right_ids;
  for (int i = 0; i < 20; ++i) {
    Hand left = HandWithTips({150.0f + i, 300}, {{120.0f + i, 200}, {170.0f + i, 190}});
    Hand right = HandWithTips({450.0f - i, 300}, {{430.0f - i, 200}, {480.0f - i, 190}});
    left.side = HandSide::kLeft;
    right.side = HandSide::kRight;
    // Hands come largest first: their order in the list may change from frame to frame.
    std::vector<Hand> hands =
        i % 3 ? std::vector<Hand>{left, right} : std::vector<Hand>{right, left};
    tracker.Process(i / 30.0, &hands);
    ASSERT_EQ(hands.size(), 2u);
    const Hand& l = hands[0].side == HandSide::kLeft ? hands[0] : hands[1];
    const Hand& r = hands[0].side == HandSide::kLeft ? hands[1] : hands[0];
    const std::vector<int> lid = {l.fingertips[0].id, l.fingertips[1].id};
    const std::vector<int> rid = {r.fingertips[0].id, r.fingertips[1].id};
    if (i == 0) left_ids = lid, right_ids = rid;
    EXPECT_EQ(lid, left_ids) << "frame " << i;
    EXPECT_EQ(rid, right_ids) << "frame " << i;
  }
}

}  // namespace
}  // namespace handar
