// The hand mouse on the sign-digit photos: digits 5, 0, 1, 2, 3 are the five default
// gestures (zoom_in, zoom_out, rotate_x, rotate_y, rotate_z). Two protocols: the
// paper's (templates averaged from the first photos of each command, the rest
// classified) and leave-one-out (each photo against templates made from all others).
// Shared by the test suite and `make eval-gestures`.
#pragma once

#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/hand_template.h"
#include "vision/hand_features.h"

namespace handar {

// The default gestures: command name and the sign digit that shows it.
struct DefaultGesture {
  const char* command;
  int digit;
};
const std::vector<DefaultGesture>& DefaultGestures();

struct GestureSample {
  std::string path;
  int command = 0;     // index into DefaultGestures(); -1 for a shape that is no command
  GestureInput input;  // input.normalized empty when no usable hand was found
};

// Every photo of the five digits under root/<digit>/, sorted by name within a command.
std::vector<GestureSample> LoadGestureSamples(const std::string& root,
                                              const HandFeatureParams& features,
                                              const HandTemplateParams& normalizer);

// The photos of the digits that are no command (4, 6-9), command -1, by digit then name.
std::vector<GestureSample> LoadNoCommandSamples(const std::string& root,
                                                const HandFeatureParams& features,
                                                const HandTemplateParams& normalizer);

// Every sample's normalised image, 16 a line, each command on its own lines (black: no hand).
cv::Mat SampleMosaic(const std::vector<GestureSample>& samples);

// rows: true command; columns: predicted command, the last one "none" (rejected or no hand).
struct Confusion {
  std::vector<std::vector<int>> counts;
  std::vector<std::string> misses;        // "path: true -> predicted (r)"
  int none_total = 0, none_labelled = 0;  // no-command photos classified; given a command
  int correct() const;
  int total() const;
  double rate() const { return total() ? double(correct()) / total() : 0; }
  std::string Table() const;
};

// The paper's protocol: each command's template is the mean of its first `per_template`
// photos; the others are classified. With `none` (LoadNoCommandSamples) the first
// `per_template` photos of each of those digits make a rejection template and the rest
// are classified too (none_total, none_labelled).
Confusion PaperProtocol(const std::vector<GestureSample>& samples, int per_template,
                        const GestureClassifierParams& params,
                        const std::vector<GestureSample>& none = {});

// Leave-one-out: each photo is classified against templates made from all other photos,
// each command's photos split (in name order) into groups of `per_template` averaged into
// one template each, so every command has several.
// With `none`, their photos are held out in turn as well and make rejection templates
// (per digit, groups of `per_template`) for every other photo.
Confusion LeaveOneOut(const std::vector<GestureSample>& samples, int per_template,
                      const GestureClassifierParams& params,
                      const std::vector<GestureSample>& none = {});

// The five gestures on synthetic scenes (synth/scene_generator.h, right hand, varied as
// the generator varies them, over `backgrounds`): each command's templates come from
// `template_runs` runs (seeds 1000+k), `per_template` frames of a run averaged into one;
// `test_runs` other runs (seeds test_seed+k, 5000 by default) of `test_frames` frames each are
// classified, each run's frames in order through one GestureSmoother (the scores smoothed
// as the live pipeline smooths them; `classifier.smoothing` 0 classifies every frame on its
// own). Rejection templates ("none"): from `none_template_runs` runs (seeds 1000+k) of the
// generator's no-command shapes, `per_template` frames of one held shape each. Frames
// with no gesture: `none_test_runs` runs (seeds test_seed+k) of `none_test_frames` frames of
// those shapes, and as many frames of the bare background photos (no hand at all).
struct SynthGestureSetup {
  std::vector<std::string> backgrounds;
  int template_runs = 30, per_template = 6, test_runs = 4, test_frames = 40;
  int none_template_runs = 9, none_test_runs = 8, none_test_frames = 120;
  int template_seed = 1000;  // first seed of the template runs (gesture and none)
  // First seed of the classified runs: 5000 the test runs; another (e.g. 3000) gives
  // validation runs, disjoint from both, to choose parameters on.
  int test_seed = 5000;
};
struct SynthGestureResult {
  Confusion confusion;
  int none_templates = 0;
  int none_frames = 0, none_labelled = 0;  // other hand shapes: per-frame labels
  int none_commanded = 0;                  // ... frames with a debounced command active
  std::vector<std::string> none_misses;    // "pose seed frame: label (score)", commanded
  std::vector<std::pair<std::string, std::pair<int, int>>> none_by_shape;  // commanded/frames
  int empty_frames = 0, empty_labelled = 0;                                // no hand
  std::vector<double> gesture_scores, none_scores;     // best score of each frame with a hand
  std::map<int, std::pair<int, int>> gesture_by_seed;  // test seed -> correct, frames
  std::map<int, std::pair<int, int>> none_by_seed;     // test seed -> commanded, frames
  std::map<int, int> skin_tone_of_seed;                // test seed -> Fitzpatrick type
  // The templates and the misclassified gesture frames' normalised images (their
  // Confusion::misses in the same order), for montages.
  std::vector<GestureTemplate> templates;
  std::vector<cv::Mat> miss_images;
};
SynthGestureResult SynthGestureProtocol(const HandFeatureParams& features,
                                        const HandTemplateParams& normalizer,
                                        const GestureClassifierParams& classifier,
                                        const SynthGestureSetup& setup);

}  // namespace handar
