// `handar detect`: hand features of still images, one JSON line (or one summary line)
// per image. A bad image gets its error line and the others still run; the exit code
// is then 2.
#include <chrono>
#include <iostream>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "app/pose_pipeline.h"

namespace handar {
namespace {

struct DetectOptions {
  bool json = false;
  std::vector<std::string> images;
  std::string intrinsics, hand_model;  // with intrinsics: the marker hand's pose too
};

void PrintDetectSummary(const std::string& path, const std::vector<Hand>& hands, double ms) {
  std::cout << path << ": " << hands.size() << " hand(s)";
  for (const Hand& hand : hands)
    std::cout << "; " << HandSideName(hand.side) << " hand, " << ExtendedFingers(hand)
              << " finger(s) extended, palm at (" << RoundTo(hand.palm_center.x, 0.1) << ", "
              << RoundTo(hand.palm_center.y, 0.1) << ")";
  std::cout << " [" << RoundTo(ms, 0.01) << " ms]\n";
}

int RunDetect(const DetectOptions& options, const Config& config) {
  HandFeatureExtractor extractor(config.features);
  std::unique_ptr<MarkerPosePipeline> pose;
  if (!options.intrinsics.empty())
    pose = std::make_unique<MarkerPosePipeline>(config, LoadHandModel(options.hand_model),
                                                ReadCameraModel(options.intrinsics),
                                                /*track=*/false);
  std::vector<Hand> hands;
  return ForEachImage(options.images, [&](const std::string& path, const cv::Mat& image) {
    const auto start = std::chrono::steady_clock::now();
    if (pose) {
      pose->Process(image, 0, path);
      hands = pose->hands();
    } else {
      extractor.Process(image, &hands);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (options.json) {
      nlohmann::ordered_json line = {{"image", path},
                                     {"width", image.cols},
                                     {"height", image.rows},
                                     {"ms", RoundTo(ms, 0.001)},
                                     {"hands", nlohmann::ordered_json::array()}};
      for (const Hand& hand : hands) line["hands"].push_back(HandJson(hand));
      if (pose) {
        line["pose"] = PoseJson(0, 0, pose->pose(), pose->marker_hand());
        line["pose"].erase("frame");
        line["pose"].erase("t");
      }
      std::cout << line.dump() << "\n";
    } else {
      PrintDetectSummary(path, hands, ms);
    }
  });
}

}  // namespace

void AddDetectCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<DetectOptions>();
  CLI::App* command = AddCommand(
      app, "detect", "hand features (palm, fingertips, side) per image", common, exit_code,
      [options](const Config& config) { return RunDetect(*options, config); });
  command->add_flag("--json", options->json, "one JSON line per image instead of a summary");
  command->add_option("--intrinsics", options->intrinsics,
                      "camera file: adds the marker hand's \"pose\" to each JSON line");
  AddHandModelOption(command, &options->hand_model);
  command->add_option("images", options->images, "image files")->required();
}

}  // namespace handar
