#include "app/ar_pipeline.h"

namespace handar {

RecordedThermalFeed::RecordedThermalFeed(std::unique_ptr<FrameSource> source)
    : source_(std::move(source)) {}

bool RecordedThermalFeed::Next(double up_to_t, Frame* frame) {
  if (!has_ahead_ && !ended_) {
    has_ahead_ = source_->Read(ahead_);
    ended_ = !has_ahead_;
    if (has_ahead_ && !first_t_) first_t_ = ahead_.t;
  }
  if (!has_ahead_ || ahead_.t > up_to_t) return false;
  std::swap(*frame, ahead_);  // buffers rotate between the two frames
  has_ahead_ = false;
  return true;
}

const Hand* FindGestureHand(const std::vector<Hand>& hands, const Hand* marker) {
  const Hand* best = nullptr;
  for (const Hand& hand : hands) {
    if (&hand == marker) continue;
    if (hand.side == HandSide::kRight) return &hand;
    if (!best || hand.area > best->area) best = &hand;
  }
  return best;
}

ArPipeline::ArPipeline(const Config& config, const HandModel& hand_model, const CameraModel& camera,
                       const TemplateStore& templates, double thermal_mm_per_px)
    : pose_pipeline_(config, hand_model, camera, /*track=*/true),
      normalizer_(templates.params()),
      classifier_params_(config.classifier),
      templates_(templates.templates()),
      smoother_(config.classifier),
      debouncer_(config.classifier),
      mapper_(config.commands),
      touch_detector_(config.touch, thermal_mm_per_px) {
  if (!templates.templates().empty()) classifier_.emplace(config.classifier, templates);
}

void ArPipeline::AddTemplates(const std::vector<GestureTemplate>& more) {
  if (more.empty()) return;
  templates_.insert(templates_.end(), more.begin(), more.end());
  classifier_.emplace(classifier_params_, templates_);
  smoother_.Reset();  // the commands may have changed
}

void ArPipeline::SetSurface(const SurfaceMapping& surface) {
  surface_ = surface;
  surface_mapper_ = surface.Mapper();
}

void ArPipeline::Process(const Frame& frame) {
  frame_t_ = frame.t;
  pose_pipeline_.Process(frame.image, frame.t, "camera frame");
  ProcessGesture(frame);
  mapper_.Process(debouncer_.active(), frame.t);
  ProcessThermal(frame.t);
}

void ArPipeline::ProcessGesture(const Frame& frame) {
  gesture_hand_ = FindGestureHand(hands(), marker_hand());
  scores_.label.reset();
  scores_.frame_label.reset();
  scores_.score = 0;
  if (gesture_hand_ && classifier_) {
    GestureInputOf(*gesture_hand_, frame.image, &normalizer_, &gesture_input_);
    classifier_->Classify(gesture_input_, &scores_);
    smoother_.Process(&scores_);
  } else if (!gesture_hand_) {
    gesture_input_.normalized.release();
    smoother_.Reset();
  }
  change_ = debouncer_.Process(scores_.label, scores_.frame_label);
}

void ArPipeline::ProcessThermal(double up_to_t) {
  touches_.clear();
  presses_.clear();
  if (!thermal_) return;
  while (thermal_->Next(up_to_t, &thermal_frame_)) {
    ++thermal_frames_;
    frame_touches_.clear();
    touch_detector_.Process(thermal_frame_.image, thermal_frame_.t, thermal_frame_.index,
                            &frame_touches_);
    for (TouchEvent& touch : frame_touches_) {
      if (surface_mapper_) {
        const auto hit = surface_mapper_->MapPixel(touch.px);
        if (!hit) {  // off the surface: a touch, but no press
          touches_.push_back(touch);
          continue;
        }
        touch.surface_mm = {hit->point_mm[0], hit->point_mm[1]};
      }
      touches_.push_back(touch);
      const Widget* widget = HitTest(widgets_, touch.surface_mm);
      if (!widget) continue;
      WidgetPress press{widget->id, touch.frame, touch.t, touch.surface_mm, std::nullopt};
      if (widget->kind == "slider") press.value = SliderValue(*widget, touch.surface_mm);
      presses_.push_back(std::move(press));
    }
  }
}

}  // namespace handar
