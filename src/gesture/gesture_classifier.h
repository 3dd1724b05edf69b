// The hand mouse (004 section 4.2): a normalised hand image is compared with every
// template by Pearson's correlation (eq. 8), computed as one dot product per template
// on pre-normalised vectors; a command's score is its best template's. Below the
// rejection threshold the label is none, and so it is when a rejection template (name
// "none": a hand shape that is no command) scores as well as the best command. A
// smoother averages each command's score over the frames of one hand, and a debouncer
// turns the labels into commands that start after k stable frames and end cleanly.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"
#include "gesture/gesture_hand.h"
#include "gesture/template_store.h"

namespace handar {

// Templates of this name are hand shapes that give no command.
inline constexpr const char* kNoGestureName = "none";

struct GestureClassifierParams {
  double min_score = 0.55;        // Pearson r below this: no command
  int debounce_frames = 5;        // frames a label must hold before its command starts
  int release_frames = 1;         // frames without a label before the active command ends
  double finger_penalty = 0.1;    // taken off r per finger a template's count differs by
  double thumb_penalty = 0.1;     // taken off r when the thumb is out in one of template/frame
  double reject_margin = 0.0;     // a command must beat the best "none" template by this
  double solidity_penalty = 0.0;  // taken off r per unit of solidity a template differs by
  double smoothing = 0.85;        // weight of the earlier frames in a smoothed score (0: none)

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("min_score", self.min_score, RealRange{-1, 1}, "least correlation that is a command");
    v("debounce_frames", self.debounce_frames, IntRange{1, 1000},
      "frames a gesture must hold before its command starts (or another command replaces it)");
    v("release_frames", self.release_frames, IntRange{1, 1000},
      "frames without any command's label before the active command ends");
    v("finger_penalty", self.finger_penalty, RealRange{0, 2},
      "score taken off per extended finger by which a template's count differs from the frame's");
    v("thumb_penalty", self.thumb_penalty, RealRange{0, 2},
      "score taken off when the thumb is extended in the template's frames but not the frame's, "
      "or the other way round");
    v("reject_margin", self.reject_margin, RealRange{-1, 1},
      "a command is given only when it scores this much above the best \"none\" template");
    v("solidity_penalty", self.solidity_penalty, RealRange{0, 10},
      "score taken off per unit by which a template's outline solidity (area over convex hull) "
      "differs from the frame's");
    v("smoothing", self.smoothing, RealRange{0, 0.99},
      "weight of the earlier frames in each command's exponentially smoothed score over a "
      "hand's frames (0: every frame on its own)");
  }
};

// A template's score is its Pearson r with the frame, less finger_penalty for every
// extended finger by which the counts of template and frame differ and thumb_penalty
// when one shows the thumb and the other not, and solidity_penalty times the difference
// of their outline solidities (each when both are known): the silhouette is dominated by
// the palm, the count and the thumb by the fingers; the solidity tells a compact closed O
// from a fist with one finger out whose tip was not found.
struct GestureScores {
  std::optional<std::string> label;        // none when rejected
  std::optional<std::string> frame_label;  // the frame's own label (label before smoothing)
  double score = 0;                        // the best command's score
  std::vector<std::pair<std::string, double>> by_command;  // best per command, store order
  double none_score = -1;  // the best rejection template's score (-1 when there is none)
  bool hand = false;       // the frame had a usable hand (else every score is -1)
};

class GestureClassifier {
 public:
  GestureClassifier(const GestureClassifierParams& params, const TemplateStore& store)
      : GestureClassifier(params, store.templates()) {}
  // Templates held in memory; all of one size. Throws InputError when there are none.
  GestureClassifier(const GestureClassifierParams& params,
                    const std::vector<GestureTemplate>& templates);

  // A frame's gesture hand (MakeGestureInput); no usable hand: no label.
  void Classify(const GestureInput& input, GestureScores* scores);
  // normalized: a HandNormalizer image of the store's size; fingers: the frame's
  // extended-finger count, thumb whether the thumb is among them, solidity the outline's
  // (-1 when unknown: no finger, thumb or solidity term).
  void Classify(const cv::Mat& normalized, int fingers, GestureScores* scores, int thumb = -1,
                double solidity = -1);

 private:
  GestureClassifierParams params_;
  std::vector<std::string> commands_;  // distinct names, store order
  std::vector<int> command_of_;        // template -> command index, -1 a rejection template
  std::vector<int> fingers_;           // template -> its finger count, -1 unknown
  std::vector<int> thumb_;             // template -> thumb out (1), not (0), -1 unknown
  std::vector<double> solidity_;       // template -> its mean solidity, -1 unknown
  cv::Mat forms_;                      // one Pearson form per row
  cv::Mat form_, products_;
};

// Scores over time: while a hand stays usable, each command's score and the rejection
// score become exponential moving averages (s = w s_before + (1 - w) r, w the smoothing
// weight), and the label is decided again from them as the classifier decides it; a frame
// without a usable hand starts afresh. A view that makes one frame's silhouette
// ambiguous then does not flip the label.
class GestureSmoother {
 public:
  explicit GestureSmoother(const GestureClassifierParams& params) : params_(params) {}

  // `scores`: one frame's, from GestureClassifier::Classify; replaced by the smoothed ones.
  void Process(GestureScores* scores);
  void Reset() { smoothed_.clear(); }

 private:
  GestureClassifierParams params_;
  std::vector<double> smoothed_;  // per command in store order, then "none"; empty: no history
};

// Sets the label and best score of `scores` from its per-command and rejection scores:
// the best command, unless it is under min_score or not reject_margin above "none".
void DecideGesture(const GestureClassifierParams& params, GestureScores* scores);

// Per-frame labels to commands: a command starts once a label has held for k frames and
// ends once another label (or none) has held for k frames. With smoothed scores, a
// smoothed label that the frame's own label does not confirm keeps the running command
// if it is that command's, and is no label otherwise: a new command starts only on k
// frames in a row that both name it, since a hand passing between two gestures can
// hold a smoothed label for a while that no frame of its own shows for long.
class GestureDebouncer {
 public:
  // A label starts its command after `frames` frames; no label (null) ends the active
  // command after `release_frames`.
  explicit GestureDebouncer(int frames, int release_frames)
      : frames_(frames), release_frames_(release_frames) {}
  explicit GestureDebouncer(const GestureClassifierParams& params)
      : GestureDebouncer(params.debounce_frames, params.release_frames) {}

  struct Change {
    std::optional<std::string> ended, started;
  };
  Change Process(const std::optional<std::string>& label) { return Process(label, label); }
  // `label` the smoothed label, `frame_label` the frame's own (GestureScores).
  Change Process(const std::optional<std::string>& label,
                 const std::optional<std::string>& frame_label);
  const std::optional<std::string>& active() const { return active_; }

 private:
  int frames_, release_frames_;
  std::optional<std::string> active_, candidate_;
  int held_ = 0;
};

}  // namespace handar
