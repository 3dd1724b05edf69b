// A thermal folder's first frame (any bytes as a PNG file), then a valid 16-bit frame, read
// and run through the touch detector.
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "fuzz_target.h"
#include "thermal_common.h"

HANDAR_FUZZ_TARGET(thermal_frame) {
  namespace fs = std::filesystem;
  static const std::string dir = [] {
    const fs::path d = fs::path(handar::fuzz::ScratchDir()) / "thermal_frame";
    fs::create_directories(d);
    cv::imwrite((d / "frame_000001.png").string(), cv::Mat(120, 160, CV_16UC1, cv::Scalar(29815)));
    handar::fuzz::WriteScratchFile("thermal_frame/meta.json",
                                   std::string("{\"fps\":9,\"mm_per_px\":2}"));
    return d.string();
  }();
  handar::fuzz::WriteScratchFile("thermal_frame/frame_000000.png", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::fuzz::ReadThermalSequence(dir); });
}
