// A thermal folder's meta.json (first byte even) or timestamps.txt (odd), beside two
// valid 16-bit frames.
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "fuzz_target.h"
#include "thermal_common.h"

HANDAR_FUZZ_TARGET(thermal_meta) {
  namespace fs = std::filesystem;
  static const std::string dir = [] {
    const fs::path d = fs::path(handar::fuzz::ScratchDir()) / "thermal_meta";
    fs::create_directories(d);
    const cv::Mat frame(24, 32, CV_16UC1, cv::Scalar(29815));
    cv::imwrite((d / "frame_000000.png").string(), frame);
    cv::imwrite((d / "frame_000001.png").string(), frame);
    return d.string();
  }();
  std::error_code ignored;
  fs::remove(fs::path(dir) / "meta.json", ignored);
  fs::remove(fs::path(dir) / "timestamps.txt", ignored);
  const bool meta = data.empty() || data[0] % 2 == 0;
  const auto rest = data.empty() ? data : data.subspan(1);
  if (meta) {
    handar::fuzz::WriteScratchFile("thermal_meta/meta.json", rest);
  } else {
    handar::fuzz::WriteScratchFile("thermal_meta/meta.json", std::string("{\"mm_per_px\":2}"));
    handar::fuzz::WriteScratchFile("thermal_meta/timestamps.txt", rest);
  }
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::fuzz::ReadThermalSequence(dir); });
}
