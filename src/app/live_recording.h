// Recording a gesture from the live view (`run`: the t key, or --record-gesture NAME from
// the first frame): a countdown by frame time while the user forms the gesture, then the
// gesture hand's usable frames grouped into templates (one per `per_template` frames, as
// `record-templates --per-template` groups them), which the caller adds to the user's
// store and to the running classifier. The status line and the last template are shown
// in the view; afterwards the status gives the live score of the recorded command.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/ar_pipeline.h"
#include "gesture/template_store.h"

namespace handar {

struct LiveRecordingParams {
  std::string name = "custom";  // the command recorded
  double countdown_s = 3;       // seconds of frames before recording
  int frames = 30;              // usable frames recorded
  int per_template = 6;         // frames averaged into each template
  double give_up_s = 10;        // seconds without enough usable frames: nothing recorded
};

class LiveGestureRecording {
 public:
  explicit LiveGestureRecording(const LiveRecordingParams& params) : params_(params) {}

  // Starts the countdown at frame time `t` (again, if already recording).
  void Start(double t);
  bool recording() const { return phase_ != Phase::kIdle; }

  // After the pipeline has processed the frame of time `t`: counts down, takes the gesture
  // hand's frame when usable, and returns the templates made on the frame the recording
  // ends (empty on every other frame, and when it gives up).
  std::vector<GestureTemplate> Process(const ArPipeline& pipeline, const cv::Size& frame,
                                       double t);

  // One line for the HUD: the countdown, the frames taken, why a frame is not usable, or
  // after a recording the recorded command's score on this frame. Empty before any.
  const std::string& status() const { return status_; }
  // Draws the last template into the top right corner of `bgr` (CV_8UC3), 96 px square with
  // a white frame (made once per recording: nothing is allocated per frame); nothing
  // before the first template or when `bgr` is too small.
  void DrawThumbnail(cv::Mat* bgr) const;

 private:
  enum class Phase { kIdle, kCountdown, kTaking };
  LiveRecordingParams params_;
  Phase phase_ = Phase::kIdle;
  double started_t_ = 0;
  int taken_ = 0;
  std::vector<GestureTemplate> made_;
  TemplateAverager group_;
  std::string status_;
  cv::Mat thumbnail_;  // the last template made, as drawn (BGR); empty before
};

}  // namespace handar
