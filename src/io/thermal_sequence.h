// Recorded thermal sequences on disk (docs/architecture.md, "Files on disk"): a folder of
// 16-bit grey PNG frames in centikelvin sorted by name, an optional meta.json
// {"fps":F,"mm_per_px":M} and an optional timestamps.txt (one time in seconds per frame)
// that overrides fps. The reader is a FrameSource; the writer makes the same layout with
// every file written whole or not at all.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/frame_source.h"

namespace handar {

// Centikelvin <-> degrees Celsius (FLIR Lepton TLinear: value / 100 - 273.15).
inline constexpr double kCentikelvinAtZeroCelsius = 27315.0;
inline double CentikelvinToCelsius(double ck) { return ck / 100.0 - 273.15; }
inline double CelsiusToCentikelvin(double c) { return (c + 273.15) * 100.0; }

struct ThermalSequenceMeta {
  std::optional<double> fps;
  std::optional<double> mm_per_px;  // surface millimetres per thermal pixel
};

// Frames the reader left out, by reason, so a caller can report "skipped N frames".
struct ThermalSkips {
  int unreadable = 0;           // not a PNG that decodes
  int wrong_format = 0;         // not 16-bit single-channel
  int wrong_size = 0;           // size differs from the first frame's
  int invalid = 0;              // too many 0 / 65535 (no-data) pixels
  int64_t repaired_pixels = 0;  // isolated 0 / 65535 pixels replaced in kept frames
  int Total() const { return unreadable + wrong_format + wrong_size + invalid; }
  std::string Describe() const;  // e.g. "2 of wrong size, 1 unreadable"; empty when none
};

class ThermalSequenceSource : public FrameSource {
 public:
  // Throws InputError when the folder is missing or holds no PNG, when the first frame is
  // not 16-bit single-channel, when meta.json or timestamps.txt is malformed, or when no
  // frame time is known (neither fps nor timestamps.txt).
  explicit ThermalSequenceSource(const std::string& directory);

  // Skips (and counts) frames that cannot be used; see ThermalSkips.
  bool Read(Frame& frame) override;
  std::string Name() const override { return directory_; }

  const ThermalSequenceMeta& meta() const { return meta_; }
  const ThermalSkips& skips() const { return skips_; }
  int FrameCount() const { return static_cast<int>(files_.size()); }
  const std::vector<double>& times() const { return times_; }  // one per frame file
  // A frame with more than this fraction of no-data pixels is skipped.
  static constexpr double kMaxInvalidFraction = 0.01;

 private:
  bool RepairInvalidPixels(cv::Mat& image);
  std::string directory_;
  std::vector<std::string> files_;
  std::vector<double> times_;
  ThermalSequenceMeta meta_;
  cv::Size size_;
  size_t next_ = 0;
  ThermalSkips skips_;
  cv::Mat previous_;  // last kept frame, source of replacements for no-data pixels
};

// Writes frames (CV_16UC1 centikelvin) as DIR/frame_NNNNNN.png plus meta.json and, when
// `times` is given, timestamps.txt. Each file goes through a temp file and a rename; the
// directory is created if missing. Throws RuntimeFailure on write errors.
class ThermalSequenceWriter {
 public:
  ThermalSequenceWriter(const std::string& directory, const ThermalSequenceMeta& meta);
  void Write(const cv::Mat& centikelvin, double t);
  // Writes meta.json and timestamps.txt; call after the last frame.
  void Finish();

 private:
  std::string directory_;
  ThermalSequenceMeta meta_;
  std::vector<double> times_;
  std::vector<unsigned char> png_;
};

}  // namespace handar
