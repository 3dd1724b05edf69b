// `handar record-templates` and `handar classify`: gesture templates from photos of a
// hand, and the gesture of each photo against a template store.
#include <iostream>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/template_store.h"
#include "io/image_io.h"

namespace handar {
namespace {

struct RecordOptions {
  std::string name, out;
  std::vector<std::string> images;
};

int RunRecord(const RecordOptions& options, const Config& config) {
  TemplateStore store = TemplateStore::LoadOrEmpty(options.out, config.hand_template);
  HandFeatureExtractor extractor(config.features);
  HandNormalizer normalizer(store.params());
  std::vector<Hand> hands;
  cv::Mat normalized, sum;
  std::vector<int> finger_counts;
  int used = 0;
  for (const std::string& path : options.images) {
    const cv::Mat image = LoadBgrImage(path);
    extractor.Process(image, &hands);
    const Hand* hand = GestureHand(hands);
    if (const auto why = PoorSegmentation(hand, image.size())) {
      std::cerr << "handar: skipping " << path << ": " << *why << "\n";
      continue;
    }
    normalizer.Process(*hand, image, &normalized);
    if (sum.empty()) sum = cv::Mat::zeros(normalized.size(), CV_32F);
    sum += normalized;
    finger_counts.push_back(static_cast<int>(hand->fingertips.size()));
    ++used;
  }
  if (used == 0)
    throw InputError("no usable hand in any of the " + std::to_string(options.images.size()) +
                     " image(s)");
  const std::string file =
      store.Add(options.name, sum / used, used, TypicalFingerCount(finger_counts));
  std::cout << options.out << "/" << file << ": template '" << options.name << "' from " << used
            << " of " << options.images.size() << " image(s)\n";
  return 0;
}

struct ClassifyOptions {
  std::string templates;
  bool json = false;
  std::vector<std::string> images;
};

int RunClassify(const ClassifyOptions& options, const Config& config) {
  const TemplateStore store = TemplateStore::Load(options.templates);
  GestureClassifier classifier(config.classifier, store);
  HandFeatureExtractor extractor(config.features);
  HandNormalizer normalizer(store.params());
  std::vector<Hand> hands;
  cv::Mat normalized;
  GestureScores scores;
  return ForEachImage(options.images, [&](const std::string& path, const cv::Mat& image) {
    extractor.Process(image, &hands);
    const Hand* hand = GestureHand(hands);
    if (hand) {
      normalizer.Process(*hand, image, &normalized);
      classifier.Classify(normalized, static_cast<int>(hand->fingertips.size()), &scores);
    } else {
      scores = GestureScores{};
    }
    nlohmann::ordered_json line = {{"image", path}};
    line["label"] = scores.label ? nlohmann::ordered_json(*scores.label) : nullptr;
    line["score"] = RoundTo(scores.score, 0.0001);
    line["scores"] = nlohmann::ordered_json::object();
    for (const auto& [name, r] : scores.by_command) line["scores"][name] = RoundTo(r, 0.0001);
    if (options.json) {
      std::cout << line.dump() << "\n";
    } else {
      std::cout << path << ": " << (scores.label ? *scores.label : std::string("(none)"))
                << " r=" << RoundTo(scores.score, 0.001) << (hand ? "" : " (no hand)") << "\n";
    }
  });
}

}  // namespace

void AddRecordTemplatesCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<RecordOptions>();
  CLI::App* command = AddCommand(
      app, "record-templates", "average photos of one gesture into a template in a store", common,
      exit_code, [options](const Config& config) { return RunRecord(*options, config); });
  command->add_option("--name", options->name, "the command the gesture gives, e.g. zoom_in")
      ->required();
  command->add_option("--out", options->out, "template store directory (created if missing)")
      ->required();
  command->add_option("--images", options->images, "photos of the gesture")->required();
}

void AddClassifyCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<ClassifyOptions>();
  CLI::App* command = AddCommand(
      app, "classify", "the gesture of each image against a template store", common, exit_code,
      [options](const Config& config) { return RunClassify(*options, config); });
  command->add_option("--templates", options->templates, "template store directory")->required();
  command->add_flag("--json", options->json, "one JSON line per image instead of a summary");
  command->add_option("images", options->images, "image files")->required();
}

}  // namespace handar
