#include "io/v4l2_stream.h"

#include <linux/videodev2.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "core/errors.h"

namespace handar {
namespace {

// Each wait for a frame is cut into slices this long so a stop request is seen promptly.
constexpr int kWaitSliceMs = 100;

// The error of an ioctl that sets the stream up, as the exception a user can act on.
[[noreturn]] void SetupFailed(const std::string& path, const std::string& what, int error) {
  if (error == EBUSY) ThrowDeviceBusy(path);
  if (error == ENODEV) throw InputError("no camera found at " + path + " (it went away)");
  if (error == ENOSPC)
    throw RuntimeFailure(path + ": not enough USB bandwidth for this mode (try a smaller size, " +
                         "a lower frame rate, MJPEG, or another USB port)");
  throw RuntimeFailure(path + ": " + what + " failed: " + std::strerror(error));
}

}  // namespace

double MonotonicSeconds() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return double(now.tv_sec) + now.tv_nsec * 1e-9;
}

V4l2Stream::V4l2Stream(std::unique_ptr<V4l2Device> device, const CaptureMode& mode,
                       const V4l2StreamOptions& options)
    : device_(std::move(device)), options_(options) {
  try {
    SetFormat(mode);
    SetFrameRate(mode.fps);
    StartStreaming(std::clamp(options.buffer_count, 2, 32));
  } catch (...) {
    Stop();
    throw;
  }
}

V4l2Stream::~V4l2Stream() { Stop(); }

void V4l2Stream::SetFormat(const CaptureMode& mode) {
  const uint32_t fourcc = FourccOfPixelFormat(mode.format);
  v4l2_format format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  format.fmt.pix.width = static_cast<uint32_t>(mode.width);
  format.fmt.pix.height = static_cast<uint32_t>(mode.height);
  format.fmt.pix.pixelformat = fourcc;
  format.fmt.pix.field = V4L2_FIELD_NONE;
  const int error = device_->Ioctl(VIDIOC_S_FMT, &format);
  if (error == EINVAL)
    throw InputError(path() + " refused the format " + PixelFormatName(mode.format));
  if (error != 0) SetupFailed(path(), "setting the format", error);
  const v4l2_pix_format& set = format.fmt.pix;
  if (PixelFormatOfFourcc(set.pixelformat) != mode.format)
    throw InputError(path() + " refused the format " + PixelFormatName(mode.format) +
                     " (the driver set " + FourccToString(set.pixelformat) + ")");
  if (set.width < 1 || set.height < 1 || set.width > kMaxFrameSide || set.height > kMaxFrameSide)
    throw InputError(path() + ": the driver set an impossible frame size " +
                     std::to_string(set.width) + "x" + std::to_string(set.height));
  layout_ = {mode.format, static_cast<int>(set.width), static_cast<int>(set.height),
             mode.format == PixelFormat::kMjpeg ? 0 : size_t{set.bytesperline}};
}

void V4l2Stream::SetFrameRate(double fps) {
  if (!(fps > 0)) return;
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe = {1000, static_cast<uint32_t>(std::lround(fps * 1000))};
  const int error = device_->Ioctl(VIDIOC_S_PARM, &parm);
  if (error == EBUSY || error == ENODEV) SetupFailed(path(), "setting the frame rate", error);
  // Drivers without frame-rate control refuse S_PARM; they stream at their own rate.
  if (error != 0) return;
  const v4l2_fract& set = parm.parm.capture.timeperframe;
  fps_ = set.numerator == 0 ? 0.0 : double(set.denominator) / set.numerator;
}

void V4l2Stream::StartStreaming(int buffer_count) {
  v4l2_requestbuffers request{};
  request.count = static_cast<uint32_t>(buffer_count);
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  int error = device_->Ioctl(VIDIOC_REQBUFS, &request);
  if (error == EINVAL) throw InputError(path() + " does not support mmap streaming");
  if (error != 0) SetupFailed(path(), "requesting buffers", error);
  buffers_requested_ = true;
  if (request.count < 2)
    throw RuntimeFailure(path() + ": the driver gave " + std::to_string(request.count) +
                         " buffer(s), at least 2 are needed (out of memory?)");
  for (uint32_t index = 0; index < request.count; ++index) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    buffer.index = index;
    if ((error = device_->Ioctl(VIDIOC_QUERYBUF, &buffer)) != 0)
      SetupFailed(path(), "querying buffer " + std::to_string(index), error);
    int map_error = 0;
    void* address = device_->Map(buffer.length, buffer.m.offset, &map_error);
    if (address == nullptr)
      throw RuntimeFailure(path() + ": cannot map buffer " + std::to_string(index) + ": " +
                           std::strerror(map_error));
    buffers_.push_back({address, buffer.length});
  }
  for (uint32_t index = 0; index < request.count; ++index) {
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    buffer.index = index;
    if ((error = device_->Ioctl(VIDIOC_QBUF, &buffer)) != 0)
      SetupFailed(path(), "queueing buffer " + std::to_string(index), error);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if ((error = device_->Ioctl(VIDIOC_STREAMON, &type)) != 0)
    SetupFailed(path(), "starting the stream", error);
  streaming_ = true;
}

void V4l2Stream::Stop() {
  // Errors are ignored here: an unplugged camera refuses everything, and the kernel frees
  // what is left when the descriptor closes.
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    device_->Ioctl(VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (const MappedBuffer& b : buffers_) device_->Unmap(b.address, b.length);
  buffers_.clear();
  if (buffers_requested_) {
    v4l2_requestbuffers request{};
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    device_->Ioctl(VIDIOC_REQBUFS, &request);
    buffers_requested_ = false;
  }
}

int V4l2Stream::Wait() {
  for (int waited = 0; waited < options_.timeout_ms; waited += kWaitSliceMs) {
    if (stop_requested_) return ECANCELED;
    const int result = device_->WaitForFrame(std::min(kWaitSliceMs, options_.timeout_ms - waited));
    if (result != ETIMEDOUT) return result;
  }
  return stop_requested_ ? ECANCELED : ETIMEDOUT;
}

bool V4l2Stream::EndWithError(int error, const char* during) {
  ended_ = true;
  const std::string& p = path();
  if (error == ECANCELED) {
    end_reason_.clear();  // stopped on request: a normal end
  } else if (error == ETIMEDOUT) {
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.1f", options_.timeout_ms / 1000.0);
    end_reason_ = "no frame from " + p + " for " + seconds + " s (camera stalled or disconnected)";
  } else if (error == ENODEV || error == ENXIO) {
    end_reason_ = "camera " + p + " was unplugged";
  } else if (error == EIO) {
    end_reason_ = "camera " + p + " stopped with an I/O error (unplugged?)";
  } else {
    end_reason_ = p + ": error while " + during + ": " + std::strerror(error);
  }
  return false;
}

bool V4l2Stream::Next(Frame* frame) {
  while (!ended_) {
    if (const int ready = Wait(); ready != 0) return EndWithError(ready, "waiting for a frame");
    v4l2_buffer buffer{};
    buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buffer.memory = V4L2_MEMORY_MMAP;
    const int error = device_->Ioctl(VIDIOC_DQBUF, &buffer);
    if (error == EAGAIN) continue;  // woken without a frame
    if (error != 0) return EndWithError(error, "dequeuing a frame");
    if (buffer.index >= buffers_.size())
      return EndWithError(EINVAL, "dequeuing a frame (unknown buffer index)");

    const MappedBuffer& mapped = buffers_[buffer.index];
    std::string damage;
    if (buffer.flags & V4L2_BUF_FLAG_ERROR) damage = "the driver flagged the frame as damaged";
    if (buffer.bytesused == 0 || buffer.bytesused > mapped.length)
      damage = "empty or oversized frame";
    if (damage.empty()) {
      std::span<const uint8_t> data(static_cast<const uint8_t*>(mapped.address), buffer.bytesused);
      // Raw formats: drivers may round the image size up; the converter wants the rows only.
      if (layout_.format != PixelFormat::kMjpeg) {
        const size_t bpp = layout_.format == PixelFormat::kGrey ? 1 : 2;
        const size_t stride = layout_.bytes_per_line ? layout_.bytes_per_line : layout_.width * bpp;
        data = data.first(std::min(data.size(), stride * static_cast<size_t>(layout_.height)));
      }
      try {
        ConvertFrame(data, layout_, &frame->image, &scratch_);
      } catch (const Error& e) {
        damage = e.what();
      }
    }
    const bool monotonic =
        (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    const bool stamped = buffer.timestamp.tv_sec != 0 || buffer.timestamp.tv_usec != 0;
    const double t = monotonic && stamped
                         ? double(buffer.timestamp.tv_sec) + buffer.timestamp.tv_usec * 1e-6
                         : MonotonicSeconds();
    const int requeue_error = device_->Ioctl(VIDIOC_QBUF, &buffer);
    if (!damage.empty()) {
      ++damaged_frames_;
      if (++damaged_in_a_row_ >= options_.max_damaged_in_a_row) {
        ended_ = true;
        end_reason_ = std::to_string(damaged_in_a_row_) + " damaged frames in a row from " +
                      path() + " (last: " + damage + ")";
        return false;
      }
      if (requeue_error != 0) return EndWithError(requeue_error, "re-queueing a buffer");
      continue;
    }
    damaged_in_a_row_ = 0;
    frame->t = t;
    frame->index = next_index_++;
    // A failed re-queue ends the stream after this frame is handed over.
    if (requeue_error != 0) EndWithError(requeue_error, "re-queueing a buffer");
    return true;
  }
  return false;
}

}  // namespace handar
