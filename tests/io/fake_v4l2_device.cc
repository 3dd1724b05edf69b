#include "fake_v4l2_device.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

namespace handar::testing {
namespace {

constexpr uint32_t kOffsetStep = 0x100000;  // buffer i is mapped at offset i * step

void CopyText(const std::string& text, uint8_t* out, size_t size) {
  std::memset(out, 0, size);
  std::memcpy(out, text.data(), std::min(text.size(), size - 1));
}

size_t BytesPerPixel(uint32_t fourcc) {
  return fourcc == V4L2_PIX_FMT_GREY ? 1 : (fourcc == V4L2_PIX_FMT_RGB24 ? 3 : 2);
}

}  // namespace

const FakeCamera::Format* FakeV4l2Device::FindFormat(uint32_t fourcc) const {
  for (const auto& f : camera_->formats)
    if (f.fourcc == fourcc) return &f;
  return nullptr;
}

int FakeV4l2Device::Ioctl(unsigned long request, void* arg) {
  if (camera_->fail.count(request)) return camera_->fail.at(request);
  FakeCamera& cam = *camera_;
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* cap = static_cast<v4l2_capability*>(arg);
      *cap = {};
      CopyText(cam.driver, cap->driver, sizeof(cap->driver));
      CopyText(cam.card, cap->card, sizeof(cap->card));
      CopyText(cam.bus, cap->bus_info, sizeof(cap->bus_info));
      cap->device_caps = cam.capabilities;
      cap->capabilities = cam.capabilities | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(arg);
      if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc->index >= cam.formats.size())
        return EINVAL;
      const auto& f = cam.formats[desc->index];
      desc->pixelformat = f.fourcc;
      desc->flags = f.compressed ? V4L2_FMT_FLAG_COMPRESSED : 0;
      CopyText(f.description, desc->description, sizeof(desc->description));
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      auto* fs = static_cast<v4l2_frmsizeenum*>(arg);
      const auto* f = FindFormat(fs->pixel_format);
      if (f != nullptr && f->stepwise) {
        if (fs->index > 0) return EINVAL;
        fs->type = V4L2_FRMSIZE_TYPE_STEPWISE;
        fs->stepwise = f->range;
        return 0;
      }
      if (f == nullptr || fs->index >= f->sizes.size()) return EINVAL;
      fs->type = V4L2_FRMSIZE_TYPE_DISCRETE;
      fs->discrete = {static_cast<uint32_t>(f->sizes[fs->index].width),
                      static_cast<uint32_t>(f->sizes[fs->index].height)};
      return 0;
    }
    case VIDIOC_ENUM_FRAMEINTERVALS: {
      auto* iv = static_cast<v4l2_frmivalenum*>(arg);
      const auto* f = FindFormat(iv->pixel_format);
      if (f == nullptr) return EINVAL;
      if (f->stepwise) {
        if (iv->index > 0) return EINVAL;
        iv->type = V4L2_FRMIVAL_TYPE_CONTINUOUS;
        iv->stepwise.min = {1000, static_cast<uint32_t>(std::lround(f->fps_range[1] * 1000))};
        iv->stepwise.max = {1000, static_cast<uint32_t>(std::lround(f->fps_range[0] * 1000))};
        iv->stepwise.step = {1, 1};
        return 0;
      }
      for (const auto& s : f->sizes)
        if (s.width == int(iv->width) && s.height == int(iv->height)) {
          if (iv->index >= s.fps.size()) return EINVAL;
          iv->type = V4L2_FRMIVAL_TYPE_DISCRETE;
          iv->discrete = {1000, static_cast<uint32_t>(std::lround(s.fps[iv->index] * 1000))};
          return 0;
        }
      return EINVAL;
    }
    case VIDIOC_G_PARM: {
      auto* parm = static_cast<v4l2_streamparm*>(arg);
      parm->parm.capture.capability = cam.sets_frame_rate ? V4L2_CAP_TIMEPERFRAME : 0;
      return 0;
    }
    case VIDIOC_S_FMT:
      return SetFormat(static_cast<v4l2_format*>(arg));
    case VIDIOC_S_PARM:
      return SetFrameRate(static_cast<v4l2_streamparm*>(arg));
    case VIDIOC_REQBUFS: {
      auto* req = static_cast<v4l2_requestbuffers*>(arg);
      if (req->memory != V4L2_MEMORY_MMAP) return EINVAL;
      if (req->count == 0) {
        if (cam.mapped > 0) return EBUSY;  // the kernel refuses to free mapped buffers
        cam.buffers.clear();
        queued_.clear();
        return 0;
      }
      req->count = std::min(req->count, cam.max_buffers);
      cam.buffers.assign(req->count, std::vector<uint8_t>(cam.set_image_size));
      queued_.assign(req->count, false);
      return 0;
    }
    case VIDIOC_QUERYBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (b->index >= cam.buffers.size()) return EINVAL;
      b->length = static_cast<uint32_t>(cam.buffers[b->index].size());
      b->m.offset = b->index * kOffsetStep;
      return 0;
    }
    case VIDIOC_QBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (b->index >= queued_.size() || queued_[b->index]) return EINVAL;
      queued_[b->index] = true;
      ++cam.queued;
      return 0;
    }
    case VIDIOC_DQBUF:
      return Dequeue(static_cast<v4l2_buffer*>(arg));
    case VIDIOC_STREAMON:
      if (cam.buffers.empty()) return EINVAL;
      cam.streaming = true;
      return 0;
    case VIDIOC_STREAMOFF:
      cam.streaming = false;
      std::fill(queued_.begin(), queued_.end(), false);
      return 0;
    default:
      return ENOTTY;
  }
}

int FakeV4l2Device::SetFormat(v4l2_format* format) {
  FakeCamera& cam = *camera_;
  if (cam.streaming) return EBUSY;
  const FakeCamera::Format* f = FindFormat(format->fmt.pix.pixelformat);
  if (f == nullptr) f = &cam.formats.at(0);  // drivers fall back to a format of theirs
  if (f->stepwise) {                         // clamp into the range, on the steps
    const auto fit = [](uint32_t v, uint32_t lo, uint32_t hi, uint32_t step) {
      v = std::clamp(v, lo, hi);
      return lo + (v - lo) / std::max<uint32_t>(step, 1) * std::max<uint32_t>(step, 1);
    };
    format->fmt.pix.width =
        fit(format->fmt.pix.width, f->range.min_width, f->range.max_width, f->range.step_width);
    format->fmt.pix.height =
        fit(format->fmt.pix.height, f->range.min_height, f->range.max_height, f->range.step_height);
    cam.stepwise_size = {static_cast<int>(format->fmt.pix.width),
                         static_cast<int>(format->fmt.pix.height),
                         {f->fps_range[1], f->fps_range[0]}};
  }
  const std::vector<FakeCamera::Size>& sizes =
      f->stepwise ? std::vector<FakeCamera::Size>{cam.stepwise_size} : f->sizes;
  const FakeCamera::Size* best = &sizes.at(0);
  const auto distance = [&](const FakeCamera::Size& s) {
    return std::abs(s.width - int(format->fmt.pix.width)) +
           std::abs(s.height - int(format->fmt.pix.height));
  };
  for (const auto& s : sizes)
    if (distance(s) < distance(*best)) best = &s;
  v4l2_pix_format& pix = format->fmt.pix;
  pix.pixelformat = f->fourcc;
  pix.width = best->width;
  pix.height = best->height;
  pix.field = V4L2_FIELD_NONE;
  if (f->compressed) {
    pix.bytesperline = 0;
    pix.sizeimage = best->width * best->height * 2;
  } else {
    pix.bytesperline =
        static_cast<uint32_t>(best->width * BytesPerPixel(f->fourcc) + cam.extra_bytes_per_line);
    pix.sizeimage = pix.bytesperline * best->height;
  }
  cam.set_fourcc = f->fourcc;
  cam.set_width = best->width;
  cam.set_height = best->height;
  cam.set_bytes_per_line = pix.bytesperline;
  cam.set_image_size = pix.sizeimage;
  return 0;
}

int FakeV4l2Device::SetFrameRate(v4l2_streamparm* parm) {
  FakeCamera& cam = *camera_;
  if (!cam.sets_frame_rate) return EINVAL;
  const v4l2_fract asked = parm->parm.capture.timeperframe;
  const double fps = asked.numerator ? double(asked.denominator) / asked.numerator : 0;
  const FakeCamera::Format* f = FindFormat(cam.set_fourcc);
  double chosen = fps;
  if (f->stepwise) chosen = std::clamp(fps, f->fps_range[0], f->fps_range[1]);
  for (const auto& s : f->sizes)
    if (s.width == cam.set_width && s.height == cam.set_height && !s.fps.empty()) {
      chosen = s.fps.front();
      for (double r : s.fps)
        if (std::abs(r - fps) < std::abs(chosen - fps)) chosen = r;
    }
  cam.set_fps = chosen;
  parm->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
  parm->parm.capture.timeperframe = {1000, static_cast<uint32_t>(std::lround(chosen * 1000))};
  return 0;
}

int FakeV4l2Device::Dequeue(v4l2_buffer* buffer) {
  FakeCamera& cam = *camera_;
  if (!cam.streaming) return EINVAL;
  if (cam.events.empty() || cam.events.front().kind == FakeCamera::Event::kTimeout) return EAGAIN;
  FakeCamera::Event event = std::move(cam.events.front());
  cam.events.pop_front();
  if (event.kind != FakeCamera::Event::kFrame) return event.error;
  const auto it = std::find(queued_.begin(), queued_.end(), true);
  if (it == queued_.end()) return EAGAIN;
  const uint32_t index = static_cast<uint32_t>(it - queued_.begin());
  queued_[index] = false;
  std::vector<uint8_t>& memory = cam.buffers[index];
  // An empty (damaged) frame copies nothing: memcpy may not be given its null data.
  if (!event.bytes.empty())
    std::memcpy(memory.data(), event.bytes.data(), std::min(memory.size(), event.bytes.size()));
  buffer->index = index;
  buffer->bytesused = static_cast<uint32_t>(event.bytes.size());
  buffer->flags = event.flags;
  buffer->sequence = sequence_++;
  const double whole = std::floor(event.timestamp);
  buffer->timestamp.tv_sec = static_cast<time_t>(whole);
  buffer->timestamp.tv_usec =
      static_cast<suseconds_t>(std::lround((event.timestamp - whole) * 1e6));
  return 0;
}

void* FakeV4l2Device::Map(size_t length, uint32_t offset, int* error) {
  const uint32_t index = offset / kOffsetStep;
  if (offset % kOffsetStep != 0 || index >= camera_->buffers.size() ||
      length != camera_->buffers[index].size()) {
    *error = EINVAL;
    return nullptr;
  }
  ++camera_->mapped;
  return camera_->buffers[index].data();
}

void FakeV4l2Device::Unmap(void*, size_t) { --camera_->mapped; }

int FakeV4l2Device::WaitForFrame(int timeout_ms) {
  FakeCamera& cam = *camera_;
  ++cam.waits;
  if (cam.events.empty() || cam.events.front().kind == FakeCamera::Event::kTimeout) {
    if (!cam.events.empty()) cam.events.pop_front();
    if (cam.waits_take_time) std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
    return ETIMEDOUT;
  }
  if (cam.events.front().kind == FakeCamera::Event::kWaitError) {
    const int error = cam.events.front().error;
    cam.events.pop_front();
    return error;
  }
  return 0;
}

std::shared_ptr<FakeCamera> UvcWebcam() {
  auto cam = std::make_shared<FakeCamera>();
  cam->card = "USB Webcam";
  cam->formats = {
      {V4L2_PIX_FMT_YUYV,
       "YUYV 4:2:2",
       {{640, 480, {30, 15}}, {160, 120, {30, 15}}, {1280, 720, {10, 5}}}},
      {V4L2_PIX_FMT_MJPEG,
       "Motion-JPEG",
       {{640, 480, {30, 15}}, {1280, 720, {30, 15}}, {1920, 1080, {30}}},
       true},
      {V4L2_PIX_FMT_H264, "H.264", {{1920, 1080, {30}}}, true},
  };
  return cam;
}

std::shared_ptr<FakeCamera> PureThermal() {
  auto cam = std::make_shared<FakeCamera>();
  cam->card = "PureThermal (fw:v1.3.0)";
  cam->formats = {
      {V4L2_PIX_FMT_UYVY, "UYVY 4:2:2", {{160, 120, {9}}}},
      {V4L2_PIX_FMT_Y16, "16-bit Greyscale", {{160, 120, {9}}}},
      {V4L2_PIX_FMT_GREY, "8-bit Greyscale", {{160, 120, {9}}}},
  };
  return cam;
}

}  // namespace handar::testing
