#include "app/command_mapper.h"

#include <algorithm>
#include <cmath>

namespace handar {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Axis index of "x" / "y" / "z" at `name[at]`, -1 otherwise.
int AxisAt(const std::string& name, size_t at) {
  if (name.size() <= at) return -1;
  return name[at] == 'x' ? 0 : name[at] == 'y' ? 1 : name[at] == 'z' ? 2 : -1;
}

// A turn by `angle` (radians, right-handed) about the principal axis `axis` (0 x, 1 y, 2 z),
// without cv::Rodrigues, which allocates on every call.
cv::Matx33d AxisRotation(int axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  cv::Matx33d r = cv::Matx33d::eye();
  r(i, i) = c;
  r(i, j) = -s;
  r(j, i) = s;
  r(j, j) = c;
  return r;
}

}  // namespace

cv::Matx44d ModelTransform::Matrix() const {
  const cv::Matx33d rs = rotation * scale;
  return cv::Matx44d(rs(0, 0), rs(0, 1), rs(0, 2), translation_mm[0],  //
                     rs(1, 0), rs(1, 1), rs(1, 2), translation_mm[1],  //
                     rs(2, 0), rs(2, 1), rs(2, 2), translation_mm[2],  //
                     0, 0, 0, 1);
}

CommandMapper::CommandMapper(const CommandMapperParams& params) : params_(params) {
  ValidateParams(params_, "commands");
}

bool CommandMapper::IsCommand(const std::string& name) {
  if (name == "zoom_in" || name == "zoom_out" || name == "reset") return true;
  if (name.rfind("rotate_", 0) == 0) return name.size() == 8 && AxisAt(name, 7) >= 0;
  if (name.rfind("translate_", 0) == 0)
    return AxisAt(name, 10) >= 0 &&
           (name.size() == 11 || (name.size() == 12 && (name[11] == '+' || name[11] == '-')));
  return false;
}

void CommandMapper::Reset() { transform_ = ModelTransform{}; }

void CommandMapper::Process(const std::optional<std::string>& command, double t) {
  const double dt = started_ ? std::clamp(t - last_t_, 0.0, params_.max_step_s) : 0.0;
  started_ = true;
  last_t_ = t;
  if (!command) return;
  const std::string& name = *command;
  if (name == "reset") {
    Reset();
  } else if (name == "zoom_in" || name == "zoom_out") {
    const double factor = std::pow(params_.zoom_per_s, name == "zoom_in" ? dt : -dt);
    transform_.scale = std::clamp(transform_.scale * factor, params_.min_scale, params_.max_scale);
  } else if (name.rfind("rotate_", 0) == 0 && IsCommand(name)) {
    const cv::Matx33d step =
        AxisRotation(AxisAt(name, 7), params_.rotate_deg_per_s * kPi / 180 * dt);
    // About the model's own (already turned) axes, as a user sees it turn.
    transform_.rotation = transform_.rotation * step;
  } else if (name.rfind("translate_", 0) == 0 && IsCommand(name)) {
    const double sign = name.size() == 12 && name[11] == '-' ? -1 : 1;
    transform_.translation_mm[AxisAt(name, 10)] += sign * params_.translate_mm_per_s * dt;
  }
}

}  // namespace handar
