// The per-frame stages allocate nothing once warmed up (per-frame paths allocation-free in
// the steady state). This executable replaces the allocation functions with counting
// ones (tests/alloc/counting_allocator.h: operator new, cv::Mat buffers and OpenCV's
// internal storage all count); each test runs a stage over a cycle of synthetic frames
// twice to warm its buffers up, then counts the allocations of two more cycles.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "alloc/counting_allocator.h"
#include "core/paths.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/hand_template.h"
#include "gesture/template_store.h"
#include "synth/silhouette.h"
#include "synth/thermal_protocol.h"
#include "synth/thermal_scene.h"
#include "thermal/touch_detector.h"
#include "vision/fingertip_tracker.h"
#include "vision/hand_features.h"
#include "vision/hand_model.h"
#include "vision/hand_pose.h"

namespace handar {
namespace {

constexpr int kWarmupCycles = 2;
constexpr int kCountedCycles = 2;

// Stages that still allocate per frame: the allocations of the counted cycles as measured
// (README "Hardening"), with a quarter of headroom for OpenCV's thread pool, and where they
// most likely come from (not yet traced call by call). A stage that allocates more fails; lower a budget when its stage is fixed
// (the goal is 0 everywhere).
struct Budget {
  int64_t allocations;
  const char* source;
};
// cv::findContours (contour storage and the returned vectors, every call),
// cv::distanceTransform's internal buffers, per-hand region copies.
constexpr Budget kHandExtractor = {570, "findContours, distanceTransform"};
constexpr Budget kHandFeatures = {600, "the extractor's, plus fingertip candidate vectors"};
constexpr Budget kHandFeaturesSmall = {630, "as above, plus the upsampled frame's resize"};
constexpr Budget kAdaptiveChain = {800, "as above, plus the adaptive model's core mask"};
// A hand that comes and goes (half of the frames) gets a new FingertipTracker each time.
constexpr Budget kHandTracker = {30, "tracked hands born and ended"};
// cv::solvePnPGeneric (IPPE) allocates its matrices on every call; the named tips that
// fit poorly are tried in the other orderings too, so more solves per frame than before.
constexpr Budget kHandPose = {16460, "cv::solvePnPGeneric"};
// warpAffine, GaussianBlur and the outline's fillPoly in HandNormalizer.
constexpr Budget kGesture = {1390, "HandNormalizer's OpenCV calls"};
// connected components and per-region vectors.
constexpr Budget kTouch = {3885, "region labelling"};

void ExpectWithin(int64_t allocations, const Budget& budget) {
  EXPECT_LE(allocations, budget.allocations)
      << "more allocations than measured (" << budget.source << ")";
  std::printf("  %lld allocations in %d counted cycles (budget %lld: %s)\n",
              static_cast<long long>(allocations), kCountedCycles,
              static_cast<long long>(budget.allocations), budget.source);
}

// Runs `frame(i)` for i over `frames` frames, kWarmupCycles times uncounted and then
// kCountedCycles times counted; returns the allocations counted.
int64_t CountSteadyState(int frames, const std::function<void(int)>& frame) {
  for (int c = 0; c < kWarmupCycles; ++c)
    for (int i = 0; i < frames; ++i) frame(c * frames + i);
  alloc_test::CountingScope counting;
  for (int c = kWarmupCycles; c < kWarmupCycles + kCountedCycles; ++c)
    for (int i = 0; i < frames; ++i) frame(c * frames + i);
  return counting.allocations();
}

// A right hand moving and turning over a grey background, some fingers folding: eight
// 640x480 frames, one hand each (a second, left hand in half of them).
std::vector<cv::Mat> HandFrames() {
  std::vector<cv::Mat> frames;
  const cv::Mat background(480, 640, CV_8UC3, cv::Scalar(120, 128, 124));
  for (int i = 0; i < 8; ++i) {
    cv::Mat mask;
    SilhouetteSpec right;
    right.palm_center = {380.0 + 6 * i, 300.0 - 4 * i};
    right.palm_radius = 48 + i;
    right.rotation_deg = -12 + 3 * i;
    right.extended = {true, true, i % 3 != 0, true, i % 2 == 0};
    DrawHandSilhouette(right, &mask);
    if (i % 2 == 0) {
      SilhouetteSpec left = right;
      left.side = HandSide::kLeft;
      left.palm_center = {140.0 + 3 * i, 320};
      left.rotation_deg = 10 - 2 * i;
      left.extended = {true, true, true, true, true};
      DrawHandSilhouette(left, &mask);
    }
    frames.push_back(PaintSkin(mask, background, cv::Scalar(105, 140, 196), 2.0, 40 + i));
  }
  return frames;
}

class SteadyStateAllocations : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!alloc_test::CountingAvailable())
      GTEST_SKIP() << "sanitizer build: malloc is the sanitizer's";
  }
};

const std::vector<cv::Mat>& Frames() {
  static const std::vector<cv::Mat> frames = HandFrames();
  return frames;
}

TEST_F(SteadyStateAllocations, SkinSegmenter) {
  SkinParams params;
  SkinSegmenter segmenter(params);
  cv::Mat mask;
  EXPECT_EQ(CountSteadyState(8, [&](int i) { segmenter.Process(Frames()[i % 8], &mask); }), 0);
}

TEST_F(SteadyStateAllocations, AdaptiveSkinSegmenterInTheChain) {
  HandFeatureParams params;
  params.skin.adaptive = true;
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  ExpectWithin(CountSteadyState(8, [&](int i) { extractor.Process(Frames()[i % 8], &hands); }),
               kAdaptiveChain);
}

TEST_F(SteadyStateAllocations, HandExtractor) {
  SkinSegmenter segmenter(SkinParams{});
  std::vector<cv::Mat> masks(8);
  for (int i = 0; i < 8; ++i) segmenter.Process(Frames()[i], &masks[i]);
  HandExtractor extractor(HandExtractorParams{});
  std::vector<Hand> hands;
  ExpectWithin(CountSteadyState(8, [&](int i) { extractor.Process(masks[i % 8], &hands); }),
               kHandExtractor);
}

TEST_F(SteadyStateAllocations, HandFeatures) {
  HandFeatureExtractor extractor(HandFeatureParams{});
  std::vector<Hand> hands;
  ExpectWithin(CountSteadyState(8, [&](int i) { extractor.Process(Frames()[i % 8], &hands); }),
               kHandFeatures);
}

TEST_F(SteadyStateAllocations, HandFeaturesOnASmallImage) {
  // 160x120 is upsampled to the working resolution first.
  std::vector<cv::Mat> small(8);
  for (int i = 0; i < 8; ++i) cv::resize(Frames()[i], small[i], {160, 120}, 0, 0, cv::INTER_AREA);
  HandFeatureExtractor extractor(HandFeatureParams{});
  std::vector<Hand> hands;
  ExpectWithin(CountSteadyState(8, [&](int i) { extractor.Process(small[i % 8], &hands); }),
               kHandFeaturesSmall);
}

TEST_F(SteadyStateAllocations, HandTracker) {
  HandFeatureExtractor extractor(HandFeatureParams{});
  std::vector<std::vector<Hand>> detected(8);
  for (int i = 0; i < 8; ++i) extractor.Process(Frames()[i], &detected[i]);
  HandTracker tracker(FingertipTrackerParams{});
  std::vector<Hand> hands;
  ExpectWithin(CountSteadyState(8,
                                [&](int i) {
                                  hands = detected[i % 8];  // copy-assign into kept capacity
                                  tracker.Process(i / 30.0, &hands);
                                }),
               kHandTracker);
}

TEST_F(SteadyStateAllocations, HandPose) {
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  camera.image_size = {640, 480};
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  HandFeatureExtractor extractor(HandFeatureParams{});
  std::vector<PoseObservation> observations;
  std::vector<Hand> hands;
  for (const cv::Mat& frame : Frames()) {
    extractor.Process(frame, &hands);
    for (const Hand& hand : hands)
      if (hand.side == HandSide::kLeft)
        observations.push_back(ObservationFromHand(hand, HandSide::kLeft, true));
  }
  ASSERT_FALSE(observations.empty());
  const int n = static_cast<int>(observations.size());
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  HandPose pose;
  ExpectWithin(
      CountSteadyState(n, [&](int i) { estimator.Process(i / 30.0, observations[i % n], &pose); }),
      kHandPose);
}

TEST_F(SteadyStateAllocations, GestureClassifier) {
  const TemplateStore store = TemplateStore::Load(DataPath("templates"));
  HandNormalizer normalizer(store.params());
  GestureClassifier classifier(GestureClassifierParams{}, store);
  HandFeatureExtractor extractor(HandFeatureParams{});
  std::vector<std::vector<Hand>> detected(8);
  for (int i = 0; i < 8; ++i) extractor.Process(Frames()[i], &detected[i]);
  cv::Mat normalized;
  GestureScores scores;
  ExpectWithin(CountSteadyState(8,
                                [&](int i) {
                                  const Hand* hand = GestureHand(detected[i % 8]);
                                  ASSERT_NE(hand, nullptr);
                                  normalizer.Process(*hand, Frames()[i % 8], &normalized);
                                  classifier.Classify(normalized,
                                                      static_cast<int>(hand->fingertips.size()),
                                                      &scores);
                                }),
               kGesture);
}

TEST_F(SteadyStateAllocations, TouchDetector) {
  ThermalSceneSpec spec =
      ProtocolSequence(SimulatedUsers()[0], "paper", ProtocolAction::kTouch, 21);
  spec.frames = 120;
  ThermalSceneSimulator sim(spec);
  std::vector<cv::Mat> frames;
  cv::Mat f;
  double t;
  while (sim.Next(&f, &t)) frames.push_back(f.clone());
  const int n = static_cast<int>(frames.size());
  TouchDetector detector(TouchDetectorParams{}, spec.mm_per_px);
  std::vector<TouchEvent> events;
  events.reserve(8);
  ExpectWithin(CountSteadyState(n,
                                [&](int i) {
                                  events.clear();
                                  detector.Process(frames[i % n], i / spec.fps, i, &events);
                                }),
               kTouch);
}

}  // namespace
}  // namespace handar
