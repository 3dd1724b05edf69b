#include "vision/hand_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "vision/skin_segmenter.h"

namespace handar {

struct HandMap::Network {
  cv::dnn::Net net;
};

HandMap::HandMap(const HandMapParams& params) : params_(params) {
  ValidateParams(params_, "hand_map");
  if (!params_.enabled) return;
  const std::string path = params_.model.empty() ? DataPath("assets/hand_map.onnx") : params_.model;
  net_ = std::make_unique<Network>();
  const std::string error = "hand_map: cannot read the network " + path;
  try {
    net_->net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception&) {
    throw InputError(error);
  }
  if (net_->net.empty()) throw InputError(error);
  net_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // One frame's worth, so a network of another shape is refused here, not mid-run.
  cv::Mat probe;
  try {
    net_->net.setInput(cv::Mat(std::vector<int>{1, 3, kInputRows, 160}, CV_32F, cv::Scalar(0)));
    probe = net_->net.forward();
  } catch (const cv::Exception&) {
    throw InputError(error + ": it does not take a 3-channel frame");
  }
  if (probe.dims != 4 || probe.size[1] != 1 || probe.size[2] != kInputRows / 2 ||
      probe.size[3] != 80)
    throw InputError(error + ": it does not give one logit per 2x2 cell");
}

HandMap::~HandMap() = default;

cv::Size HandMap::InputSize(cv::Size frame) {
  // Three stride-2 stages: both sides a multiple of 8.
  const double width = static_cast<double>(frame.width) * kInputRows / frame.height;
  return {std::max(8, static_cast<int>(std::lround(width / 8)) * 8), kInputRows};
}

void HandMap::Process(const cv::Mat& bgr, cv::Mat* map) {
  CV_Assert(enabled() && bgr.type() == CV_8UC3 && !bgr.empty());
  const cv::Size input = InputSize(bgr.size());
  cv::resize(bgr, small_, input, 0, 0, cv::INTER_AREA);
  cv::cvtColor(small_, small_, cv::COLOR_BGR2YCrCb);
  cv::dnn::blobFromImage(small_, blob_, 1.0 / 64, cv::Size(), cv::Scalar(128, 128, 128), false,
                         false, CV_32F);
  net_->net.setInput(blob_);
  const cv::Mat out = net_->net.forward();  // 1x1xHxW logits, one per 2x2 input cell
  const cv::Mat logits(out.size[2], out.size[3], CV_32F, const_cast<float*>(out.ptr<float>()));
  const double t = params_.threshold, cut = std::log(t / (1 - t));
  cv::resize(logits, up_, bgr.size(), 0, 0, cv::INTER_LINEAR);
  cv::compare(up_, cut, *map, cv::CMP_GE);
  const int grow = static_cast<int>(std::lround(params_.grow * FrameScale(bgr.rows)));
  if (grow > 0)
    cv::dilate(*map, *map,
               cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * grow + 1, 2 * grow + 1}));
}

void HandMap::Gate(const cv::Mat& map, cv::Mat* mask) {
  CV_Assert(map.type() == CV_8UC1 && mask->type() == CV_8UC1 && map.size() == mask->size());
  // (connectedComponentsWithStats costs several times as much as the labels alone.)
  const int n = cv::connectedComponents(*mask, labels_, 8, CV_32S);
  area_.assign(static_cast<size_t>(n), 0);
  inside_.assign(static_cast<size_t>(n), 0);
  for (int y = 0; y < mask->rows; ++y) {
    const uint8_t* h = map.ptr<uint8_t>(y);
    const int* l = labels_.ptr<int>(y);
    for (int x = 0; x < mask->cols; ++x) {
      ++area_[static_cast<size_t>(l[x])];
      inside_[static_cast<size_t>(l[x])] += h[x] != 0;
    }
  }
  for (int i = 1; i < n; ++i)  // 1: kept whole, 0: gated
    inside_[static_cast<size_t>(i)] =
        inside_[static_cast<size_t>(i)] >= params_.keep_share * area_[static_cast<size_t>(i)];
  for (int y = 0; y < mask->rows; ++y) {
    uint8_t* m = mask->ptr<uint8_t>(y);
    const uint8_t* h = map.ptr<uint8_t>(y);
    const int* l = labels_.ptr<int>(y);
    for (int x = 0; x < mask->cols; ++x)
      if (!h[x] && !inside_[static_cast<size_t>(l[x])]) m[x] = 0;
  }
}

}  // namespace handar
