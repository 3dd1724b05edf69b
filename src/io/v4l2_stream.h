// mmap streaming from a V4L2 capture device: format and frame rate set, buffers
// requested, mapped and queued, frames dequeued with a timeout and converted. The stream
// ends with a reason (unplugged, stalled, stopped) instead of throwing mid-stream; the
// destructor stops streaming, unmaps and closes whatever the constructor got to.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "io/frame_source.h"
#include "io/v4l2_device.h"
#include "io/v4l2_query.h"

namespace handar {

struct V4l2StreamOptions {
  int buffer_count = 4;
  int timeout_ms = 3000;  // no frame for this long ends the stream ("stalled")
  // Damaged frames (driver error flag, empty, undecodable) in a row that end the stream.
  int max_damaged_in_a_row = 30;
};

class V4l2Stream {
 public:
  // Sets `mode` (VIDIOC_S_FMT, S_PARM) and starts streaming. Throws InputError when the
  // driver refuses the format or the device is busy (ThrowDeviceBusy), RuntimeFailure
  // when it is out of buffers.
  V4l2Stream(std::unique_ptr<V4l2Device> device, const CaptureMode& mode,
             const V4l2StreamOptions& options = {});
  ~V4l2Stream();
  V4l2Stream(const V4l2Stream&) = delete;
  V4l2Stream& operator=(const V4l2Stream&) = delete;

  // The next frame, converted into frame->image (BGR, or CV_16UC1 for Y16), with the
  // driver's monotonic timestamp (else the monotonic clock at dequeue). False when the
  // stream has ended; EndReason() says why.
  bool Next(Frame* frame);
  const std::string& EndReason() const { return end_reason_; }
  // Makes a Next() blocked in another thread return false within ~100 ms.
  void RequestStop() { stop_requested_ = true; }

  // What the driver actually set (it may adjust the requested size and rate).
  const FrameLayout& layout() const { return layout_; }
  double fps() const { return fps_; }
  const std::string& path() const { return device_->path(); }
  int64_t damaged_frames() const { return damaged_frames_; }

 private:
  struct MappedBuffer {
    void* address = nullptr;
    size_t length = 0;
  };
  void SetFormat(const CaptureMode& mode);
  void SetFrameRate(double fps);
  void StartStreaming(int buffer_count);
  void Stop();
  // Ends the stream with a message for the errno value of a failed wait or dequeue.
  bool EndWithError(int error, const char* during);
  // Waits for the next frame in slices, so that RequestStop is seen; 0 when one is ready.
  int Wait();

  std::unique_ptr<V4l2Device> device_;
  V4l2StreamOptions options_;
  FrameLayout layout_;
  double fps_ = 0;
  std::vector<MappedBuffer> buffers_;
  bool streaming_ = false;
  bool buffers_requested_ = false;
  std::string end_reason_;
  bool ended_ = false;
  std::atomic<bool> stop_requested_{false};
  int64_t next_index_ = 0;
  int64_t damaged_frames_ = 0;
  int damaged_in_a_row_ = 0;
  std::vector<uint8_t> scratch_;
};

// Seconds on CLOCK_MONOTONIC (the clock V4L2 buffer timestamps use).
double MonotonicSeconds();

}  // namespace handar
