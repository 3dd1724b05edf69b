// `handar classify`: the gesture of each photo against a template store.
#include <iostream>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/template_store.h"
#include "io/image_io.h"

namespace handar {
namespace {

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
  GestureInput input;
  GestureScores scores;
  return ForEachImage(options.images, [&](const std::string& path, const cv::Mat& image) {
    extractor.Process(image, &hands);
    const auto why = MakeGestureInput(hands, image, &normalizer, &input);
    classifier.Classify(input, &scores);
    nlohmann::ordered_json line = {{"image", path}};
    line["label"] = scores.label ? nlohmann::ordered_json(*scores.label) : nullptr;
    line["score"] = RoundTo(scores.score, 0.0001);
    line["scores"] = nlohmann::ordered_json::object();
    for (const auto& [name, r] : scores.by_command) line["scores"][name] = RoundTo(r, 0.0001);
    if (scores.none_score > -1) line["none_score"] = RoundTo(scores.none_score, 0.0001);
    if (options.json) {
      std::cout << line.dump() << "\n";
    } else {
      std::cout << path << ": " << (scores.label ? *scores.label : std::string("(none)"))
                << " r=" << RoundTo(scores.score, 0.001) << (why ? " (" + *why + ")" : "") << "\n";
    }
  });
}

}  // namespace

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
