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

SynthParams Shown(SynthParams p) {
  p.tilt_max_deg = 25;
  p.inplane_max_deg = 30;
  p.distance_min_mm = 400;
  p.distance_max_mm = 650;
  return p;
}

RunResult Run(const SynthParams& params, uint64_t seed, int frames, bool track) {
  SceneGenerator generator(params, seed);
  HandFeatureExtractor extractor{HandFeatureParams()};
  HandTracker tracker{FingertipTrackerParams()};
  RunResult r;
  cv::Mat bgr, mask;
  FrameTruth truth;
  std::vector<Hand> hands;
  std::map<int, std::vector<cv::Point2d>> tracked;  // id → positions (static jitter)
  for (int i = 0; i < frames; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    extractor.Process(bgr, &hands);
    if (track) tracker.Process(truth.t, &hands);
    // The gesture hand is the right one when there are two.
    const HandTruth& hand = truth.hands.back().side == HandSide::kRight && !params.gesture.empty()
                                ? truth.hands.back()
                                : truth.hands.front();
    const FrameScore s = ScoreFrame(hands, hand, truth.intrinsics);
    r.score.Add(s);
    if (s.hand_found) {
      int extended = 0;
      for (size_t f = 0; f < 5; ++f) extended += hand.extended[f] ? 1 : 0;
      ++r.count_frames;
      if (s.matched == extended && s.spurious == 0) ++r.count_right;
    }
    if (params.sequence == "static" && i >= 5)  // after the filters settle
      for (const Hand& h : hands)
        for (const Fingertip& t : h.fingertips) tracked[t.id].push_back(cv::Point2d(t.position));
  }
  double sum = 0;
  int n = 0;
  for (const auto& [id, points] : tracked) {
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

  // 1. Skin tones: the marker hand, smooth motion, one run per tone and range.
  Header("skin tone (range)", "");
  for (int tone = 1; tone <= 6; ++tone)
    for (bool shown : {false, true}) {
      SynthParams p;
      p.skin_tone = tone;
      if (shown) p = Shown(p);
      const RunResult r = Run(p, 100 + tone, frames, false);
      total += frames;
      const std::string name =
          "type " + std::to_string(tone) + (shown ? " (as meant)" : " (full range)");
      Row(name.c_str(), r.score);
    }

  // 2. Sequences, tracked, in the range the marker is meant to be shown in.
  Header("sequence (tracked)", "id swaps | static jitter px");
  for (const char* sequence : {"static", "smooth", "fast", "flip", "leave", "two-hands"}) {
    SynthParams p;
    p.sequence = sequence;
    p.skin_tone = 3;
    p = Shown(p);
    const RunResult r = Run(p, 200, frames, true);
    total += frames;
    char extra[64];
    std::snprintf(extra, sizeof extra, "%d | %.2f", r.score.id_swaps(), r.jitter_px);
    Row(sequence, r.score, extra);
  }

  // 3. Gesture shapes of the right hand: exact fingertip count.
  Header("gesture (right hand)", "exact tip count");
  for (const std::string& g : GestureNames()) {
    SynthParams p;
    p.gesture = g;
    p.skin_tone = 3;
    p = Shown(p);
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
