#include "gesture/gesture_classifier.h"

#include <algorithm>

namespace handar {

GestureClassifier::GestureClassifier(const GestureClassifierParams& params,
                                     const TemplateStore& store)
    : params_(params) {
  ValidateParams(params_, "classifier");
  const auto& templates = store.templates();
  if (templates.empty()) throw InputError("the template store holds no templates");
  const int size = store.params().size;
  forms_.create(static_cast<int>(templates.size()), size * size, CV_32F);
  for (size_t i = 0; i < templates.size(); ++i) {
    cv::Mat row = forms_.row(static_cast<int>(i));
    if (!PearsonForm(templates[i].image, &form_))
      throw InputError("template " + templates[i].file + " is flat (one grey level)");
    form_.copyTo(row);
    auto it = std::find(commands_.begin(), commands_.end(), templates[i].name);
    if (it == commands_.end()) it = commands_.insert(commands_.end(), templates[i].name);
    command_of_.push_back(static_cast<int>(it - commands_.begin()));
  }
}

void GestureClassifier::Classify(const cv::Mat& normalized, GestureScores* scores) {
  scores->by_command.resize(commands_.size());
  for (size_t c = 0; c < commands_.size(); ++c) scores->by_command[c] = {commands_[c], -1.0};
  scores->label.reset();
  scores->score = -1;
  if (normalized.total() != static_cast<size_t>(forms_.cols) || !PearsonForm(normalized, &form_))
    return;
  // r = dot(form, template form) for every template at once (eq. 8).
  cv::gemm(forms_, form_, 1.0, cv::noArray(), 0.0, products_, cv::GEMM_2_T);
  for (int t = 0; t < forms_.rows; ++t) {
    double& best = scores->by_command[command_of_[t]].second;
    best = std::max(best, static_cast<double>(products_.at<float>(t, 0)));
  }
  for (const auto& [name, r] : scores->by_command)
    if (r > scores->score) scores->score = r, scores->label = name;
  if (scores->score < params_.min_score) scores->label.reset();
}

GestureDebouncer::Change GestureDebouncer::Process(const std::optional<std::string>& label) {
  Change change;
  if (label == candidate_) {
    ++held_;
  } else {
    candidate_ = label;
    held_ = 1;
  }
  if (held_ >= frames_ && candidate_ != active_) {
    change.ended = active_;
    change.started = candidate_;
    active_ = candidate_;
  }
  return change;
}

}  // namespace handar
