#include "bench/gesture_eval.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "gesture/gesture_hand.h"
#include "io/image_io.h"
#include "synth/scene_generator.h"

namespace handar {
namespace {

GestureTemplate MeanTemplate(const std::vector<const GestureSample*>& group, int command) {
  cv::Mat sum = cv::Mat::zeros(group.front()->normalized.size(), CV_32F);
  std::vector<int> fingers;
  for (const GestureSample* s : group) sum += s->normalized, fingers.push_back(s->fingers);
  const std::string name = DefaultGestures()[command].command;
  return {name, name, static_cast<int>(group.size()), sum / static_cast<double>(group.size()),
          TypicalFingerCount(fingers)};
}

// Templates from the usable samples that `take` accepts, `per_template` at a time per
// command; a last short group is kept when it has at least half as many.
std::vector<GestureTemplate> MakeTemplates(const std::vector<GestureSample>& samples,
                                           int per_template, int max_per_command,
                                           const std::function<bool(size_t)>& take) {
  std::vector<GestureTemplate> templates;
  for (size_t c = 0; c < DefaultGestures().size(); ++c) {
    std::vector<const GestureSample*> group;
    int used = 0;
    for (size_t i = 0; i < samples.size() && used < max_per_command; ++i) {
      const GestureSample& s = samples[i];
      if (s.command != static_cast<int>(c) || s.normalized.empty() || !take(i)) continue;
      group.push_back(&s);
      ++used;
      if (static_cast<int>(group.size()) == per_template) {
        templates.push_back(MeanTemplate(group, static_cast<int>(c)));
        group.clear();
      }
    }
    if (!group.empty() && 2 * static_cast<int>(group.size()) >= per_template)
      templates.push_back(MeanTemplate(group, static_cast<int>(c)));
  }
  return templates;
}

// Classifies `sample` into `confusion`; its best score goes to `best` when given.
void Score(const GestureSample& sample, GestureClassifier& classifier, Confusion* confusion,
           std::vector<double>* best = nullptr) {
  const int none = static_cast<int>(DefaultGestures().size());
  int predicted = none;
  GestureScores scores;
  if (!sample.normalized.empty()) {
    classifier.Classify(sample.normalized, sample.fingers, &scores);
    if (best) best->push_back(scores.score);
    for (int c = 0; c < none && scores.label; ++c)
      if (*scores.label == DefaultGestures()[c].command) predicted = c;
  }
  ++confusion->counts[sample.command][predicted];
  if (predicted != sample.command) {
    std::ostringstream miss;
    miss << sample.path << ": " << DefaultGestures()[sample.command].command << " -> "
         << (predicted == none ? "none" : DefaultGestures()[predicted].command) << " (r "
         << std::fixed << std::setprecision(3) << scores.score << ")";
    confusion->misses.push_back(miss.str());
  }
}

Confusion EmptyConfusion() {
  const size_t n = DefaultGestures().size();
  Confusion confusion;
  confusion.counts.assign(n, std::vector<int>(n + 1, 0));
  return confusion;
}

}  // namespace

const std::vector<DefaultGesture>& DefaultGestures() {
  static const std::vector<DefaultGesture> gestures = {
      {"zoom_in", 5}, {"zoom_out", 0}, {"rotate_x", 1}, {"rotate_y", 2}, {"rotate_z", 3}};
  return gestures;
}

std::vector<GestureSample> LoadGestureSamples(const std::string& root,
                                              const HandFeatureParams& features,
                                              const HandTemplateParams& normalizer_params) {
  HandFeatureExtractor extractor(features);
  HandNormalizer normalizer(normalizer_params);
  std::vector<GestureSample> samples;
  std::vector<Hand> hands;
  for (size_t c = 0; c < DefaultGestures().size(); ++c) {
    const std::filesystem::path dir =
        std::filesystem::path(root) / std::to_string(DefaultGestures()[c].digit);
    if (!std::filesystem::is_directory(dir))
      throw InputError(dir.string() + ": no such photo directory");
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& path : files) {
      GestureSample sample{path, static_cast<int>(c), {}, -1};
      const cv::Mat image = LoadBgrImage(path);
      extractor.Process(image, &hands);
      const Hand* hand = GestureHand(hands);
      if (!PoorSegmentation(hand, image.size())) {
        normalizer.Process(*hand, image, &sample.normalized);
        sample.fingers = static_cast<int>(hand->fingertips.size());
      }
      samples.push_back(std::move(sample));
    }
  }
  return samples;
}

cv::Mat SampleMosaic(const std::vector<GestureSample>& samples) {
  constexpr int kColumns = 16;
  int size = 1, most = 1;
  std::vector<int> per_command(DefaultGestures().size(), 0);
  for (const GestureSample& s : samples) {
    if (!s.normalized.empty()) size = s.normalized.rows;
    most = std::max(most, ++per_command[s.command]);
  }
  const int lines = (most + kColumns - 1) / kColumns;  // per command
  cv::Mat mosaic = cv::Mat::zeros(size * lines * static_cast<int>(per_command.size()),
                                  size * kColumns, CV_8UC1);
  std::fill(per_command.begin(), per_command.end(), 0);
  for (const GestureSample& s : samples) {
    const int k = per_command[s.command]++;
    const cv::Rect cell(size * (k % kColumns), size * (lines * s.command + k / kColumns), size,
                        size);
    if (!s.normalized.empty()) s.normalized.convertTo(mosaic(cell), CV_8U, 255);
  }
  return mosaic;
}

int Confusion::correct() const {
  int n = 0;
  for (size_t c = 0; c < counts.size(); ++c) n += counts[c][c];
  return n;
}

int Confusion::total() const {
  int n = 0;
  for (const auto& row : counts)
    for (int v : row) n += v;
  return n;
}

std::string Confusion::Table() const {
  std::ostringstream out;
  out << std::setw(10) << "true \\ got";
  for (const DefaultGesture& g : DefaultGestures()) out << std::setw(10) << g.command;
  out << std::setw(10) << "none" << std::setw(10) << "correct" << "\n";
  for (size_t c = 0; c < counts.size(); ++c) {
    out << std::setw(10) << DefaultGestures()[c].command;
    int row_total = 0;
    for (int v : counts[c]) out << std::setw(10) << v, row_total += v;
    out << std::setw(7) << counts[c][c] << "/" << row_total << "\n";
  }
  out << "all: " << correct() << "/" << total() << " = " << std::fixed << std::setprecision(3)
      << rate() << "\n";
  return out.str();
}

Confusion PaperProtocol(const std::vector<GestureSample>& samples, int per_template,
                        const GestureClassifierParams& params) {
  std::vector<int> seen(DefaultGestures().size(), 0);
  std::vector<bool> is_template(samples.size(), false);
  for (size_t i = 0; i < samples.size(); ++i)
    is_template[i] = seen[samples[i].command]++ < per_template;
  GestureClassifier classifier(
      params, MakeTemplates(samples, per_template, per_template,
                            [&](size_t i) { return static_cast<bool>(is_template[i]); }));
  Confusion confusion = EmptyConfusion();
  for (size_t i = 0; i < samples.size(); ++i)
    if (!is_template[i]) Score(samples[i], classifier, &confusion);
  return confusion;
}

Confusion LeaveOneOut(const std::vector<GestureSample>& samples, int per_template,
                      const GestureClassifierParams& params) {
  Confusion confusion = EmptyConfusion();
  for (size_t held = 0; held < samples.size(); ++held) {
    GestureClassifier classifier(
        params, MakeTemplates(samples, per_template, static_cast<int>(samples.size()),
                              [&](size_t i) { return i != held; }));
    Score(samples[held], classifier, &confusion);
  }
  return confusion;
}

SynthGestureResult SynthGestureProtocol(const HandFeatureParams& features,
                                        const HandTemplateParams& normalizer_params,
                                        const GestureClassifierParams& classifier_params,
                                        const std::vector<std::string>& backgrounds,
                                        int template_runs, int per_template, int test_runs,
                                        int test_frames) {
  HandFeatureExtractor extractor(features);
  HandNormalizer normalizer(normalizer_params);
  std::vector<Hand> hands;
  cv::Mat bgr, mask;
  FrameTruth truth;
  SynthParams params;
  params.backgrounds = backgrounds;
  // The gesture image of one frame, as record-templates and classify make it.
  auto sample = [&](int command, GestureSample* s) {
    extractor.Process(bgr, &hands);
    const Hand* hand = GestureHand(hands);
    s->command = command;
    s->normalized.release();
    s->fingers = -1;
    if (PoorSegmentation(hand, bgr.size())) return;
    normalizer.Process(*hand, bgr, &s->normalized);
    s->fingers = static_cast<int>(hand->fingertips.size());
  };

  std::vector<GestureSample> recorded;
  for (size_t c = 0; c < DefaultGestures().size(); ++c) {
    params.gesture = DefaultGestures()[c].command;
    for (int run = 0; run < template_runs; ++run) {
      SceneGenerator generator(params, 1000 + run);
      for (int f = 0; f < per_template; ++f) {
        generator.Render(5 * f, &bgr, &mask, &truth);  // a sixth of a second apart
        GestureSample s;
        sample(static_cast<int>(c), &s);
        s.path = params.gesture + " run " + std::to_string(run);
        recorded.push_back(std::move(s));
      }
    }
  }
  GestureClassifier classifier(classifier_params,
                               MakeTemplates(recorded, per_template,
                                             static_cast<int>(recorded.size()),
                                             [](size_t) { return true; }));

  SynthGestureResult result;
  result.confusion = EmptyConfusion();
  GestureScores scores;
  GestureSample s;
  for (size_t c = 0; c < DefaultGestures().size(); ++c) {
    params.gesture = DefaultGestures()[c].command;
    for (int run = 0; run < test_runs; ++run) {
      SceneGenerator generator(params, 5000 + run);
      for (int f = 0; f < test_frames; ++f) {
        generator.Render(f, &bgr, &mask, &truth);
        sample(static_cast<int>(c), &s);
        s.path = params.gesture + " seed " + std::to_string(5000 + run) + " frame " +
                 std::to_string(f);
        Score(s, classifier, &result.confusion, &result.gesture_scores);
      }
    }
  }
  params.gesture = "none";
  for (int run = 0; run < test_runs; ++run) {
    SceneGenerator generator(params, 5000 + run);
    GestureDebouncer debouncer(classifier_params.debounce_frames);
    for (int f = 0; f < test_frames; ++f) {
      generator.Render(f, &bgr, &mask, &truth);
      sample(0, &s);
      scores = GestureScores{};
      if (!s.normalized.empty()) {
        classifier.Classify(s.normalized, s.fingers, &scores);
        result.none_scores.push_back(scores.score);
      }
      debouncer.Process(scores.label);
      ++result.none_frames;
      result.none_labelled += scores.label.has_value();
      result.none_commanded += debouncer.active().has_value();
    }
  }
  // No hand: crops of the background photos, the frame size the generator uses.
  cv::RNG rng(77);
  const int empty_per_photo = std::max(1, test_runs * test_frames / int(backgrounds.size()));
  for (const std::string& path : backgrounds) {
    const cv::Mat photo = LoadBgrImage(path);
    for (int k = 0; k < empty_per_photo; ++k) {
      const double zoom = rng.uniform(1.0, 2.0);
      const int w = std::max(32, std::min(photo.cols, cvRound(photo.cols / zoom)));
      const int h = std::min(photo.rows, w * params.height / params.width);
      const cv::Rect rect(rng.uniform(0, photo.cols - w + 1), rng.uniform(0, photo.rows - h + 1),
                          w, h);
      cv::resize(photo(rect), bgr, cv::Size(params.width, params.height));
      sample(0, &s);
      scores = GestureScores{};
      if (!s.normalized.empty()) classifier.Classify(s.normalized, s.fingers, &scores);
      ++result.empty_frames;
      result.empty_labelled += scores.label.has_value();
    }
  }
  return result;
}

}  // namespace handar
