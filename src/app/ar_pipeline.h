// One frame of the whole AR application, the wiring of the data flow of docs/architecture.md in one place:
// camera frame → skin, both hands → the left (marker) hand's pose → the right hand's
// gesture (classifier, debounced) → the command mapper's model transform; thermal frames
// up to the camera frame's time → touches → widget presses. Stages keep their own
// buffers, so once the first frames have been seen a frame allocates next to nothing.
// No clock is read here: every time comes with a frame.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command_mapper.h"
#include "app/config.h"
#include "app/pose_pipeline.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/hand_template.h"
#include "gesture/template_store.h"
#include "io/frame_source.h"
#include "thermal/surface_mapper.h"
#include "thermal/touch_detector.h"
#include "thermal/widget_layout.h"

namespace handar {

// Thermal frames for the pipeline, in time order.
class ThermalFeed {
 public:
  virtual ~ThermalFeed() = default;
  // The next thermal frame whose time is at most `up_to_t`, if any; false when none is
  // due yet (or the feed has ended).
  virtual bool Next(double up_to_t, Frame* frame) = 0;
};

// A recorded thermal sequence read ahead by one frame, so frames are handed out by time.
class RecordedThermalFeed : public ThermalFeed {
 public:
  explicit RecordedThermalFeed(std::unique_ptr<FrameSource> source);
  bool Next(double up_to_t, Frame* frame) override;
  // Times of the first and last frame handed out (or looked at); nullopt before any.
  std::optional<double> first_t() const { return first_t_; }
  bool ended() const { return ended_; }
  const FrameSource& source() const { return *source_; }

 private:
  std::unique_ptr<FrameSource> source_;
  Frame ahead_;
  bool has_ahead_ = false, ended_ = false;
  std::optional<double> first_t_;
};

struct WidgetPress {
  std::string widget;  // Widget::id
  int64_t frame = 0;   // the thermal frame of the touch
  double t = 0;
  cv::Point2d surface_mm;
  std::optional<double> value;  // sliders: SliderValue in [0, 1]
};

class ArPipeline {
 public:
  // templates: the gesture store (may be empty: no gestures); mm_per_px: the thermal
  // camera's surface scale.
  ArPipeline(const Config& config, const HandModel& hand_model, const CameraModel& camera,
             const TemplateStore& templates, double thermal_mm_per_px);

  // Touches come from `feed` (not owned; null: none), hit-tested against `layout`.
  void SetThermal(ThermalFeed* feed) { thermal_ = feed; }
  void SetWidgets(const WidgetLayout& layout) { widgets_ = layout; }
  // Touches mapped through the located surface (thermal ray into its mesh) instead of the
  // thermal camera's scale alone; its pose in the visible camera, when known, is where
  // the view draws the widgets.
  void SetSurface(const SurfaceMapping& surface);

  void Process(const Frame& frame);
  void ResetModel() { mapper_.Reset(); }
  // Templates recorded while running (app/live_recording) join the store's from the next
  // frame; they must be of the store's size.
  void AddTemplates(const std::vector<GestureTemplate>& more);

  // Results of the last Process.
  const HandPose& pose() const { return pose_pipeline_.pose(); }
  const Hand* marker_hand() const { return pose_pipeline_.marker_hand(); }
  const Hand* gesture_hand() const { return gesture_hand_; }
  const std::vector<Hand>& hands() const { return pose_pipeline_.hands(); }
  const cv::Mat& skin_mask() const { return pose_pipeline_.extractor().mask(); }
  const GestureScores& gesture_scores() const { return scores_; }  // this frame's label
  const GestureDebouncer::Change& gesture_change() const { return change_; }
  const std::optional<std::string>& active_gesture() const { return debouncer_.active(); }
  // The gesture hand as classified (normalized empty without a hand).
  const cv::Mat& normalized_hand() const { return gesture_input_.normalized; }
  const GestureInput& gesture_input() const { return gesture_input_; }  // what was classified
  const std::vector<TouchEvent>& touches() const { return touches_; }
  const std::vector<WidgetPress>& presses() const { return presses_; }
  const ModelTransform& model_transform() const { return mapper_.transform(); }
  const WidgetLayout& widgets() const { return widgets_; }
  const std::optional<SurfaceMapping>& surface() const { return surface_; }
  const HandTemplateParams& template_params() const { return normalizer_.params(); }
  int64_t thermal_frames() const { return thermal_frames_; }  // consumed so far
  double frame_t() const { return frame_t_; }                 // the last camera frame's time

 private:
  void ProcessGesture(const Frame& frame);
  void ProcessThermal(double up_to_t);

  MarkerPosePipeline pose_pipeline_;
  HandNormalizer normalizer_;
  GestureClassifierParams classifier_params_;
  std::vector<GestureTemplate> templates_;       // the store's, and any recorded since
  std::optional<GestureClassifier> classifier_;  // none without templates
  GestureSmoother smoother_;                     // the scores over the gesture hand's frames
  GestureDebouncer debouncer_;
  CommandMapper mapper_;
  TouchDetector touch_detector_;
  WidgetLayout widgets_;
  std::optional<SurfaceMapping> surface_;
  std::optional<SurfaceMapper> surface_mapper_;
  ThermalFeed* thermal_ = nullptr;

  const Hand* gesture_hand_ = nullptr;
  GestureInput gesture_input_;  // the gesture hand as templates see it
  GestureScores scores_;
  GestureDebouncer::Change change_;
  Frame thermal_frame_;
  std::vector<TouchEvent> touches_, frame_touches_;
  std::vector<WidgetPress> presses_;
  int64_t thermal_frames_ = 0;
  double frame_t_ = 0;
};

// The hand that gestures: of the hands that are not the marker, the right one, else the
// largest; null when there is none.
const Hand* FindGestureHand(const std::vector<Hand>& hands, const Hand* marker);

}  // namespace handar
