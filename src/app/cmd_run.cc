// `handar run --camera DEV [--thermal DEV] [--model GLB] [--widgets LAYOUT]`: the live AR
// application in a window (app/live_loop.h has the key bindings).
#include <iostream>

#include "app/cli_common.h"
#include "app/live_loop.h"

namespace handar {

void AddRunCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<LiveOptions>();
  auto record_gesture = std::make_shared<std::string>();
  CLI::App* command = AddCommand(
      app, "run", "live AR: the model on the left hand, gestures, touches, in a window", common,
      exit_code, [options, record_gesture](const Config& config) {
        if (!record_gesture->empty()) {
          options->record_name = *record_gesture;
          options->record_at_start = true;
        }
        RunLive(*options, config);
        return 0;
      });
  command->add_option("--camera", options->camera,
                      "camera device (/dev/videoN or N); a video file or image folder also works")
      ->required();
  command->add_option("--thermal", options->thermal,
                      "thermal camera device, or a recorded thermal sequence folder");
  AddArInputOptions(command, &options->inputs);
  command->add_option("--out", options->out, "folder for screenshots (s), and --record output");
  command->add_flag("--record", options->record, "also write OUT/run.mp4 and OUT/events.jsonl");
  command->add_option("--script", options->script,
                      "keys pressed after frame numbers, e.g. 30:m,60:s,90:q (for tests)");
  command->add_option("--frames", options->max_frames, "stop after this many frames");
  command->add_option("--record-templates", options->record_dir,
                      "template store the t key adds to (default my-templates)");
  command->add_option("--record-name", options->record_name,
                      "gesture name the t key records (default custom)");
  command->add_option("--record-gesture", *record_gesture,
                      "record this gesture from the first frame (a 3 s countdown, then 30 "
                      "usable frames, five templates) into --record-templates")
      ->excludes("--record-name");
  command->add_option("--record-countdown", options->record_countdown_s,
                      "seconds shown before a recording takes frames (default 3)")
      ->check(CLI::Range(0.0, 60.0));
  command->add_flag("--headless", options->headless, "render off-screen even with a display");
}

}  // namespace handar
