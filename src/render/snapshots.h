// The headless render regression (`handar render-snapshots`): every scene of a scenes
// file is rendered off-screen and compared with its golden PNG. A scene passes when
// PSNR >= min_psnr_db and no channel of any pixel differs by more than
// max_pixel_error; failures leave actual, expected and diff images plus a summary in
// the report folder. --update rewrites the goldens (temporary file, then rename).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

struct SnapshotOptions {
  std::string scenes_file;  // empty: render_snapshots/scenes.json under the data root
  std::string golden_dir;   // empty: the scenes file's folder
  std::string report_dir;   // empty: no report
  bool update = false;
};

struct SnapshotResult {
  std::string name;
  bool passed = false;
  bool updated = false;
  double psnr_db = 0, max_pixel_error = 0;
  double min_psnr_db = 0, allowed_pixel_error = 0;
  std::string problem;  // why it failed, empty when it passed
};

struct SnapshotReport {
  std::vector<SnapshotResult> results;
  std::vector<std::string> unsupported;  // "<model file>: <feature>", once per model
  bool all_passed() const;
};

// PSNR in dB (infinite when identical) and the largest channel difference.
void CompareImages(const cv::Mat& actual, const cv::Mat& expected, double* psnr_db,
                   double* max_pixel_error);

// Writes `image` as PNG through a temporary file renamed into place.
void WritePngAtomically(const cv::Mat& image, const std::string& path);

// Runs the regression. A bad scenes file is an InputError; a failed comparison is a
// result, not an exception.
SnapshotReport RunSnapshots(const SnapshotOptions& options);

}  // namespace handar
