// The hand mouse (004 section 4.2): a normalised hand image is compared with every
// template by Pearson's correlation (eq. 8), computed as one dot product per template
// on pre-normalised vectors; a command's score is its best template's. Below the
// rejection threshold the label is none. A debouncer turns per-frame labels into
// commands that start after k stable frames and end cleanly.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"
#include "gesture/template_store.h"

namespace handar {

struct GestureClassifierParams {
  double min_score = 0.55;  // Pearson r below this: no command
  int debounce_frames = 3;  // frames a label must hold before its command starts
  double finger_penalty = 0.1;  // taken off r per finger a template's count differs by

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("min_score", self.min_score, RealRange{-1, 1}, "least correlation that is a command");
    v("debounce_frames", self.debounce_frames, IntRange{1, 1000},
      "frames a gesture must hold before its command starts (and be gone before it ends)");
    v("finger_penalty", self.finger_penalty, RealRange{0, 2},
      "score taken off per extended finger by which a template's count differs from the frame's");
  }
};

// A template's score is its Pearson r with the frame, less finger_penalty for every
// extended finger by which the counts of template and frame differ (when both are known):
// the silhouette is dominated by the palm, the count by the fingers.
struct GestureScores {
  std::optional<std::string> label;                        // none when rejected
  double score = 0;                                        // the best command's score
  std::vector<std::pair<std::string, double>> by_command;  // best per command, store order
};

class GestureClassifier {
 public:
  GestureClassifier(const GestureClassifierParams& params, const TemplateStore& store)
      : GestureClassifier(params, store.templates()) {}
  // Templates held in memory; all of one size. Throws InputError when there are none.
  GestureClassifier(const GestureClassifierParams& params,
                    const std::vector<GestureTemplate>& templates);

  // normalized: a HandNormalizer image of the store's size; fingers: the frame's
  // extended-finger count (-1 when unknown: no finger term).
  void Classify(const cv::Mat& normalized, int fingers, GestureScores* scores);

 private:
  GestureClassifierParams params_;
  std::vector<std::string> commands_;  // distinct names, store order
  std::vector<int> command_of_;        // template -> command index
  std::vector<int> fingers_;           // template -> its finger count, -1 unknown
  cv::Mat forms_;                      // one Pearson form per row
  cv::Mat form_, products_;
};

// Per-frame labels to commands: a command starts once a label has held for k frames and
// ends once another label (or none) has held for k frames.
class GestureDebouncer {
 public:
  explicit GestureDebouncer(int frames) : frames_(frames) {}

  struct Change {
    std::optional<std::string> ended, started;
  };
  Change Process(const std::optional<std::string>& label);
  const std::optional<std::string>& active() const { return active_; }

 private:
  int frames_;
  std::optional<std::string> active_, candidate_;
  int held_ = 0;
};

}  // namespace handar
