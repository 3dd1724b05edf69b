// `handar replay (--video F | --images DIR) [--thermal DIR] --out DIR`: the whole AR
// pipeline over a recording, offline: DIR/replay.mp4 (the annotated frames) and
// DIR/events.jsonl, with a summary on stdout.
#include <iostream>

#include "app/ar_session.h"
#include "app/cli_common.h"
#include "app/frame_inputs.h"

namespace handar {
namespace {

struct ReplayOptions {
  std::string images, video, thermal, out;
  ArInputs inputs;
};

int RunReplay(const ReplayOptions& options, const Config& config) {
  const auto source = OpenRecording(options.images, options.video);
  const ReplayOutcome outcome =
      RunReplayLoop(*source, options.thermal, options.inputs, config, options.out, "replay.mp4");
  PrintReplaySummary(outcome, std::cout);
  ThrowIfEndedEarly(outcome, source->Name());
  return 0;
}

}  // namespace

void AddReplayCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* command = AddCommand(
      app, "replay", "the AR pipeline over a recording: annotated MP4 + events.jsonl", common,
      exit_code, [options](const Config& config) { return RunReplay(*options, config); });
  command->add_option("--images", options->images, "folder of frames, sorted by name (30 fps)");
  command->add_option("--video", options->video, "video file");
  command->add_option("--thermal", options->thermal,
                      "thermal sequence folder, aligned to the frames by timestamps");
  command->add_option("--out", options->out, "output folder")->required();
  AddArInputOptions(command, &options->inputs);
}

}  // namespace handar
