#include "gesture/gesture_classifier.h"

#include <Eigen/Core>
#include <algorithm>

#include "core/errors.h"

namespace handar {

GestureClassifier::GestureClassifier(const GestureClassifierParams& params,
                                     const std::vector<GestureTemplate>& templates)
    : params_(params) {
  ValidateParams(params_, "classifier");
  if (templates.empty()) throw InputError("the template store holds no templates");
  forms_.create(static_cast<int>(templates.size()), static_cast<int>(templates[0].image.total()),
                CV_32F);
  for (size_t i = 0; i < templates.size(); ++i) {
    if (templates[i].image.total() != static_cast<size_t>(forms_.cols))
      throw InputError("template " + templates[i].file + " differs in size from the first");
    cv::Mat row = forms_.row(static_cast<int>(i));
    if (!PearsonForm(templates[i].image, &form_))
      throw InputError("template " + templates[i].file + " is flat (one grey level)");
    form_.copyTo(row);
    fingers_.push_back(templates[i].fingers);
    thumb_.push_back(templates[i].thumb);
    solidity_.push_back(templates[i].solidity);
    if (templates[i].name == kNoGestureName) {
      command_of_.push_back(-1);
      continue;
    }
    auto it = std::find(commands_.begin(), commands_.end(), templates[i].name);
    if (it == commands_.end()) it = commands_.insert(commands_.end(), templates[i].name);
    command_of_.push_back(static_cast<int>(it - commands_.begin()));
  }
  if (commands_.empty()) throw InputError("the template store holds only \"none\" templates");
  products_.create(forms_.rows, 1, CV_32F);
}

void GestureClassifier::Classify(const GestureInput& input, GestureScores* scores) {
  Classify(input.normalized, input.fingers, scores, input.thumb, input.solidity);
}

void GestureClassifier::Classify(const cv::Mat& normalized, int fingers, GestureScores* scores,
                                 int thumb, double solidity) {
  scores->by_command.resize(commands_.size());
  for (size_t c = 0; c < commands_.size(); ++c) {
    auto& [name, r] = scores->by_command[c];
    if (name != commands_[c]) name = commands_[c];  // set once per output, not per frame
    r = -1.0;
  }
  scores->label.reset();
  scores->frame_label.reset();
  scores->score = -1;
  scores->none_score = -1;
  scores->hand = false;
  if (normalized.empty() || normalized.total() != static_cast<size_t>(forms_.cols) ||
      !PearsonForm(normalized, &form_))
    return;
  scores->hand = true;
  // r = dot(form, template form) for every template at once (eq. 8): one vectorised
  // matrix-vector product over the pre-normalised rows.
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const RowMajor> forms(forms_.ptr<float>(), forms_.rows, forms_.cols);
  const Eigen::Map<const Eigen::VectorXf> form(form_.ptr<float>(), form_.cols);
  Eigen::Map<Eigen::VectorXf> products(products_.ptr<float>(), forms_.rows);
  // clang's analyser follows Eigen's gemv branch for a null vector (form_ never is) and
  // reports that branch's uninitialised copy; it checks the same product without it.
#ifndef __clang_analyzer__
  products.noalias() = forms * form;
#else
  products.noalias() = forms.lazyProduct(form);
#endif
  for (int t = 0; t < forms_.rows; ++t) {
    double score = products_.at<float>(t);
    if (fingers >= 0 && fingers_[t] >= 0)
      score -= params_.finger_penalty * std::abs(fingers - fingers_[t]);
    if (thumb >= 0 && thumb_[t] >= 0 && thumb != thumb_[t]) score -= params_.thumb_penalty;
    if (solidity >= 0 && solidity_[t] >= 0)
      score -= params_.solidity_penalty * std::abs(solidity - solidity_[t]);
    double& best =
        command_of_[t] < 0 ? scores->none_score : scores->by_command[command_of_[t]].second;
    best = std::max(best, std::max(-1.0, score));
  }
  DecideGesture(params_, scores);
  scores->frame_label = scores->label;
}

void DecideGesture(const GestureClassifierParams& params, GestureScores* scores) {
  scores->score = -1;
  scores->label.reset();
  for (const auto& [name, r] : scores->by_command)
    if (r > scores->score) scores->score = r, scores->label = name;
  if (scores->score < params.min_score || scores->score < scores->none_score + params.reject_margin)
    scores->label.reset();
}

void GestureSmoother::Process(GestureScores* scores) {
  const size_t n = scores->by_command.size();
  if (!scores->hand) {
    Reset();
    return;
  }
  const double w = params_.smoothing;
  const bool fresh = smoothed_.size() != n + 1;
  if (fresh) smoothed_.resize(n + 1);
  auto smooth = [&](size_t k, double* r) {
    smoothed_[k] = fresh ? *r : w * smoothed_[k] + (1 - w) * *r;
    *r = smoothed_[k];
  };
  for (size_t c = 0; c < n; ++c) smooth(c, &scores->by_command[c].second);
  smooth(n, &scores->none_score);
  DecideGesture(params_, scores);
}

GestureDebouncer::Change GestureDebouncer::Process(const std::optional<std::string>& label,
                                                   const std::optional<std::string>& frame_label) {
  Change change;
  const bool confirmed = label == frame_label || label == active_;
  if (confirmed ? label == candidate_ : !candidate_) {
    ++held_;
  } else {
    candidate_ = confirmed ? label : std::nullopt;
    held_ = 1;
  }
  if (held_ >= (candidate_ ? frames_ : release_frames_) && candidate_ != active_) {
    change.ended = active_;
    change.started = candidate_;
    active_ = candidate_;
  }
  return change;
}

}  // namespace handar
