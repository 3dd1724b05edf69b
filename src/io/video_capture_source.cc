#include "io/video_capture_source.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "io/v4l2_stream.h"

namespace handar {
namespace {

// VideoCapture hands over BGR, but a grey or 16-bit stream may come through as is.
void ToBgr8(cv::Mat* image) {
  if (image->depth() != CV_8U) image->convertTo(*image, CV_8U, 1.0 / 256);
  if (image->channels() == 1) cv::cvtColor(*image, *image, cv::COLOR_GRAY2BGR);
  if (image->channels() == 4) cv::cvtColor(*image, *image, cv::COLOR_BGRA2BGR);
}

// "640x480 at 30 fps": the size the capture delivers and the given rate.
std::string SizeAndRate(const cv::VideoCapture& capture, double fps) {
  char text[64];
  std::snprintf(text, sizeof(text), "%dx%d at %.3g fps",
                static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)),
                static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT)), fps);
  return text;
}

}  // namespace

VideoFileSource::VideoFileSource(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such video file");
  if (std::filesystem::file_size(path, ec) == 0) throw InputError(path + ": empty file");
  try {
    capture_.open(path, cv::CAP_FFMPEG);
  } catch (const cv::Exception&) {
  }
  if (!capture_.isOpened()) throw InputError(path + ": not a readable video file");
  const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  frame_count_ = std::isfinite(count) && count > 0 ? static_cast<int64_t>(count) : 0;
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  fps_ = std::isfinite(fps) && fps > 0 && fps < 1000 ? fps : 30.0;
}

bool VideoFileSource::Read(Frame& frame) {
  bool read = false;
  try {
    read = capture_.read(frame.image) && !frame.image.empty();
  } catch (const cv::Exception&) {
    read = false;
  }
  if (!read) {
    if (frame_count_ > 0 && next_index_ < frame_count_)
      end_reason_ = path_ + ": video ended after " + std::to_string(next_index_) + " of " +
                    std::to_string(frame_count_) + " frames (file truncated or damaged?)";
    return false;
  }
  ToBgr8(&frame.image);
  const double position_s = capture_.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
  // Containers without frame times report 0 (or go backwards): fall back to the rate.
  frame.t = std::isfinite(position_s) && position_s > last_t_ ? position_s : next_index_ / fps_;
  last_t_ = frame.t;
  frame.index = next_index_++;
  return true;
}

std::string VideoFileSource::Describe() const {
  std::string description = path_ + ": " + SizeAndRate(capture_, fps_);
  if (frame_count_ > 0) description += ", " + std::to_string(frame_count_) + " frames";
  return description;
}

OpenCvCameraSource::OpenCvCameraSource(const std::string& device, int width, int height, double fps)
    : device_(device) {
  try {
    capture_.open(device, cv::CAP_V4L2);
    if (capture_.isOpened()) {
      capture_.set(cv::CAP_PROP_FRAME_WIDTH, width);
      capture_.set(cv::CAP_PROP_FRAME_HEIGHT, height);
      capture_.set(cv::CAP_PROP_FPS, fps);
      has_first_ = capture_.read(first_.image) && !first_.image.empty();
    }
  } catch (const cv::Exception&) {
    has_first_ = false;
  }
  if (!has_first_) throw InputError(device + ": OpenCV could not read a frame from it either");
  first_.t = MonotonicSeconds();
}

bool OpenCvCameraSource::Read(Frame& frame) {
  if (has_first_) {
    std::swap(frame, first_);
    has_first_ = false;
  } else {
    bool read = false;
    try {
      read = capture_.read(frame.image) && !frame.image.empty();
    } catch (const cv::Exception&) {
      read = false;
    }
    if (!read) {
      end_reason_ = "camera " + device_ + " stopped delivering frames (unplugged?)";
      return false;
    }
    frame.t = MonotonicSeconds();
  }
  ToBgr8(&frame.image);
  frame.index = next_index_++;
  return true;
}

std::string OpenCvCameraSource::Describe() const {
  return device_ + " (through OpenCV): " + SizeAndRate(capture_, capture_.get(cv::CAP_PROP_FPS));
}

}  // namespace handar
