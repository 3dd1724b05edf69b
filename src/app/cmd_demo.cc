// `handar demo [--camera DEV] [--out DIR]` (what `make demo` runs): live with a camera
// given or found, else the bundled demo input (assets/demo: a two-hand sequence and its
// thermal sequence with touches on a number pad) replayed; in a window when a display
// exists, else headless. Writes DIR/demo.mp4 and DIR/events.jsonl and prints a summary.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/ar_session.h"
#include "app/cli_common.h"
#include "app/live_loop.h"
#include "core/paths.h"
#include "io/image_folder_source.h"

namespace handar {
namespace {

struct DemoOptions {
  std::string camera, out = "demo-output", input;
  bool headless = false;
  int64_t frames = 0;
};

int RunDemo(const DemoOptions& options, const Config& config) {
  const std::string input = options.input.empty() ? DataPath("assets/demo") : options.input;
  LiveOptions live;
  live.camera = options.camera.empty() ? FindCamera() : options.camera;
  live.out = options.out;
  live.record = true;
  live.video_name = "demo.mp4";
  live.headless = options.headless;
  live.max_frames = options.frames;
  ReplayOutcome outcome;
  std::cout << "demo: " << GestureStoreNote(live.inputs) << "\n";
  if (!live.camera.empty()) {
    std::cout << "demo: live from " << live.camera << " (q or Esc quits)\n";
    outcome = RunLive(live, config);
  } else {
    std::cout << "demo: no camera found; replaying the bundled input " << input << "\n";
    live.camera = input + "/frames";
    live.thermal = input + "/thermal";
    live.inputs.intrinsics = input + "/intrinsics.yml";
    live.inputs.widgets = input + "/widgets.json";
    // The pad's place in the camera image (the demo's simulated rig), when the input has it.
    if (std::filesystem::is_regular_file(input + "/surface.yml"))
      live.inputs.surface = input + "/surface.yml";
    if (!options.headless && HasDisplay()) {
      outcome = RunLive(live, config);
    } else {
      ImageFolderSource source(live.camera);
      outcome = RunReplayLoop(source, live.thermal, live.inputs, config, options.out, "demo.mp4");
    }
  }
  PrintReplaySummary(outcome, std::cout);
  ThrowIfEndedEarly(outcome, live.camera);
  return 0;
}

}  // namespace

void AddDemoCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<DemoOptions>();
  CLI::App* command = AddCommand(
      app, "demo", "the main job: live with a camera, else the bundled demo input", common,
      exit_code, [options](const Config& config) { return RunDemo(*options, config); });
  command->add_option("--camera", options->camera, "camera device (default: the first found)");
  command->add_option("--out", options->out, "output folder (default demo-output)");
  command->add_option("--input", options->input,
                      "demo input folder (frames/, thermal/, intrinsics.yml, widgets.json, surface.yml; "
                      "default assets/demo)");
  command->add_flag("--headless", options->headless, "no window even with a display");
  command->add_option("--frames", options->frames, "live: stop after this many frames");
}

}  // namespace handar
