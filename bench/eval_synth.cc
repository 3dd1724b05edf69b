// `make eval-synth`: the foundation's hand features and fingertip tracker measured on
// synthetic scenes with exact ground truth (src/synth/scene_generator.h), as tables:
//  1. per Fitzpatrick skin tone, the marker hand over the full variation range and in the
//     "shown as meant" range (tilt <= 25 deg, fingers up +-30 deg, 40-65 cm);
//  2. per sequence kind, with tracking: detection, errors, id swaps, static jitter;
//  3. per gesture shape: how often the count of detected fingertips is right.
// Usage: eval_synth [--frames-per-run N] (default 60).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "core/paths.h"
#include "synth/detection_score.h"
#include "synth/hand_pose.h"
#include "synth/scene_generator.h"
#include "vision/fingertip_tracker.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

struct RunResult {
  SequenceScore score;
  double jitter_px = 0;     // RMS deviation of tracked tips from their mean (static only)
  int count_right = 0, count_frames = 0;
};

// The bundled photos without skin-coloured regions.
SynthParams Clean(SynthParams p) {
  p.backgrounds = {DataPath("assets/backgrounds/board.jpg"),
                   DataPath("assets/backgrounds/starry_night.jpg")};
  return p;
}

SynthParams Shown(SynthParams p) {
  p.tilt_max_deg = 25;
  p.inplane_max_deg = 30;
  p.distance_min_mm = 400;
  p.distance_max_mm = 650;
  return p;
}

RunResult RunOne(const SynthParams& params, uint64_t seed, int frames, bool track,
                 SequenceScore* score);

// Three runs (seeds `seed`, +1000, +2000) of a third of `frames` each, so a row is not one
// trajectory, one background crop and one camera only.
RunResult Run(const SynthParams& params, uint64_t seed, int frames, bool track) {
  RunResult r;
  std::array<double, 2> jitter{0, 0};  // sum of squares, count
  for (uint64_t run = 0; run < 3; ++run) {
    r.score.NewSequence();
    const RunResult one = RunOne(params, seed + 1000 * run, frames / 3, track, &r.score);
    r.count_right += one.count_right;
    r.count_frames += one.count_frames;
    jitter[0] += one.jitter_px * one.jitter_px * one.count_frames;
    jitter[1] += one.count_frames;
  }
  r.jitter_px = jitter[1] > 0 ? std::sqrt(jitter[0] / jitter[1]) : 0;
  return r;
}

RunResult RunOne(const SynthParams& params, uint64_t seed, int frames, bool track,
                 SequenceScore* score) {
  SceneGenerator generator(params, seed);
  HandFeatureExtractor extractor{HandFeatureParams()};
  HandTracker tracker{FingertipTrackerParams()};
  RunResult r;
  cv::Mat bgr, mask;
  FrameTruth truth;
  std::vector<Hand> hands;
  std::array<std::vector<cv::Point2d>, 5> tracked;  // per true finger (static jitter)
  for (int i = 0; i < frames; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    extractor.Process(bgr, &hands);
    if (track) tracker.Process(truth.t, &hands);
    // The gesture hand is the right one when there are two.
    const HandTruth& hand = truth.hands.back().side == HandSide::kRight && !params.gesture.empty()
                                ? truth.hands.back()
                                : truth.hands.front();
    const FrameScore s = ScoreFrame(hands, hand, truth.intrinsics);
    score->Add(s);
    if (s.hand_found) {
      int extended = 0;
      for (size_t f = 0; f < 5; ++f) extended += hand.extended[f] ? 1 : 0;
      ++r.count_frames;
      if (s.matched == extended && s.spurious == 0) ++r.count_right;
    }
    if (params.sequence == "static" && i >= 5)  // after the filters settle
      for (size_t f = 0; f < 5; ++f)
        if (s.matched_id[f] >= 0) tracked[f].push_back(s.matched_position[f]);
  }
  double sum = 0;
  int n = 0;
  for (const std::vector<cv::Point2d>& points : tracked) {
    if (points.size() < 10) continue;
    cv::Point2d mean(0, 0);
    for (const cv::Point2d& p : points) mean += p;
    mean /= static_cast<double>(points.size());
    for (const cv::Point2d& p : points) sum += (p - mean).dot(p - mean), ++n;
  }
  r.jitter_px = n > 0 ? std::sqrt(sum / n) : 0;
  return r;
}

void Row(const char* name, const SequenceScore& s, const char* extra = "") {
  std::printf("| %-22s | %5d | %5.1f %% | %5.1f %% | %5.2f | %5.2f | %5.2f | %s\n", name,
              s.frames(), 100.0 * s.hands_found() / std::max(1, s.frames()),
              100.0 * s.detection_rate(), s.TipErrorPercentile(0.5), s.TipErrorPercentile(0.9),
              s.PalmErrorPercentile(0.5), extra);
}

void Header(const char* what, const char* extra) {
  std::printf("\n| %-22s | frames | hand found | tips found | tip err median px | p90 px | "
              "palm err median px | %s\n|---|---|---|---|---|---|---|---|\n",
              what, extra);
}

}  // namespace
}  // namespace handar

int main(int argc, char** argv) {
  using namespace handar;
  int frames = 60;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--frames-per-run") == 0) frames = std::max(1, std::atoi(argv[i + 1]));
  int total = 0;

  // 1. Skin tones: the marker hand, smooth motion, over the photos without skin-coloured
  // regions, one run per tone and range.
  Header("skin tone (range)", "");
  for (int tone = 1; tone <= 6; ++tone)
    for (bool shown : {false, true}) {
      SynthParams p = Clean(SynthParams());
      p.skin_tone = tone;
      if (shown) p = Shown(p);
      const RunResult r = Run(p, 100 + tone, frames, false);
      total += frames;
      const std::string name =
          "type " + std::to_string(tone) + (shown ? " (as meant)" : " (full range)");
      Row(name.c_str(), r.score);
    }

  // 1b. Backgrounds: each bundled photo alone, skin type 3, as meant.
  Header("background (type 3)", "");
  for (const char* photo : {"home.jpg", "building.jpg", "leuven.jpg", "board.jpg",
                            "starry_night.jpg"}) {
    SynthParams p;
    p.skin_tone = 3;
    p.backgrounds = {DataPath(std::string("assets/backgrounds/") + photo)};
    const RunResult r = Run(Shown(p), 150, frames, false);
    total += frames;
    Row(photo, r.score);
  }

  // 2. Sequences, tracked, in the range the marker is meant to be shown in.
  Header("sequence (tracked)", "id swaps | static jitter px");
  for (const char* sequence : {"static", "smooth", "fast", "flip", "leave", "two-hands"}) {
    SynthParams p;
    p.sequence = sequence;
    p.skin_tone = 3;
    p = Shown(Clean(p));
    const RunResult r = Run(p, 200, frames, true);
    total += frames;
    char extra[64];
    if (std::string(sequence) == "static")
      std::snprintf(extra, sizeof extra, "%d | %.2f", r.score.id_swaps(), r.jitter_px);
    else
      std::snprintf(extra, sizeof extra, "%d | -", r.score.id_swaps());
    Row(sequence, r.score, extra);
  }

  // 3. Gesture shapes of the right hand: exact fingertip count.
  Header("gesture (right hand)", "exact tip count");
  for (const std::string& g : GestureNames()) {
    SynthParams p;
    p.gesture = g;
    p.skin_tone = 3;
    p = Shown(Clean(p));
    const RunResult r = Run(p, 300, frames / 2, false);
    total += frames / 2;
    char extra[64];
    std::snprintf(extra, sizeof extra, "%d/%d = %.1f %%", r.count_right, r.count_frames,
                  100.0 * r.count_right / std::max(1, r.count_frames));
    Row(g.c_str(), r.score, extra);
  }
  std::printf("\n%d frames\n", total);
  return 0;
}
