// The live AR application (`run`, and `demo` with a camera): a capture thread hands the
// newest camera frame over (io/latest_frame_source.h, no growing queue), each frame goes
// through the pipeline and is drawn into a GLFW window (or off-screen without a display),
// with the HUD and the key bindings:
//   m mask   c contour   f fingertips   a axes   h HUD   n next model   r reset model
//   s screenshot   t record a gesture from the live view (app/live_recording)   q / Esc quit
// A script of keys at frame numbers ("30:m,90:q") drives the same bindings in tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "app/ar_session.h"

namespace handar {

struct LiveOptions {
  std::string camera;   // device, index, or a video file / folder read as a camera
  std::string thermal;  // thermal camera device, or a recorded sequence folder
  ArInputs inputs;
  std::string out = ".";  // screenshots; with `record`, also the MP4 and events.jsonl
  bool record = false;    // write out/<video_name> and out/events.jsonl
  std::string video_name = "run.mp4";
  std::string script;  // "FRAME:KEY,..." keys pressed after those frames
  int64_t max_frames = 0;  // stop after this many frames (0: until the input ends or q)
  std::string record_dir = "my-templates", record_name = "custom";  // the t key
  bool record_at_start = false;  // --record-gesture: record record_name from the first frame
  double record_countdown_s = 3;  // before the t key's (or --record-gesture's) frames
  bool headless = false;  // off-screen even with a display
};

// Parses a key script; InputError for a malformed one.
std::vector<std::pair<int64_t, int>> ParseKeyScript(const std::string& script);

// Runs until the input ends, q / Esc or the window closes; prints a summary line.
ReplayOutcome RunLive(const LiveOptions& options, const Config& config);

// The first /dev/video* that opens as a capture device; empty when there is none.
std::string FindCamera();

// A display to open a window on (DISPLAY or WAYLAND_DISPLAY set).
bool HasDisplay();

}  // namespace handar
