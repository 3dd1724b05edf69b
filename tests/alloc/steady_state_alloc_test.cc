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
#include "app/ar_session.h"
#include "app/events.h"
#include "core/paths.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/hand_template.h"
#include "gesture/template_store.h"
#include "synth/scene_generator.h"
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

// Every stage is held to exactly 0 allocations in the counted cycles. Run the test with
// HANDAR_ALLOC_TRACE=1 for the call stack of every counted allocation.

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
// 640x480 frames, one hand each (a second, left hand in half of them), in `skin`.
std::vector<cv::Mat> HandFrames(const cv::Scalar& skin = cv::Scalar(105, 140, 196)) {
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
    frames.push_back(PaintSkin(mask, background, skin, 2.0, 40 + i));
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

// The chain without the face search and the edge cut: OpenCV's cascade allocates on the
// frames it runs (every single image, every faces.every_frames-th frame of a sequence),
// and OpenCV's Canny on the frames the edge cut runs (a region over skin.edge_cut_area of
// the frame, or in a sequence one that holds a known hand's palm and grew: most frames of
// a moving hand; docs/vision.md). No hand in these frames is that large.
HandFeatureParams WithoutFaceSearch() {
  HandFeatureParams params;
  params.faces.enabled = false;
  params.skin.edge_memory_frames = 0;
  return params;
}

TEST_F(SteadyStateAllocations, SkinSegmenter) {
  SkinParams params;
  SkinSegmenter segmenter(params);
  cv::Mat mask;
  EXPECT_EQ(CountSteadyState(8, [&](int i) { segmenter.Process(Frames()[i % 8], &mask); }), 0);
}

TEST_F(SteadyStateAllocations, AdaptiveSkinSegmenterInTheChain) {
  HandFeatureParams params = WithoutFaceSearch();
  params.skin.adaptive = true;
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  EXPECT_EQ(CountSteadyState(8, [&](int i) { extractor.Process(Frames()[i % 8], &hands); }), 0);
}

TEST_F(SteadyStateAllocations, HandExtractor) {
  SkinSegmenter segmenter(SkinParams{});
  std::vector<cv::Mat> masks(8);
  for (int i = 0; i < 8; ++i) segmenter.Process(Frames()[i], &masks[i]);
  HandExtractor extractor(HandExtractorParams{});
  std::vector<Hand> hands;
  EXPECT_EQ(CountSteadyState(8, [&](int i) { extractor.Process(masks[i % 8], &hands); }), 0);
}

TEST_F(SteadyStateAllocations, HandFeatures) {
  HandFeatureExtractor extractor(WithoutFaceSearch());
  std::vector<Hand> hands;
  EXPECT_EQ(CountSteadyState(8, [&](int i) { extractor.Process(Frames()[i % 8], &hands); }), 0);
}

TEST_F(SteadyStateAllocations, HandFeaturesOfAPaleHand) {
  // Pale skin (Cr 135.7, Y 221): every frame is segmented a second time with the bright-skin
  // bound, which must find more skin than the box alone (else the path is not taken).
  const std::vector<cv::Mat> pale = HandFrames(cv::Scalar(204, 219, 232));
  HandFeatureExtractor extractor(WithoutFaceSearch());
  std::vector<Hand> hands;
  SkinParams box_only;
  box_only.bright_extension = 0;
  SkinSegmenter box(box_only);
  cv::Mat mask;
  for (const cv::Mat& frame : pale) {
    extractor.Process(frame, &hands);
    box.Process(frame, &mask);
    ASSERT_GT(cv::countNonZero(extractor.mask()), cv::countNonZero(mask));
  }
  EXPECT_EQ(CountSteadyState(8, [&](int i) { extractor.Process(pale[i % 8], &hands); }), 0);
}

TEST_F(SteadyStateAllocations, HandFeaturesOnASmallImage) {
  // 160x120 is upsampled to the working resolution first.
  std::vector<cv::Mat> small(8);
  for (int i = 0; i < 8; ++i) cv::resize(Frames()[i], small[i], {160, 120}, 0, 0, cv::INTER_AREA);
  HandFeatureExtractor extractor(WithoutFaceSearch());
  std::vector<Hand> hands;
  EXPECT_EQ(CountSteadyState(8, [&](int i) { extractor.Process(small[i % 8], &hands); }), 0);
}

TEST_F(SteadyStateAllocations, HandTracker) {
  HandFeatureExtractor extractor(WithoutFaceSearch());
  std::vector<std::vector<Hand>> detected(8);
  for (int i = 0; i < 8; ++i) extractor.Process(Frames()[i], &detected[i]);
  HandTracker tracker(FingertipTrackerParams{});
  // One input vector per frame, so that copying the detections in (the tracker filters
  // them in place) reuses the same capacity every cycle and the test itself allocates
  // nothing.
  std::vector<std::vector<Hand>> inputs(8);
  EXPECT_EQ(CountSteadyState(8,
                             [&](int i) {
                               std::vector<Hand>& hands = inputs[i % 8];
                               hands = detected[i % 8];
                               tracker.Process(i / 30.0, &hands);
                             }),
            0);
}

TEST_F(SteadyStateAllocations, HandPose) {
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
  camera.image_size = {640, 480};
  const HandModel model = LoadHandModel(DataPath(kDefaultHandModel));
  HandFeatureExtractor extractor(WithoutFaceSearch());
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
  EXPECT_EQ(
      CountSteadyState(n, [&](int i) { estimator.Process(i / 30.0, observations[i % n], &pose); }),
      0);
}

TEST_F(SteadyStateAllocations, GestureClassifier) {
  const TemplateStore store = TemplateStore::Load(DataPath("templates"));
  HandNormalizer normalizer(store.params());
  GestureClassifier classifier(GestureClassifierParams{}, store);
  HandFeatureExtractor extractor(WithoutFaceSearch());
  std::vector<std::vector<Hand>> detected(8);
  for (int i = 0; i < 8; ++i) extractor.Process(Frames()[i], &detected[i]);
  cv::Mat normalized;
  GestureScores scores;
  EXPECT_EQ(CountSteadyState(8,
                             [&](int i) {
                               const Hand* hand = GestureHand(detected[i % 8]);
                               ASSERT_NE(hand, nullptr);
                               normalizer.Process(*hand, Frames()[i % 8], &normalized);
                               classifier.Classify(
                                   normalized, static_cast<int>(hand->gesture_fingertips.size()),
                                   &scores);
                             }),
            0);
}

// 120 simulated thermal frames of one touch on paper (the first simulated user), and
// their spec.
std::vector<cv::Mat> SimulatedTouchFrames(ThermalSceneSpec* spec) {
  *spec = ProtocolSequence(SimulatedUsers()[0], "paper", ProtocolAction::kTouch, 21);
  spec->frames = 120;
  ThermalSceneSimulator sim(*spec);
  std::vector<cv::Mat> frames;
  cv::Mat f;
  double t;
  while (sim.Next(&f, &t)) frames.push_back(f.clone());
  return frames;
}

TEST_F(SteadyStateAllocations, TouchDetector) {
  ThermalSceneSpec spec;
  const std::vector<cv::Mat> frames = SimulatedTouchFrames(&spec);
  const int n = static_cast<int>(frames.size());
  TouchDetector detector(TouchDetectorParams{}, spec.mm_per_px);
  std::vector<TouchEvent> events;
  events.reserve(8);
  EXPECT_EQ(CountSteadyState(n,
                             [&](int i) {
                               events.clear();
                               detector.Process(frames[i % n], i / spec.fps, i, &events);
                             }),
            0);
}

// Thermal frames of a recorded cycle handed out by time, as a live thermal camera would
// (the frames repeat; their times go on).
class CyclingThermalFeed : public ThermalFeed {
 public:
  CyclingThermalFeed(const std::vector<cv::Mat>& frames, double fps) : frames_(frames), fps_(fps) {}
  bool Next(double up_to_t, Frame* frame) override {
    if (next_ / fps_ > up_to_t) return false;
    frame->image = frames_[static_cast<size_t>(next_) % frames_.size()];
    frame->t = next_ / fps_;
    frame->index = next_++;
    return true;
  }

 private:
  const std::vector<cv::Mat>& frames_;
  double fps_;
  int64_t next_ = 0;
};

// Counts the bytes of the lines, keeps none.
class CountingSink : public EventSink {
 public:
  void Write(const std::string& line) override { bytes += line.size() + 1, ++lines; }
  int64_t bytes = 0, lines = 0;
};

// Two-hand 640x480 frames as the live application sees them: the left hand the marker, the
// right hand showing zoom_in, then rotate_y (8 frames each, shown 4 times in a row with
// their own times: 64 frames, about 2 s at 30 fps).
std::vector<cv::Mat> TwoHandFrames(CameraIntrinsics* camera) {
  std::vector<cv::Mat> frames;
  for (const char* gesture : {"zoom_in", "rotate_y"}) {
    SynthParams params;
    params.sequence = "two-hands";
    params.gesture = gesture;
    SceneGenerator generator(params, 5);
    cv::Mat image, mask;
    FrameTruth truth;
    for (int i = 0; i < 8; ++i) {
      generator.Render(i, &image, &mask, &truth);
      for (int k = 0; k < 4; ++k) frames.push_back(image.clone());
    }
    *camera = generator.camera();
  }
  return frames;
}

TEST_F(SteadyStateAllocations, LivePipelineWithThermalAndEvents) {
  CameraIntrinsics k;
  const std::vector<cv::Mat> video = TwoHandFrames(&k);
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  camera.image_size = {k.width, k.height};
  ThermalSceneSpec spec;
  const std::vector<cv::Mat> thermal = SimulatedTouchFrames(&spec);
  CyclingThermalFeed feed(thermal, spec.fps);

  ArInputs inputs;
  inputs.widgets = "numpad";
  Config config;
  config.features = WithoutFaceSearch();
  const auto pipeline = MakeArPipeline(inputs, config, camera, spec.mm_per_px);
  pipeline->SetThermal(&feed);
  CountingSink sink;
  Frame frame;
  int64_t tracked = 0;
  const int n = static_cast<int>(video.size());
  const int64_t allocations = CountSteadyState(n, [&](int i) {
    frame.image = video[static_cast<size_t>(i % n)];
    frame.t = i / 30.0;
    frame.index = i;
    pipeline->Process(frame);
    WriteFrameEvents(*pipeline, frame, &sink);
    tracked += pipeline->pose().tracked();
  });
  // The run did the work counted: poses and their event lines. (These 120
  // thermal frames, cycled, complete no touch here, so presses are not exercised.)
  EXPECT_GT(tracked, 2 * n);
  EXPECT_GT(sink.lines, tracked);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace handar
