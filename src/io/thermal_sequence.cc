#include "io/thermal_sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace handar {
namespace fs = std::filesystem;
namespace {

bool IsPng(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".png";
}

std::optional<double> PositiveNumber(const nlohmann::json& json, const char* key,
                                     const std::string& origin) {
  if (!json.contains(key)) return std::nullopt;
  const auto& value = json.at(key);
  if (!value.is_number() || !(value.get<double>() > 0) || !std::isfinite(value.get<double>()))
    throw InputError(origin + ": '" + key + "' must be a positive number");
  return value.get<double>();
}

ThermalSequenceMeta ReadMeta(const fs::path& file) {
  ThermalSequenceMeta meta;
  if (!fs::exists(file)) return meta;
  std::ifstream in(file);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    throw InputError(file.string() + ": not valid JSON");
  }
  if (!json.is_object()) throw InputError(file.string() + ": must be a JSON object");
  meta.fps = PositiveNumber(json, "fps", file.string());
  meta.mm_per_px = PositiveNumber(json, "mm_per_px", file.string());
  return meta;
}

std::vector<double> ReadTimestamps(const fs::path& file, size_t frames) {
  std::ifstream in(file);
  std::vector<double> times;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream fields(line);
    double t = 0;
    std::string rest;
    if (!(fields >> t) || (fields >> rest) || !std::isfinite(t))
      throw InputError(file.string() + ":" + std::to_string(line_number) +
                       ": expected one time in seconds");
    if (!times.empty() && t <= times.back())
      throw InputError(file.string() + ":" + std::to_string(line_number) + ": times must increase");
    times.push_back(t);
  }
  if (times.size() != frames)
    throw InputError(file.string() + ": " + std::to_string(times.size()) + " time(s) for " +
                     std::to_string(frames) + " frame(s)");
  return times;
}

cv::Mat DecodePng(const std::string& path) {
  try {
    return cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    return {};
  }
}

}  // namespace

std::string ThermalSkips::Describe() const {
  std::string out;
  const auto add = [&](int n, const char* what) {
    if (n == 0) return;
    out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(unreadable, "unreadable");
  add(wrong_format, "not 16-bit grey");
  add(wrong_size, "of another size");
  add(invalid, "with too many no-data pixels");
  return out;
}

ThermalSequenceSource::ThermalSequenceSource(const std::string& directory) : directory_(directory) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw InputError(directory + ": not a directory (expected a thermal sequence folder)");
  for (const auto& entry : fs::directory_iterator(directory, ec))
    if (entry.is_regular_file() && IsPng(entry.path())) files_.push_back(entry.path().string());
  if (ec) throw InputError(directory + ": cannot list: " + ec.message());
  if (files_.empty()) throw InputError(directory + ": no PNG frames in the folder");
  std::sort(files_.begin(), files_.end());

  meta_ = ReadMeta(fs::path(directory) / "meta.json");
  const fs::path stamps = fs::path(directory) / "timestamps.txt";
  if (fs::exists(stamps)) {
    times_ = ReadTimestamps(stamps, files_.size());
  } else if (meta_.fps) {
    for (size_t i = 0; i < files_.size(); ++i)
      times_.push_back(static_cast<double>(i) / *meta_.fps);
  } else {
    throw InputError(directory + ": no frame times: give \"fps\" in meta.json or a timestamps.txt");
  }

  const cv::Mat first = DecodePng(files_.front());
  if (first.empty()) throw InputError(files_.front() + ": not a readable PNG");
  if (first.type() != CV_16UC1)
    throw InputError(files_.front() + ": " + std::to_string(8 * first.elemSize1()) + "-bit, " +
                     std::to_string(first.channels()) +
                     " channel(s); thermal frames must be 16-bit grey in centikelvin");
  size_ = first.size();
}

bool ThermalSequenceSource::RepairInvalidPixels(cv::Mat& image) {
  int invalid = 0;
  for (int y = 0; y < image.rows; ++y) {
    const uint16_t* row = image.ptr<uint16_t>(y);
    for (int x = 0; x < image.cols; ++x) invalid += (row[x] == 0 || row[x] == 65535);
  }
  if (invalid == 0) return true;
  if (invalid > kMaxInvalidFraction * static_cast<double>(image.total())) return false;
  // Replacement: the pixel of the last kept frame, else the median of the valid pixels.
  uint16_t fill = 0;
  if (previous_.empty()) {
    std::vector<uint16_t> valid;
    valid.reserve(image.total());
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) {
        const uint16_t v = image.at<uint16_t>(y, x);
        if (v != 0 && v != 65535) valid.push_back(v);
      }
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    fill = valid[valid.size() / 2];
  }
  for (int y = 0; y < image.rows; ++y) {
    uint16_t* row = image.ptr<uint16_t>(y);
    for (int x = 0; x < image.cols; ++x)
      if (row[x] == 0 || row[x] == 65535)
        row[x] = previous_.empty() ? fill : previous_.at<uint16_t>(y, x);
  }
  skips_.repaired_pixels += invalid;
  return true;
}

bool ThermalSequenceSource::Read(Frame& frame) {
  while (next_ < files_.size()) {
    const size_t index = next_++;
    cv::Mat image = DecodePng(files_[index]);
    if (image.empty()) {
      ++skips_.unreadable;
      continue;
    }
    if (image.type() != CV_16UC1) {
      ++skips_.wrong_format;
      continue;
    }
    if (image.size() != size_) {
      ++skips_.wrong_size;
      continue;
    }
    if (!RepairInvalidPixels(image)) {
      ++skips_.invalid;
      continue;
    }
    image.copyTo(previous_);
    frame.image = image;
    frame.t = times_[index];
    frame.index = static_cast<int64_t>(index);
    return true;
  }
  return false;
}

ThermalSequenceWriter::ThermalSequenceWriter(const std::string& directory,
                                             const ThermalSequenceMeta& meta)
    : directory_(directory), meta_(meta) {
  CreateOutputDirectory(directory);
}

void ThermalSequenceWriter::Write(const cv::Mat& centikelvin, double t) {
  if (centikelvin.type() != CV_16UC1)
    throw RuntimeFailure("thermal frames must be CV_16UC1 centikelvin");
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06zu.png", times_.size());
  // Compression level fixed so that the same frames give the same bytes.
  if (!cv::imencode(".png", centikelvin, png_, {cv::IMWRITE_PNG_COMPRESSION, 3}))
    throw RuntimeFailure(directory_ + "/" + name + ": PNG encoding failed");
  WriteFileAtomically((fs::path(directory_) / name).string(),
                      std::string(png_.begin(), png_.end()));
  times_.push_back(t);
}

void ThermalSequenceWriter::Finish() {
  nlohmann::ordered_json meta = nlohmann::ordered_json::object();
  if (meta_.fps) meta["fps"] = *meta_.fps;
  if (meta_.mm_per_px) meta["mm_per_px"] = *meta_.mm_per_px;
  WriteFileAtomically((fs::path(directory_) / "meta.json").string(), meta.dump() + "\n");
  std::string stamps;
  char line[32];
  for (double t : times_) {
    std::snprintf(line, sizeof(line), "%.6f\n", t);
    stamps += line;
  }
  WriteFileAtomically((fs::path(directory_) / "timestamps.txt").string(), stamps);
}

}  // namespace handar
