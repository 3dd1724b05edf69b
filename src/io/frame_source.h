// Where frames come from: a camera, a video file, an image folder or a recorded thermal
// sequence. The app reads every kind through this one interface.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace handar {

struct Frame {
  cv::Mat image;  // CV_8UC3 BGR for visible sources; CV_16UC1 centikelvin for thermal ones
  double t =
      0.0;  // capture time in seconds: monotonic clock for cameras, file times for recordings
  int64_t index = 0;  // frame number counted from the start of the source
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills `frame` with the next frame (reusing its buffer where it can). Returns false at
  // the end of a recording or when a camera has gone away; EndReason() then says which.
  // Throws InputError for data that cannot be decoded.
  virtual bool Read(Frame& frame) = 0;
  // Empty after a normal end; otherwise one line for the user, e.g. "camera unplugged".
  virtual std::string EndReason() const { return {}; }
  // What the source is, for messages: a device path, a file or a folder.
  virtual std::string Name() const = 0;
  // One line on what is being read, e.g. "/dev/video0 (USB Camera): YUYV 640x480 at 30
  // fps"; by default Name().
  virtual std::string Describe() const { return Name(); }
  // Called from another thread: makes a Read blocked on a device return false soon (a
  // normal end, empty EndReason). Sources whose Read never blocks long ignore it.
  virtual void RequestStop() {}
};

}  // namespace handar
