#include "bench/gesture_eval.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "gesture/gesture_hand.h"
#include "io/image_io.h"
#include "synth/scene_generator.h"

namespace handar {
namespace {

GestureTemplate MeanTemplate(const std::vector<const GestureSample*>& group, int command) {
  TemplateAverager averager;
  for (const GestureSample* s : group) averager.Add(s->input);
  const std::string name = command < 0 ? kNoGestureName : DefaultGestures()[command].command;
  return averager.Make(name, name);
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
      if (s.command != static_cast<int>(c) || s.input.normalized.empty() || !take(i)) continue;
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

// Rejection templates from the no-command photos that `take` accepts: `per_template` at a
// time within each digit's directory (`max_per_digit` at most), a short last group kept
// when it has at least half as many.
std::vector<GestureTemplate> MakeNoneTemplates(const std::vector<GestureSample>& none,
                                               int per_template, int max_per_digit,
                                               const std::function<bool(size_t)>& take) {
  std::vector<GestureTemplate> templates;
  std::vector<const GestureSample*> group;
  int used = 0;
  auto flush = [&](bool whole_only) {
    if (!group.empty() && (!whole_only || 2 * static_cast<int>(group.size()) >= per_template))
      templates.push_back(MeanTemplate(group, -1));
    group.clear();
  };
  for (size_t i = 0; i < none.size(); ++i) {
    const bool new_digit = i == 0 || std::filesystem::path(none[i].path).parent_path() !=
                                         std::filesystem::path(none[i - 1].path).parent_path();
    if (new_digit) flush(true), used = 0;
    if (none[i].input.normalized.empty() || !take(i) || used >= max_per_digit) continue;
    group.push_back(&none[i]);
    ++used;
    if (static_cast<int>(group.size()) == per_template) flush(false);
  }
  flush(true);
  return templates;
}

// A no-command photo: counted, and as labelled when it gets a command.
void ScoreNone(const GestureSample& sample, GestureClassifier& classifier, Confusion* confusion) {
  ++confusion->none_total;
  if (sample.input.normalized.empty()) return;
  GestureScores scores;
  classifier.Classify(sample.input, &scores);
  if (!scores.label) return;
  ++confusion->none_labelled;
  confusion->misses.push_back(sample.path + ": none -> " + *scores.label);
}

// Classifies `sample` into `confusion`, through `smoother` when given (a frame of a
// sequence); its best score goes to `best` when given.
void Score(const GestureSample& sample, GestureClassifier& classifier, Confusion* confusion,
           std::vector<double>* best = nullptr, GestureSmoother* smoother = nullptr) {
  const int none = static_cast<int>(DefaultGestures().size());
  int predicted = none;
  GestureScores scores;
  classifier.Classify(sample.input, &scores);
  if (smoother) smoother->Process(&scores);
  if (!sample.input.normalized.empty()) {
    if (best) best->push_back(scores.score);
    for (int c = 0; c < none && scores.label; ++c)
      if (*scores.label == DefaultGestures()[c].command) predicted = c;
  }
  ++confusion->counts[sample.command][predicted];
  if (predicted != sample.command) {
    std::ostringstream miss;
    miss << sample.path << ": " << DefaultGestures()[sample.command].command << " -> "
         << (predicted == none ? "none" : DefaultGestures()[predicted].command) << " (r "
         << std::fixed << std::setprecision(3) << scores.score;
    for (const auto& [name, r] : scores.by_command)  // the true command's score, and none's
      if (name == DefaultGestures()[sample.command].command)
        miss << "; " << name << " " << r << ", none " << scores.none_score;
    miss << ")";
    confusion->misses.push_back(miss.str());
  }
}

// The extended fingers of the frame's hand by the generator's truth (-1: no hand).
int TrueFingers(const FrameTruth& truth) {
  if (truth.hands.empty()) return -1;
  return static_cast<int>(
      std::count(truth.hands[0].extended.begin(), truth.hands[0].extended.end(), true));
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

namespace {

// The photos under root/<digit>/ for each of `digits`, sorted by name, as command
// `commands[k]` (or -1 when `commands` is empty).
std::vector<GestureSample> LoadDigits(const std::string& root, const std::vector<int>& digits,
                                      const std::vector<int>& commands,
                                      const HandFeatureParams& features,
                                      const HandTemplateParams& normalizer_params) {
  HandFeatureExtractor extractor(features);
  HandNormalizer normalizer(normalizer_params);
  std::vector<GestureSample> samples;
  std::vector<Hand> hands;
  for (size_t c = 0; c < digits.size(); ++c) {
    const std::filesystem::path dir = std::filesystem::path(root) / std::to_string(digits[c]);
    if (!std::filesystem::is_directory(dir))
      throw InputError(dir.string() + ": no such photo directory");
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    for (const std::string& path : files) {
      GestureSample sample{path, commands.empty() ? -1 : commands[c], {}};
      const cv::Mat image = LoadBgrImage(path);
      extractor.Process(image, &hands);
      MakeGestureInput(hands, image, &normalizer, &sample.input);
      samples.push_back(std::move(sample));
    }
  }
  return samples;
}

}  // namespace

std::vector<GestureSample> LoadGestureSamples(const std::string& root,
                                              const HandFeatureParams& features,
                                              const HandTemplateParams& normalizer_params) {
  std::vector<int> digits, commands;
  for (size_t c = 0; c < DefaultGestures().size(); ++c)
    digits.push_back(DefaultGestures()[c].digit), commands.push_back(static_cast<int>(c));
  return LoadDigits(root, digits, commands, features, normalizer_params);
}

std::vector<GestureSample> LoadNoCommandSamples(const std::string& root,
                                                const HandFeatureParams& features,
                                                const HandTemplateParams& normalizer_params) {
  return LoadDigits(root, {4, 6, 7, 8, 9}, {}, features, normalizer_params);
}

cv::Mat SampleMosaic(const std::vector<GestureSample>& samples) {
  constexpr int kColumns = 16;
  int size = 1, most = 1;
  std::vector<int> per_command(DefaultGestures().size(), 0);
  for (const GestureSample& s : samples) {
    if (!s.input.normalized.empty()) size = s.input.normalized.rows;
    most = std::max(most, ++per_command[s.command]);
  }
  const int lines = (most + kColumns - 1) / kColumns;  // per command
  cv::Mat mosaic =
      cv::Mat::zeros(size * lines * static_cast<int>(per_command.size()), size * kColumns, CV_8UC1);
  std::fill(per_command.begin(), per_command.end(), 0);
  for (const GestureSample& s : samples) {
    const int k = per_command[s.command]++;
    const cv::Rect cell(size * (k % kColumns), size * (lines * s.command + k / kColumns), size,
                        size);
    if (!s.input.normalized.empty()) s.input.normalized.convertTo(mosaic(cell), CV_8U, 255);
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
  out << std::setw(10) << "none" << std::setw(10) << "correct"
      << "\n";
  for (size_t c = 0; c < counts.size(); ++c) {
    out << std::setw(10) << DefaultGestures()[c].command;
    int row_total = 0;
    for (int v : counts[c]) out << std::setw(10) << v, row_total += v;
    out << std::setw(7) << counts[c][c] << "/" << row_total << "\n";
  }
  out << "all: " << correct() << "/" << total() << " = " << std::fixed << std::setprecision(3)
      << rate() << "\n";
  if (none_total)
    out << "no-command photos (digits 4, 6-9) given a command: " << none_labelled << "/"
        << none_total << "\n";
  return out.str();
}

Confusion PaperProtocol(const std::vector<GestureSample>& samples, int per_template,
                        const GestureClassifierParams& params,
                        const std::vector<GestureSample>& none) {
  std::vector<int> seen(DefaultGestures().size(), 0);
  std::vector<bool> is_template(samples.size(), false);
  for (size_t i = 0; i < samples.size(); ++i)
    is_template[i] = seen[samples[i].command]++ < per_template;
  std::vector<GestureTemplate> templates =
      MakeTemplates(samples, per_template, per_template,
                    [&](size_t i) { return static_cast<bool>(is_template[i]); });
  const std::vector<GestureTemplate> rejection =
      MakeNoneTemplates(none, per_template, per_template, [](size_t) { return true; });
  templates.insert(templates.end(), rejection.begin(), rejection.end());
  GestureClassifier classifier(params, templates);
  Confusion confusion = EmptyConfusion();
  for (size_t i = 0; i < samples.size(); ++i)
    if (!is_template[i]) Score(samples[i], classifier, &confusion);
  // The photos past each digit's first per_template were not in a template.
  for (size_t i = 0, in_digit = 0; i < none.size(); ++i) {
    in_digit = i > 0 && std::filesystem::path(none[i].path).parent_path() ==
                            std::filesystem::path(none[i - 1].path).parent_path()
                   ? in_digit + 1
                   : 0;
    if (static_cast<int>(in_digit) >= per_template) ScoreNone(none[i], classifier, &confusion);
  }
  return confusion;
}

Confusion LeaveOneOut(const std::vector<GestureSample>& samples, int per_template,
                      const GestureClassifierParams& params,
                      const std::vector<GestureSample>& none) {
  Confusion confusion = EmptyConfusion();
  const int all = static_cast<int>(samples.size() + none.size());
  // Held out: index `held` among samples then none (the other index matches nothing).
  auto classifier_without = [&](size_t held_sample, size_t held_none) {
    std::vector<GestureTemplate> templates =
        MakeTemplates(samples, per_template, all, [&](size_t i) { return i != held_sample; });
    const std::vector<GestureTemplate> rejection =
        MakeNoneTemplates(none, per_template, all, [&](size_t i) { return i != held_none; });
    templates.insert(templates.end(), rejection.begin(), rejection.end());
    return GestureClassifier(params, templates);
  };
  for (size_t held = 0; held < samples.size(); ++held) {
    GestureClassifier classifier = classifier_without(held, none.size());
    Score(samples[held], classifier, &confusion);
  }
  for (size_t held = 0; held < none.size(); ++held) {
    GestureClassifier classifier = classifier_without(samples.size(), held);
    ScoreNone(none[held], classifier, &confusion);
  }
  return confusion;
}

SynthGestureResult SynthGestureProtocol(const HandFeatureParams& features,
                                        const HandTemplateParams& normalizer_params,
                                        const GestureClassifierParams& classifier_params,
                                        const SynthGestureSetup& setup) {
  HandFeatureExtractor extractor(features);
  HandNormalizer normalizer(normalizer_params);
  std::vector<Hand> hands;
  cv::Mat bgr, mask;
  FrameTruth truth;
  SynthParams params;
  params.backgrounds = setup.backgrounds;
  // The gesture input of one frame, as record-templates and classify make it.
  auto sample = [&](int command, GestureSample* s) {
    extractor.Process(bgr, &hands);
    s->command = command;
    MakeGestureInput(hands, bgr, &normalizer, &s->input);
  };

  std::vector<GestureSample> recorded;
  for (size_t c = 0; c < DefaultGestures().size(); ++c) {
    params.gesture = DefaultGestures()[c].command;
    for (int run = 0; run < setup.template_runs; ++run) {
      SceneGenerator generator(params, setup.template_seed + run);
      for (int f = 0; f < setup.per_template; ++f) {
        generator.Render(5 * f, &bgr, &mask, &truth);  // a sixth of a second apart
        GestureSample s;
        sample(static_cast<int>(c), &s);
        s.path = params.gesture + " run " + std::to_string(run);
        recorded.push_back(std::move(s));
      }
    }
  }
  std::vector<GestureTemplate> templates = MakeTemplates(
      recorded, setup.per_template, static_cast<int>(recorded.size()), [](size_t) { return true; });
  SynthGestureResult result;
  // Rejection templates: frames a sixth of a second apart while one no-command shape is
  // held (the generator labels a shape once its blend from the last one is done).
  params.gesture = "none";
  for (int run = 0; run < setup.none_template_runs; ++run) {
    SceneGenerator generator(params, setup.template_seed + run);
    std::vector<GestureSample> group;
    std::string shape;
    for (int f = 0; f < 360; f += 5) {
      generator.Render(f, &bgr, &mask, &truth);
      const bool settled =
          !truth.hands.empty() && truth.hands[0].pose == shape && std::fmod(truth.t, 1.5) >= 0.35;
      if (!truth.hands.empty()) shape = truth.hands[0].pose;
      if (!settled) group.clear();
      if (!settled) continue;
      GestureSample s;
      sample(-1, &s);
      if (s.input.normalized.empty()) continue;
      group.push_back(std::move(s));
      if (static_cast<int>(group.size()) < setup.per_template) continue;
      std::vector<const GestureSample*> members;
      for (const GestureSample& g : group) members.push_back(&g);
      templates.push_back(MeanTemplate(members, -1));
      ++result.none_templates;
      group.clear();
    }
  }
  GestureClassifier classifier(classifier_params, templates);
  result.templates = templates;

  result.confusion = EmptyConfusion();
  GestureScores scores;
  GestureSample s;
  for (size_t c = 0; c < DefaultGestures().size(); ++c) {
    params.gesture = DefaultGestures()[c].command;
    for (int run = 0; run < setup.test_runs; ++run) {
      SceneGenerator generator(params, setup.test_seed + run);
      GestureSmoother smoother(classifier_params);
      for (int f = 0; f < setup.test_frames; ++f) {
        generator.Render(f, &bgr, &mask, &truth);
        sample(static_cast<int>(c), &s);
        s.path = params.gesture + " seed " + std::to_string(setup.test_seed + run) + " frame " +
                 std::to_string(f) + " fingers " + std::to_string(s.input.fingers) + "/" +
                 std::to_string(TrueFingers(truth)) + " thumb " + std::to_string(s.input.thumb);
        const size_t missed = result.confusion.misses.size();
        Score(s, classifier, &result.confusion, &result.gesture_scores, &smoother);
        result.skin_tone_of_seed[setup.test_seed + run] = truth.skin_tone;
        auto& [correct, frames] = result.gesture_by_seed[setup.test_seed + run];
        ++frames;
        correct += result.confusion.misses.size() == missed;
        if (result.confusion.misses.size() != missed)
          result.miss_images.push_back(s.input.normalized.clone());
      }
    }
  }
  params.gesture = "none";
  std::map<std::string, std::pair<int, int>> by_shape;
  for (int run = 0; run < setup.none_test_runs; ++run) {
    SceneGenerator generator(params, setup.test_seed + run);
    GestureSmoother smoother(classifier_params);
    GestureDebouncer debouncer(classifier_params);
    for (int f = 0; f < setup.none_test_frames; ++f) {
      generator.Render(f, &bgr, &mask, &truth);
      sample(-1, &s);
      classifier.Classify(s.input, &scores);
      smoother.Process(&scores);
      if (!s.input.normalized.empty()) result.none_scores.push_back(scores.score);
      debouncer.Process(scores.label, scores.frame_label);
      const std::string shape = truth.hands.empty() ? "out of view" : truth.hands[0].pose;
      const bool commanded = debouncer.active().has_value();
      ++result.none_frames;
      result.none_labelled += scores.label.has_value();
      result.none_commanded += commanded;
      ++by_shape[shape].second;
      by_shape[shape].first += commanded;
      ++result.none_by_seed[setup.test_seed + run].second;
      result.none_by_seed[setup.test_seed + run].first += commanded;
      if (commanded) {
        std::ostringstream miss;
        miss << shape << " seed " << setup.test_seed + run << " frame " << f << ": "
             << *debouncer.active() << " (r " << std::fixed << std::setprecision(3) << scores.score
             << ")";
        result.none_misses.push_back(miss.str());
      }
    }
  }
  result.none_by_shape.assign(by_shape.begin(), by_shape.end());
  // No hand: crops of the background photos, the frame size the generator uses.
  cv::RNG rng(77);
  const int empty_per_photo =
      std::max(1, setup.none_test_runs * setup.none_test_frames / int(setup.backgrounds.size()));
  for (const std::string& path : setup.backgrounds) {
    const cv::Mat photo = LoadBgrImage(path);
    for (int k = 0; k < empty_per_photo; ++k) {
      const double zoom = rng.uniform(1.0, 2.0);
      const int w = std::max(32, std::min(photo.cols, cvRound(photo.cols / zoom)));
      const int h = std::min(photo.rows, w * params.height / params.width);
      const cv::Rect rect(rng.uniform(0, photo.cols - w + 1), rng.uniform(0, photo.rows - h + 1), w,
                          h);
      cv::resize(photo(rect), bgr, cv::Size(params.width, params.height));
      sample(-1, &s);
      classifier.Classify(s.input, &scores);
      ++result.empty_frames;
      result.empty_labelled += scores.label.has_value();
    }
  }
  return result;
}

}  // namespace handar
