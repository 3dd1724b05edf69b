// The kernel side of a V4L2 camera behind a small interface: ioctl, mmap and a wait for
// the next frame. Everything above it (enumeration, negotiation, streaming, timeouts, an
// unplugged camera) is written against this interface and tested with a scripted fake.
//
// libv4l2 is not used: its value is software conversion of exotic formats, which handar
// does not want (it converts YUYV, MJPEG, Y16 and GREY itself, and falls back to OpenCV's
// VideoCapture for anything else), and its emulated formats would blur what the camera
// really sends in `handar devices`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace handar {

class V4l2Device {
 public:
  virtual ~V4l2Device() = default;
  // One ioctl on the open device: 0 on success, else the errno value (EINTR is retried).
  virtual int Ioctl(unsigned long request, void* arg) = 0;
  // Maps `length` bytes of a driver buffer at `offset` (from VIDIOC_QUERYBUF); returns
  // nullptr and sets *error to the errno value on failure.
  virtual void* Map(size_t length, uint32_t offset, int* error) = 0;
  virtual void Unmap(void* address, size_t length) = 0;
  // Waits up to timeout_ms for a frame to be ready: 0 when one is, ETIMEDOUT when none
  // came, ENODEV when the device went away, another errno value on other failures.
  virtual int WaitForFrame(int timeout_ms) = 0;
  // The device node, for messages.
  virtual const std::string& path() const = 0;
};

// Opens a device node for capture (non-blocking; closed by the destructor). Throws
// InputError when the path does not exist ("no camera ..."), is not a device node, may
// not be opened (permission) or is busy (ThrowDeviceBusy); RuntimeFailure when it fails
// otherwise.
std::unique_ptr<V4l2Device> OpenV4l2Device(const std::string& path);

// EBUSY from open, VIDIOC_S_FMT, VIDIOC_S_PARM or VIDIOC_REQBUFS: another program holds the
// camera. One message wherever it is seen, "device /dev/videoN is busy (in use by another
// program)", and exit 2 (InputError): the user must pick another device or close the
// other program.
[[noreturn]] void ThrowDeviceBusy(const std::string& path);

// The video device nodes (videoN) of `dev_dir`, by number: /dev/video0, /dev/video1, ...
std::vector<std::string> ListVideoDeviceNodes(const std::string& dev_dir = "/dev");

// "YUYV", "MJPG", "Y16 " ... of a V4L2 fourcc, trailing blanks dropped; unprintable
// bytes as '?'.
std::string FourccToString(uint32_t fourcc);

}  // namespace handar
