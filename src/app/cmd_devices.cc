// `handar devices`: every /dev/video* node with its driver, name, formats, sizes and
// rates, or "no camera found" (exit 1) when there is no capture device (docs/live.md, "Capture").
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_common.h"
#include "io/v4l2_device.h"
#include "io/v4l2_query.h"

namespace handar {
namespace {

struct DevicesOptions {
  bool json = false;
  std::string dev_dir = "/dev";
};

nlohmann::ordered_json DeviceJson(const DeviceInfo& info) {
  nlohmann::ordered_json formats = nlohmann::ordered_json::array();
  for (const FormatInfo& f : info.formats) {
    nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
    for (const FrameSizeInfo& s : f.sizes)
      sizes.push_back(
          {{"width", s.width}, {"height", s.height}, {"fps", s.fps}, {"fps_range", s.fps_range}});
    formats.push_back({{"fourcc", FourccToString(f.fourcc)},
                       {"description", f.description},
                       {"compressed", f.compressed},
                       {"converted", PixelFormatOfFourcc(f.fourcc).has_value()},
                       {"sizes", sizes}});
  }
  return {{"device", info.path}, {"driver", info.driver},   {"card", info.card},
          {"bus", info.bus},     {"capture", info.capture}, {"streaming", info.streaming},
          {"error", nullptr},    {"formats", formats}};
}

// Prints one device; returns whether it is a camera handar can capture from.
bool ReportDevice(const std::string& path, bool json) {
  DeviceInfo info;
  std::string problem;
  try {
    const std::unique_ptr<V4l2Device> device = OpenV4l2Device(path);
    info = QueryDevice(*device);
    CheckCaptureDevice(info);
  } catch (const Error& e) {
    problem = e.what();
  }
  if (json) {
    nlohmann::ordered_json line =
        info.path.empty() ? nlohmann::ordered_json{{"device", path}} : DeviceJson(info);
    line["error"] =
        problem.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(problem);
    std::cout << line.dump() << "\n";
  } else if (!problem.empty()) {  // the messages name the device already, mostly
    std::cout << (problem.find(path) == std::string::npos ? path + ": " : "") << problem << "\n";
  } else {
    std::cout << path << ": " << info.card << " (" << info.driver << ", " << info.bus << ")\n";
    for (const std::string& line : DescribeFormats(info)) std::cout << "  " << line << "\n";
  }
  return problem.empty();
}

int ListDevices(const DevicesOptions& options) {
  const std::vector<std::string> nodes = ListVideoDeviceNodes(options.dev_dir);
  if (nodes.empty())
    throw RuntimeFailure("no camera found: no " + options.dev_dir +
                         "/video* devices (is a webcam plugged in and its driver loaded?)");
  int cameras = 0;
  for (const std::string& path : nodes) cameras += ReportDevice(path, options.json);
  std::cout.flush();
  if (cameras == 0)
    throw RuntimeFailure("no camera found: none of the " + std::to_string(nodes.size()) +
                         " video devices is a capture device");
  return 0;
}

}  // namespace

void AddDevicesCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<DevicesOptions>();
  CLI::App* command =
      AddCommand(app, "devices", "list the cameras (V4L2 devices) with their formats", common,
                 exit_code, [options](const Config&) { return ListDevices(*options); });
  command->add_flag("--json", options->json, "one JSON object per device");
  command->add_option("--dev-dir", options->dev_dir, "directory holding the video device nodes")
      ->capture_default_str();
}

}  // namespace handar
