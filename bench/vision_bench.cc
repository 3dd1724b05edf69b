#include "bench/vision_bench.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/paths.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "synth/silhouette.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

// A realistic frame: an open right hand (palm radius ~1/9 of the height) in skin tone
// with sensor noise over a real room photo. A pale hand (Cr 137, Y 219), over the circuit
// board photo, is segmented twice, the second time with the bright-skin bound (over the
// room photo that bound would join the room's bright walls to the thumb). The hand before
// a beige wall (the room photo's left 60 % painted a brighter skin colour, which the box
// takes for skin) is one region with the wall until the edge cut parts them.
enum class BenchScene { kRoom, kPale, kSkinWall };

cv::Mat BenchFrame(cv::Size size, BenchScene scene = BenchScene::kRoom, double palm_x = 0.45) {
  const bool pale = scene == BenchScene::kPale;
  const std::string photo =
      pale ? "assets/backgrounds/board.jpg" : "assets/backgrounds/building.jpg";
  cv::Mat background = cv::imread(DataPath(photo));
  if (background.empty()) throw std::runtime_error("bench: " + photo + " missing");
  if (scene == BenchScene::kSkinWall)
    background(cv::Rect(0, 0, background.cols * 3 / 5, background.rows)) =
        cv::Scalar(150, 182, 226);
  SilhouetteSpec spec;
  spec.size = size;
  spec.palm_radius = size.height / 9.0;
  spec.palm_center = cv::Point2d(size.width * palm_x, size.height * 0.62);
  spec.rotation_deg = 12;
  cv::Mat mask;
  DrawHandSilhouette(spec, &mask);
  const cv::Scalar skin = pale ? cv::Scalar(200, 216, 232) : cv::Scalar(105, 140, 196);
  return PaintSkin(mask, background, skin, 4.0, 7);
}

void Reference(benchmark::State& state, cv::Size size, const HandFeatureParams&) {
  const cv::Mat frame = BenchFrame(size);
  cv::Mat ycrcb;
  for (auto _ : state) {
    cv::cvtColor(frame, ycrcb, cv::COLOR_BGR2YCrCb);
    benchmark::DoNotOptimize(ycrcb.data);
  }
}

void Segmentation(benchmark::State& state, cv::Size size, const HandFeatureParams& params) {
  const cv::Mat frame = BenchFrame(size);
  SkinSegmenter segmenter(params.skin);
  cv::Mat mask;
  for (auto _ : state) {
    segmenter.Process(frame, &mask);
    benchmark::DoNotOptimize(mask.data);
  }
}

// The hand map alone, on even when the config leaves it off: the network, its map and the
// gate over the skin-wall frame's colour mask.
void Map(benchmark::State& state, cv::Size size, const HandFeatureParams& params) {
  const cv::Mat frame = BenchFrame(size, BenchScene::kSkinWall);
  HandMapParams on = params.map;
  on.enabled = true;
  HandMap map(on);
  SkinSegmenter segmenter(params.skin);
  cv::Mat skin, mask, hand;
  segmenter.Process(frame, &skin);
  for (auto _ : state) {
    map.Process(frame, &hand);
    skin.copyTo(mask);
    map.Gate(hand, &mask);
    benchmark::DoNotOptimize(mask.data);
  }
}

void HandFeatures(benchmark::State& state, cv::Size size, const HandFeatureParams& params,
                  BenchScene scene) {
  const cv::Mat frame = BenchFrame(size, scene);
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  for (auto _ : state) {
    extractor.Process(frame, &hands);
    benchmark::DoNotOptimize(hands.data());
  }
  if (std::none_of(hands.begin(), hands.end(),
                   [](const Hand& hand) { return hand.fingertips.size() == 5; }))
    state.SkipWithError("the bench frame's hand was not detected with five fingers");
}

// A hand moving before the skin-coloured wall, as a sequence: two frames with the hand
// size/160 px apart in turn, so that the still background is learned and the hand keeps
// moving (vision/still_background).
void HandFeaturesSequence(benchmark::State& state, cv::Size size, const HandFeatureParams& params) {
  const cv::Mat frames[2] = {BenchFrame(size, BenchScene::kSkinWall, 0.45),
                             BenchFrame(size, BenchScene::kSkinWall, 0.45 + 1.0 / 160)};
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  for (int i = 0; i < 20; ++i) extractor.Process(frames[i % 2], &hands, /*sequence=*/true);
  int i = 0;
  for (auto _ : state) {
    extractor.Process(frames[i++ % 2], &hands, true);
    benchmark::DoNotOptimize(hands.data());
  }
  if (std::none_of(hands.begin(), hands.end(),
                   [](const Hand& hand) { return hand.fingertips.size() == 5; }))
    state.SkipWithError("the bench sequence's hand was not detected with five fingers");
}

// The gesture stage of one frame: normalise the hand found in it (unless `scores_only`)
// and score it against `count` templates (the default store's, topped up with copies
// shifted a pixel, or its first `count`; 0: the whole store).
void Gesture(benchmark::State& state, cv::Size size, const HandFeatureParams& params,
             bool scores_only, size_t count) {
  const cv::Mat frame = BenchFrame(size);
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  extractor.Process(frame, &hands);
  const TemplateStore store = TemplateStore::Load(DataPath("templates"));
  const std::vector<GestureTemplate>& stored = store.templates();
  if (hands.empty() || stored.empty()) {
    state.SkipWithError("no hand in the bench frame, or no template in the default store");
    return;
  }
  const size_t wanted = count == 0 ? stored.size() : count;
  std::vector<GestureTemplate> templates(stored.begin(),
                                         stored.begin() + std::min(wanted, stored.size()));
  for (size_t i = 0; templates.size() < wanted; ++i) {
    GestureTemplate shifted = stored[i % stored.size()];
    const cv::Matx23d one_right(1, 0, 1, 0, 1, 0);
    cv::warpAffine(stored[i % stored.size()].image, shifted.image, one_right, shifted.image.size());
    templates.push_back(shifted);
  }
  HandNormalizer normalizer(store.params());
  GestureClassifier classifier(GestureClassifierParams{}, templates);
  GestureInput input;
  GestureScores scores;
  if (const auto why = MakeGestureInput(hands, frame, &normalizer, &input)) {
    state.SkipWithError(("the bench frame's hand is unusable: " + *why).c_str());
    return;
  }
  for (auto _ : state) {
    if (!scores_only) MakeGestureInput(hands, frame, &normalizer, &input);
    classifier.Classify(input, &scores);
    benchmark::DoNotOptimize(scores.score);
  }
  if (!scores.label || *scores.label != "zoom_in")
    state.SkipWithError("the bench frame's open hand was not classified zoom_in");
}

}  // namespace

void RegisterVisionBenchmarks(const HandFeatureParams& params, int repetitions) {
  // One core: the targets are per-core figures, and OpenCV's worker threads would
  // otherwise spin on the second core.
  cv::setNumThreads(1);
  const std::pair<const char*, cv::Size> sizes[] = {{"640x480", {640, 480}},
                                                    {"1280x720", {1280, 720}}};
  for (const auto& [name, size] : sizes) {
    const cv::Size s = size;
    using Stage = std::function<void(benchmark::State&)>;
    const std::pair<const char*, Stage> stages[] = {
        {"reference_cvtcolor", [s, params](benchmark::State& st) { Reference(st, s, params); }},
        {"skin_segmentation", [s, params](benchmark::State& st) { Segmentation(st, s, params); }},
        {"hand_map", [s, params](benchmark::State& st) { Map(st, s, params); }},
        {"hand_features",
         [s, params](benchmark::State& st) { HandFeatures(st, s, params, BenchScene::kRoom); }},
        {"hand_features_pale",
         [s, params](benchmark::State& st) { HandFeatures(st, s, params, BenchScene::kPale); }},
        {"hand_features_skin_wall", [s, params](benchmark::State& st) {
           HandFeatures(st, s, params, BenchScene::kSkinWall);
         }},
        {"hand_features_skin_wall_sequence",
         [s, params](benchmark::State& st) { HandFeaturesSequence(st, s, params); }}};
    for (const auto& [stage, fn] : stages) {
      benchmark::RegisterBenchmark((std::string(stage) + "/" + name).c_str(), fn)
          ->Unit(benchmark::kMillisecond)
          ->Repetitions(repetitions)
          ->ReportAggregatesOnly(true)
          ->MinTime(0.2);
    }
  }
  const cv::Size vga(640, 480);
  const std::pair<const char*, size_t> stores[] = {{"50_templates", 50}, {"shipped_store", 0}};
  for (const auto& [store, count] : stores)
    for (const bool scores_only : {true, false}) {
      const size_t n = count;
      benchmark::RegisterBenchmark(
          (std::string(scores_only ? "gesture_scores_" : "gesture_stage_") + store + "/640x480")
              .c_str(),
          [vga, params, scores_only, n](benchmark::State& st) {
            Gesture(st, vga, params, scores_only, n);
          })
          ->Unit(benchmark::kMillisecond)
          ->Repetitions(repetitions)
          ->ReportAggregatesOnly(true)
          ->MinTime(0.2);
    }
}

}  // namespace handar
