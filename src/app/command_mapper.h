// The hand mouse's commands applied to the model (004 section 4.2): while a gesture's
// command is active the model zooms, turns about its x, y or z axis or moves, at rates
// given per second, so the result does not depend on the frame rate. The transform is
// applied in the model's placement on the palm: scale and rotation about the model's base
// centre, then a translation in the hand frame (mm).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "core/params.h"

namespace handar {

struct CommandMapperParams {
  double zoom_per_s = 1.6;         // scale factor per second of zoom_in (zoom_out: its inverse)
  double rotate_deg_per_s = 90;    // rotate_x / rotate_y / rotate_z
  double translate_mm_per_s = 40;  // translate_x / translate_y / translate_z (+ or - suffix)
  double min_scale = 0.25, max_scale = 4;
  double max_step_s = 0.2;  // a longer gap between frames counts as this (stalls do not jump)

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("zoom_per_s", self.zoom_per_s, RealRange{1, 100}, "scale factor per second of zoom");
    v("rotate_deg_per_s", self.rotate_deg_per_s, RealRange{0, 3600}, "rotation rate, deg/s");
    v("translate_mm_per_s", self.translate_mm_per_s, RealRange{0, 10000},
      "translation rate, mm/s");
    v("min_scale", self.min_scale, RealRange{0.001, 1}, "smallest model scale");
    v("max_scale", self.max_scale, RealRange{1, 1000}, "largest model scale");
    v("max_step_s", self.max_step_s, RealRange{0.001, 10},
      "longest time step applied between two frames, s");
  }
};

// Where the model is relative to its placement on the palm.
struct ModelTransform {
  double scale = 1;
  cv::Matx33d rotation = cv::Matx33d::eye();
  cv::Vec3d translation_mm{0, 0, 0};
  // placement frame → placement frame: translation * rotation * scale.
  cv::Matx44d Matrix() const;
};

class CommandMapper {
 public:
  explicit CommandMapper(const CommandMapperParams& params);

  // Applies `command` (the debounced active gesture, or none) over the time from the
  // previous call to `t`. Names it does not know (or none) leave the model where it is;
  // "reset" puts it back.
  void Process(const std::optional<std::string>& command, double t);
  void Reset();
  const ModelTransform& transform() const { return transform_; }
  // True for the names Process acts on.
  static bool IsCommand(const std::string& name);

 private:
  CommandMapperParams params_;
  ModelTransform transform_;
  double last_t_ = 0;
  bool started_ = false;
};

}  // namespace handar
