#include "app/live_recording.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace handar {

namespace {
constexpr int kThumbnailPx = 96;  // the template's side in the HUD
}  // namespace

void LiveGestureRecording::Start(double t) {
  phase_ = Phase::kCountdown;
  started_t_ = t;
  taken_ = 0;
  made_.clear();
  group_ = TemplateAverager();
}

std::vector<GestureTemplate> LiveGestureRecording::Process(const ArPipeline& pipeline,
                                                           const cv::Size& frame, double t) {
  char line[160];
  const std::string& name = params_.name;
  if (phase_ == Phase::kIdle) {
    if (thumbnail_.empty()) return {};  // nothing recorded yet
    // The recorded command's score on this frame, as the classifier sees it now.
    double score = -1;
    for (const auto& [command, r] : pipeline.gesture_scores().by_command)
      if (command == name) score = r;
    if (score > -1)
      std::snprintf(line, sizeof line, "recorded %s: r = %.2f now", name.c_str(), score);
    else
      std::snprintf(line, sizeof line, "recorded %s: no gesture hand", name.c_str());
    status_ = line;
    return {};
  }
  if (phase_ == Phase::kCountdown) {
    const double left = params_.countdown_s - (t - started_t_);
    if (left > 0) {
      std::snprintf(line, sizeof line, "recording %s in %.0f s: show the gesture", name.c_str(),
                    std::ceil(left));
      status_ = line;
      return {};
    }
    phase_ = Phase::kTaking;
    started_t_ = t;
  }
  // Taking frames: the gesture hand, when its segmentation is good enough for a template.
  const Hand* hand = pipeline.gesture_hand();
  std::optional<std::string> why;
  if (!hand || pipeline.gesture_input().normalized.empty())
    why = "no gesture hand";
  else
    why = PoorSegmentation(hand, frame);
  if (!why) {
    group_.Add(pipeline.gesture_input());
    ++taken_;
    if (group_.frames() == params_.per_template) {
      made_.push_back(group_.Make(name));
      group_ = TemplateAverager();
    }
  }
  if (taken_ >= params_.frames) {
    // A last short group counts when it holds at least half a template's frames.
    if (2 * group_.frames() >= params_.per_template) made_.push_back(group_.Make(name));
    phase_ = Phase::kIdle;
    if (!made_.empty()) {
      cv::Mat grey, scaled;
      made_.back().image.convertTo(grey, CV_8U, 255);
      cv::resize(grey, scaled, cv::Size(kThumbnailPx, kThumbnailPx), 0, 0, cv::INTER_NEAREST);
      cv::cvtColor(scaled, thumbnail_, cv::COLOR_GRAY2BGR);
      cv::rectangle(thumbnail_, cv::Rect(0, 0, kThumbnailPx, kThumbnailPx),
                    cv::Scalar(255, 255, 255), 1);
    }
    std::snprintf(line, sizeof line, "recorded %s: %zu template(s)", name.c_str(), made_.size());
    status_ = line;
    return std::move(made_);
  }
  if (t - started_t_ > params_.give_up_s) {
    phase_ = Phase::kIdle;
    std::snprintf(line, sizeof line, "recording %s stopped: %d of %d usable frames in %.0f s",
                  name.c_str(), taken_, params_.frames, params_.give_up_s);
    status_ = line;
    made_.clear();
    return {};
  }
  std::snprintf(line, sizeof line, "recording %s: %d/%d%s%s", name.c_str(), taken_,
                params_.frames, why ? ", " : "", why ? why->c_str() : "");
  status_ = line;
  return {};
}

void LiveGestureRecording::DrawThumbnail(cv::Mat* bgr) const {
  if (thumbnail_.empty() || bgr->cols < kThumbnailPx + 8 || bgr->rows < kThumbnailPx + 8) return;
  thumbnail_.copyTo((*bgr)(cv::Rect(bgr->cols - kThumbnailPx - 4, 4, kThumbnailPx, kThumbnailPx)));
}

}  // namespace handar
