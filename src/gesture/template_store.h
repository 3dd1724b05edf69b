// Gesture templates on disk: one 8-bit PNG per template (the averaged normalised hand
// image) and index.json listing them with the command name, how many frames were
// averaged and the normaliser's parameters. Adding a template for a name that exists
// adds another; nothing is replaced. Writes go to a temporary file, then rename.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "gesture/gesture_hand.h"
#include "gesture/hand_template.h"

namespace handar {

struct GestureTemplate {
  std::string name;  // the command, e.g. "zoom_in"
  std::string file;  // PNG file name inside the store
  int frames = 0;    // frames averaged into it
  cv::Mat image;     // CV_32F, 0..1
  int fingers = -1;  // extended fingers typical of the gesture (median of its frames), -1 unknown
  int thumb = -1;    // the thumb is out in most of its frames (1) or not (0), -1 unknown
  double solidity = -1;  // mean outline solidity of its frames (GestureInput), -1 unknown
};

// The finger count typical of a gesture's frames: their median (-1 for no frames).
int TypicalFingerCount(std::vector<int> counts);

// Averages the inputs of frames showing one gesture into a template: the mean image,
// the median finger count, whether the thumb is out in most of them, the mean solidity.
class TemplateAverager {
 public:
  void Add(const GestureInput& input);
  int frames() const { return static_cast<int>(counts_.size()); }
  // The template of the frames added so far (name and file as given). Needs a frame.
  GestureTemplate Make(const std::string& name, const std::string& file = {}) const;

 private:
  cv::Mat sum_;
  std::vector<int> counts_;
  int thumbs_ = 0, thumbs_known_ = 0;
  double solidity_sum_ = 0;
  int solidity_known_ = 0;
};

class TemplateStore {
 public:
  // Reads DIR/index.json and every PNG it lists. Throws InputError naming the file
  // when the index is missing or malformed or an image is missing or of another size.
  static TemplateStore Load(const std::string& dir);

  // An empty store for `dir` (the directory may not exist yet).
  static TemplateStore Empty(const std::string& dir, const HandTemplateParams& params);

  // Loads DIR when it has an index, else an empty store.
  static TemplateStore LoadOrEmpty(const std::string& dir, const HandTemplateParams& params);

  // Adds a template and writes its PNG and the index. Returns the file name used.
  std::string Add(const std::string& name, const cv::Mat& image, int frames, int fingers = -1);
  // The same for a made template (its file name is chosen here).
  std::string Add(GestureTemplate made);

  const std::vector<GestureTemplate>& templates() const { return templates_; }
  const HandTemplateParams& params() const { return params_; }

 private:
  void WriteIndex() const;

  std::string dir_;
  HandTemplateParams params_;
  std::vector<GestureTemplate> templates_;
};

}  // namespace handar
