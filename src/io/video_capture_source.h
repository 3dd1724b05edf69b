// Sources read through OpenCV's VideoCapture: video files (FFmpeg), and cameras whose
// formats the V4L2 layer does not convert itself (OpenCV's own V4L2 backend then).
#pragma once

#include <opencv2/videoio.hpp>
#include <string>

#include "io/frame_source.h"

namespace handar {

class VideoFileSource : public FrameSource {
 public:
  // Throws InputError naming the file when it cannot be opened as a video or holds no
  // readable frame size.
  explicit VideoFileSource(const std::string& path);
  // Frame times from the container (the position of each frame), else index / fps. Ends
  // with a reason when the file stops before the frame count in its header ("truncated?").
  bool Read(Frame& frame) override;
  std::string EndReason() const override { return end_reason_; }
  std::string Name() const override { return path_; }
  std::string Describe() const override;
  int64_t frame_count() const { return frame_count_; }  // from the header; 0 if unknown
  double fps() const { return fps_; }

 private:
  std::string path_;
  cv::VideoCapture capture_;
  int64_t frame_count_ = 0;
  int64_t next_index_ = 0;
  double fps_ = 0;
  double last_t_ = -1;
  std::string end_reason_;
};

class OpenCvCameraSource : public FrameSource {
 public:
  // A device path (/dev/videoN). Asks for the size and rate; OpenCV picks the format.
  // Throws InputError when OpenCV cannot open it or reads no first frame.
  OpenCvCameraSource(const std::string& device, int width, int height, double fps);
  // Blocks until the next frame; time from the monotonic clock when it arrives.
  bool Read(Frame& frame) override;
  std::string EndReason() const override { return end_reason_; }
  std::string Name() const override { return device_; }
  std::string Describe() const override;

 private:
  std::string device_;
  cv::VideoCapture capture_;
  Frame first_;  // read while opening, handed over by the first Read
  bool has_first_ = false;
  int64_t next_index_ = 0;
  std::string end_reason_;
};

}  // namespace handar
