#include "io/v4l2_device.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/errors.h"

namespace handar {
namespace {

// The real device: a file descriptor on a /dev/video* node.
class KernelV4l2Device : public V4l2Device {
 public:
  KernelV4l2Device(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  ~KernelV4l2Device() override { ::close(fd_); }
  KernelV4l2Device(const KernelV4l2Device&) = delete;
  KernelV4l2Device& operator=(const KernelV4l2Device&) = delete;

  int Ioctl(unsigned long request, void* arg) override {
    int result;
    do {
      result = ::ioctl(fd_, request, arg);
    } while (result == -1 && errno == EINTR);
    return result == -1 ? errno : 0;
  }

  void* Map(size_t length, uint32_t offset, int* error) override {
    void* address = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, offset);
    if (address == MAP_FAILED) {
      *error = errno;
      return nullptr;
    }
    return address;
  }

  void Unmap(void* address, size_t length) override { ::munmap(address, length); }

  int WaitForFrame(int timeout_ms) override {
    pollfd p{fd_, POLLIN, 0};
    int ready;
    do {
      ready = ::poll(&p, 1, timeout_ms);
    } while (ready == -1 && errno == EINTR);
    if (ready == -1) return errno;
    if (ready == 0) return ETIMEDOUT;
    // A disconnected UVC camera reports POLLERR (and POLLHUP) from then on.
    if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return ENODEV;
    return 0;
  }

  const std::string& path() const override { return path_; }

 private:
  int fd_;
  std::string path_;
};

}  // namespace

std::unique_ptr<V4l2Device> OpenV4l2Device(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR)
      throw InputError("no camera found at " + path + " (no such device)");
    throw InputError(path + ": " + std::strerror(errno));
  }
  if (!S_ISCHR(st.st_mode)) throw InputError(path + " is not a camera (not a device node)");
  const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == EACCES || error == EPERM)
      throw InputError("permission denied opening " + path +
                       " (is your user in the 'video' group?)");
    if (error == EBUSY) ThrowDeviceBusy(path);
    if (error == ENODEV || error == ENXIO)
      throw InputError("no camera found at " + path + " (device not present)");
    throw RuntimeFailure("cannot open " + path + ": " + std::strerror(error));
  }
  return std::make_unique<KernelV4l2Device>(fd, path);
}

void ThrowDeviceBusy(const std::string& path) {
  throw InputError("device " + path + " is busy (in use by another program)");
}

std::vector<std::string> ListVideoDeviceNodes(const std::string& dev_dir) {
  std::vector<std::pair<int, std::string>> nodes;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dev_dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= 5 || name.rfind("video", 0) != 0) continue;
    const std::string number = name.substr(5);
    if (number.size() > 6 || !std::all_of(number.begin(), number.end(),
                                          [](unsigned char c) { return c >= '0' && c <= '9'; }))
      continue;
    nodes.emplace_back(std::stoi(number), it->path().string());
  }
  std::sort(nodes.begin(), nodes.end());
  std::vector<std::string> paths;
  for (auto& node : nodes) paths.push_back(std::move(node.second));
  return paths;
}

std::string FourccToString(uint32_t fourcc) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xFF);
    s += (c >= 32 && c < 127) ? c : '?';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace handar
