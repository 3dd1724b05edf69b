// The Kurz 4.2 baseline on hand-made frames with known answers, and the touch detector on
// simulated sequences whose ground truth is exact: one event per touch, at the print,
// soon after release; nothing for hovering, for prints older than the sequence or for the
// sticker; a new touch where an old print is; cold fingertips; two fingers at once; and
// a small version of the Table 1 protocol with the targets of the issue.
#include "thermal/touch_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "bench/thermal_eval.h"
#include "io/thermal_sequence.h"
#include "synth/thermal_protocol.h"
#include "synth/thermal_scene.h"
#include "thermal/kurz_detector.h"

namespace handar {
namespace {

// A 160x120 frame: surface at 25, an optional hand (a wide bar from the bottom edge at
// 33) and prints as discs of the given radius and temperature.
cv::Mat Frame(bool hand, const std::vector<std::tuple<cv::Point, int, double>>& prints) {
  cv::Mat c(120, 160, CV_32F, cv::Scalar(25));
  if (hand) cv::rectangle(c, {60, 85}, {100, 119}, cv::Scalar(33), cv::FILLED);
  for (const auto& [at, radius, celsius] : prints)
    cv::circle(c, at, radius, cv::Scalar(celsius), cv::FILLED);
  cv::Mat ck;
  c.convertTo(ck, CV_16UC1, 100, 27315);
  return ck;
}

TEST(KurzDetector, FindsTheOneRoundPrintOfFingerprintSize) {
  KurzDetector kurz({}, 2.0);  // 4 mm^2 per px: 0.32-1.54 cm^2 = 8-38.5 px
  std::vector<ThermalBlob> blobs;
  kurz.Detect(Frame(true, {{{50, 40}, 3, 27}}), &blobs);  // area ~29 px
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].center.x, 50, 0.5);
  EXPECT_NEAR(blobs[0].center.y, 40, 0.5);
  EXPECT_GT(blobs[0].contrast_c, 1.5);
}

TEST(KurzDetector, AppliesAreaBorderAndSingleBlobRules) {
  KurzDetector kurz({}, 2.0);
  std::vector<ThermalBlob> blobs;
  kurz.Detect(Frame(true, {{{50, 40}, 6, 27}}), &blobs);  // 113 px: too large
  EXPECT_TRUE(blobs.empty());
  kurz.Detect(Frame(true, {{{50, 40}, 1, 27}}), &blobs);  // 5 px: too small
  EXPECT_TRUE(blobs.empty());
  kurz.Detect(Frame(true, {{{7, 40}, 3, 27}}), &blobs);  // centre 7 px from the border
  EXPECT_TRUE(blobs.empty());
  kurz.Detect(Frame(true, {{{50, 40}, 3, 27}, {{110, 40}, 3, 27}}), &blobs);  // two
  EXPECT_TRUE(blobs.empty());
  KurzDetectorParams many;
  many.single_blob = false;
  KurzDetector multi(many, 2.0);
  multi.Detect(Frame(true, {{{50, 40}, 3, 27}, {{110, 40}, 3, 27}}), &blobs);
  EXPECT_EQ(blobs.size(), 2u);
  // The same print is too small in area when the surface is seen from closer up.
  KurzDetector near(KurzDetectorParams{}, 0.8);
  near.Detect(Frame(true, {{{50, 40}, 3, 27}}), &blobs);
  EXPECT_TRUE(blobs.empty());
}

struct SimRun {
  std::vector<TouchEvent> events;
  std::vector<TouchTruth> truth;
  double fps = 96;
};

SimRun Simulate(const ThermalSceneSpec& spec, const TouchDetectorParams& params = {}) {
  ThermalSceneSimulator sim(spec);
  TouchDetector detector(params, spec.mm_per_px);
  SimRun run{{}, sim.touches(), spec.fps};
  std::vector<TouchEvent> events;
  cv::Mat f;
  double t;
  for (int64_t i = 0; sim.Next(&f, &t); ++i) {
    detector.Process(f, t, i, &events);
    run.events.insert(run.events.end(), events.begin(), events.end());
  }
  return run;
}

ThermalSceneSpec Protocol(int user, const std::string& material, ProtocolAction action,
                          uint64_t seed) {
  ThermalSceneSpec spec = ProtocolSequence(SimulatedUsers()[user - 1], material, action, seed);
  spec.frames = 300;
  return spec;
}

void ExpectOneTouchAtTruth(const SimRun& run) {
  ASSERT_EQ(run.truth.size(), 1u);
  ASSERT_EQ(run.events.size(), 1u);
  const TouchEvent& e = run.events[0];
  EXPECT_LE(std::hypot(e.px.x - run.truth[0].px.x, e.px.y - run.truth[0].px.y), 1.5);
  EXPECT_GE(e.t, run.truth[0].release);
  EXPECT_LE(e.t - run.truth[0].release, 0.2);
}

TEST(TouchDetector, OneEventPerTouchAtThePrintSoonAfterRelease) {
  ThermalSceneSpec spec = Protocol(1, "paper", ProtocolAction::kTouch, 11);
  spec.prior_prints.clear();
  ExpectOneTouchAtTruth(Simulate(spec));
}

TEST(TouchDetector, HoveringIsNoTouch) {
  for (const char* material : {"paper", "foam", "cardboard"}) {
    ThermalSceneSpec spec = Protocol(1, material, ProtocolAction::kNoTouch, 12);
    spec.hand.hover_height_mm = 8;
    spec.hand.dwell_s = 1.0;
    spec.prior_prints.clear();
    EXPECT_TRUE(Simulate(spec).events.empty()) << material;
  }
}

int KurzFramesWithBlob(const ThermalSceneSpec& spec) {
  ThermalSceneSimulator sim(spec);
  KurzDetector kurz({}, spec.mm_per_px);
  std::vector<ThermalBlob> blobs;
  cv::Mat f;
  double t;
  int frames = 0;
  while (sim.Next(&f, &t)) {
    kurz.Detect(f, &blobs);
    frames += !blobs.empty();
  }
  return frames;
}

TEST(TouchDetector, PrintsFromBeforeTheStartAreNotTouches) {
  ThermalSceneSpec spec = Protocol(1, "paper", ProtocolAction::kNoTouch, 13);
  spec.prior_prints = {{spec.hand.target_mm, 3.0, 0.8, 33.5, 5.5},
                       {spec.hand.target_mm + cv::Point2d(-60, 30), 8.0, 0.8, 33.5, 5.5}};
  spec.distractor.kind = DistractorKind::kNone;
  const SimRun run = Simulate(spec);
  EXPECT_TRUE(run.events.empty()) << run.events.size() << " event(s)";
  EXPECT_GT(KurzFramesWithBlob(spec), 0);  // the plain baseline reports them
}

// Paper 5.2.1: on glass outdoors the numbering sticker shows warmer than the glass,
// which reflects the cold sky.
TEST(TouchDetector, TheStickerOnGlassOutdoorsIsNoTouch) {
  ThermalSceneSpec spec = Protocol(5, "glass", ProtocolAction::kNoTouch, 19);
  spec.prior_prints.clear();
  const SimRun run = Simulate(spec);
  EXPECT_TRUE(run.events.empty()) << run.events.size() << " event(s)";
  EXPECT_GT(KurzFramesWithBlob(spec), 0);
}

TEST(TouchDetector, NewTouchWhereAnOldPrintIs) {
  ThermalSceneSpec spec = Protocol(2, "pvc", ProtocolAction::kTouch, 14);
  spec.prior_prints = {
      {spec.hand.target_mm + cv::Point2d(1, -1), 4.0, 0.8, spec.hand.finger_c, 5.0}};
  ExpectOneTouchAtTruth(Simulate(spec));
}

TEST(TouchDetector, ColdFingertipLeavesAColdPrint) {
  ThermalSceneSpec spec = Protocol(4, "cardboard", ProtocolAction::kTouch, 15);
  spec.prior_prints.clear();
  const SimRun run = Simulate(spec);
  ExpectOneTouchAtTruth(run);
  if (!run.events.empty()) {
    EXPECT_LT(run.events[0].contrast_c, 0);
  }
  TouchDetectorParams warm_only;
  warm_only.cold_prints = false;
  EXPECT_TRUE(Simulate(spec, warm_only).events.empty());
}

TEST(TouchDetector, TwoFingersAtOnceAreTwoTouches) {
  ThermalSceneSpec spec = Protocol(1, "laminate", ProtocolAction::kTouch, 16);
  spec.prior_prints.clear();
  spec.hand.extra_fingers_mm = {
      {32 * std::cos(spec.hand.approach_angle), -32 * std::sin(spec.hand.approach_angle)}};
  const SimRun run = Simulate(spec);
  ASSERT_EQ(run.truth.size(), 2u);
  ASSERT_EQ(run.events.size(), 2u);
  for (const TouchTruth& truth : run.truth) {
    double nearest = 1e9;
    for (const TouchEvent& e : run.events)
      nearest = std::min(nearest, std::hypot(e.px.x - truth.px.x, e.px.y - truth.px.y));
    EXPECT_LE(nearest, 1.5);
  }
}

TEST(TouchDetector, SteelConductsThePrintAwayAsThePaperReports) {
  ThermalSceneSpec spec = Protocol(1, "steel", ProtocolAction::kTouch, 17);
  spec.prior_prints.clear();
  EXPECT_TRUE(Simulate(spec).events.empty());
}

TEST(TouchDetector, LowFrameRateStillFindsTheTouch) {
  ThermalSceneSpec spec = Protocol(1, "paper", ProtocolAction::kTouch, 18);
  spec.prior_prints.clear();
  spec.fps = 9;  // the Lepton's rate
  spec.frames = 36;
  const SimRun run = Simulate(spec);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_LE(
      std::hypot(run.events[0].px.x - run.truth[0].px.x, run.events[0].px.y - run.truth[0].px.y),
      1.5);
}

// Table 1 in small: four users (indoor and outdoor, one with cold fingers) on three
// materials; the targets for our detector, and the baseline's false positives
// from earlier prints for comparison.
TEST(ThermalProtocol, SmallTableMeetsTheTargets) {
  ThermalEvalOptions options;
  options.materials = {"paper", "pvc", "glass"};
  options.users = {1, 3, 4, 5};
  options.frames = 300;
  const std::vector<MaterialResult> results = EvaluateThermalProtocol(options);
  TouchTally ours, kurz;
  for (const MaterialResult& r : results) ours.Add(r.ours), kurz.Add(r.kurz);
  SCOPED_TRACE(FormatThermalTable(results));
  EXPECT_EQ(ours.touch_sequences, 12);
  EXPECT_GE(ours.TruePositiveRate(), 95.0);
  EXPECT_LE(ours.FalseWithTouchRate(), 2.0);
  EXPECT_LE(ours.FalseWithoutTouchRate(), 3.0);
  EXPECT_LE(ours.MeanError(), 1.5);
  EXPECT_LE(ours.MedianDelay(), 0.150);
  EXPECT_EQ(ours.repeats, 0);  // one event per physical touch
  EXPECT_GT(kurz.FalseWithoutTouchRate(), ours.FalseWithoutTouchRate());
}

}  // namespace
}  // namespace handar
