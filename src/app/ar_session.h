// What `replay`, `demo` and `run` share: the inputs of the AR pipeline given on the
// command line (camera file, hand model, templates, widgets, models, events) and the
// offline loop that runs a recording through the pipeline and the off-screen renderer
// into an annotated MP4 and events.jsonl.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "app/ar_pipeline.h"
#include "app/events.h"
#include "io/frame_source.h"
#include "io/thermal_sequence.h"

namespace handar {

struct ArInputs {
  std::string intrinsics;  // empty: a nominal camera for the frame size
  std::string hand_model, templates, widgets;
  std::string surface;  // surface file (locate-surface); empty: none
  std::vector<std::string> models;
  double model_size_mm = 90;
  std::string events;  // a further event sink: "-", a file or udp://HOST:PORT
};

// --intrinsics --hand-model --templates --widgets --surface --model --model-size-mm --events.
void AddArInputOptions(CLI::App* command, ArInputs* inputs);

// The camera file's model, checked against the frame size; without a file a nominal
// camera (60 degrees across, centred, no distortion) with a note on stderr.
CameraModel CameraForFrames(const std::string& intrinsics, cv::Size frame_size);

// Which gesture store `inputs` use and how to record one's own: the line `run` and `demo`
// print first.
std::string GestureStoreNote(const ArInputs& inputs);

// The pipeline with the inputs' hand model, templates and widgets.
std::unique_ptr<ArPipeline> MakeArPipeline(const ArInputs& inputs, const Config& config,
                                           const CameraModel& camera, double thermal_mm_per_px);

struct ReplayOutcome {
  EventCounts counts;
  std::string video, events;  // written paths
  int64_t thermal_frames = 0;
  std::string end_reason;  // non-empty when the input ended early (e.g. a truncated video)
};

// Runs `source` through the pipeline (thermal frames from `thermal_dir` when given, aligned
// by time), writing DIR/<video_name> and DIR/events.jsonl. Both are written under
// temporary names and renamed at the end, also when a bad frame stops the run (then the
// error is rethrown), so each holds every frame up to where the input stopped. A progress
// bar goes to stderr when it is a terminal.
ReplayOutcome RunReplayLoop(FrameSource& source, const std::string& thermal_dir,
                            const ArInputs& inputs, const Config& config,
                            const std::string& out_dir, const std::string& video_name);

// InputError when the thermal sequence's times [first, last] and the recording's do not
// overlap; `video_span` is [first, last] frame time, when known.
void CheckThermalOverlap(const ThermalSequenceSource& thermal, const std::string& video_name,
                         double video_first, double video_last);

}  // namespace handar

namespace handar {

// "N frames, the hand tracked in K (P %), G gestures (names), T touches, P presses (ids)"
// and the output paths, on `out`.
void PrintReplaySummary(const ReplayOutcome& outcome, std::ostream& out);

// InputError with the input's end reason (a truncated video) naming the outputs kept,
// when the input ended early.
void ThrowIfEndedEarly(const ReplayOutcome& outcome, const std::string& input);

}  // namespace handar
