#include "render/snapshots.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/paths.h"
#include "render/scene_description.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("render-snapshots: cannot read " + path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("render-snapshots: " + path + " is not valid JSON: " + e.what());
  }
}

void WriteReport(const SnapshotResult& r, const cv::Mat& actual, const cv::Mat& expected,
                 const std::string& dir) {
  WritePngAtomically(actual, dir + "/" + r.name + ".actual.png");
  if (expected.empty() || expected.size() != actual.size()) return;
  WritePngAtomically(expected, dir + "/" + r.name + ".expected.png");
  cv::Mat diff;
  cv::absdiff(actual, expected, diff);
  diff.convertTo(diff, CV_8UC3, 4.0);  // small differences made visible
  WritePngAtomically(diff, dir + "/" + r.name + ".diff.png");
}

void WriteSummary(const SnapshotReport& report, const std::string& dir) {
  std::ostringstream text;
  nlohmann::ordered_json json = nlohmann::ordered_json::array();
  for (const SnapshotResult& r : report.results) {
    text << r.name << ": " << (r.passed ? "ok" : "FAILED") << std::fixed << std::setprecision(2)
         << " (PSNR " << r.psnr_db << " dB, min " << r.min_psnr_db << "; max pixel error "
         << r.max_pixel_error << ", allowed " << r.allowed_pixel_error << ")"
         << (r.problem.empty() ? "" : ": " + r.problem) << "\n";
    json.push_back({{"name", r.name},
                    {"passed", r.passed},
                    {"psnr_db", std::isfinite(r.psnr_db) ? r.psnr_db : 999.0},
                    {"max_pixel_error", r.max_pixel_error},
                    {"min_psnr_db", r.min_psnr_db},
                    {"allowed_pixel_error", r.allowed_pixel_error},
                    {"problem", r.problem}});
  }
  for (const std::string& u : report.unsupported) text << "unsupported: " << u << "\n";
  std::ofstream(dir + "/summary.txt") << text.str();
  std::ofstream(dir + "/summary.json") << json.dump(1) << "\n";
}

}  // namespace

bool SnapshotReport::all_passed() const {
  for (const SnapshotResult& r : results)
    if (!r.passed) return false;
  return true;
}

void CompareImages(const cv::Mat& actual, const cv::Mat& expected, double* psnr_db,
                   double* max_pixel_error) {
  CV_Assert(actual.size() == expected.size() && actual.type() == expected.type());
  cv::Mat diff;
  cv::absdiff(actual, expected, diff);
  double max = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max);
  *max_pixel_error = max;
  const double mse = cv::norm(actual, expected, cv::NORM_L2SQR) /
                     static_cast<double>(actual.total() * actual.channels());
  *psnr_db =
      mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
}

void WritePngAtomically(const cv::Mat& image, const std::string& path) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", image, png)) throw RuntimeFailure("cannot encode " + path);
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    if (!out) throw RuntimeFailure("cannot write " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0)
    throw RuntimeFailure("cannot rename " + temporary + " to " + path);
}

SnapshotReport RunSnapshots(const SnapshotOptions& options) {
  const std::string file =
      options.scenes_file.empty() ? DataPath("render_snapshots/scenes.json") : options.scenes_file;
  const nlohmann::json root = ReadJson(file);
  if (!root.is_object()) throw InputError("render-snapshots: " + file + " must hold an object");
  for (const auto& item : root.items())
    if (item.key() != "min_psnr_db" && item.key() != "max_pixel_error" && item.key() != "scenes")
      throw InputError("render-snapshots: " + file + " has an unknown key \"" + item.key() + "\"");
  const double default_psnr = root.value("min_psnr_db", 40.0);
  const double default_error = root.value("max_pixel_error", 64.0);
  const std::vector<SceneDescription> scenes =
      ParseScenes(root.contains("scenes") ? root["scenes"] : nlohmann::json(), file);
  const std::string golden_dir =
      options.golden_dir.empty() ? fs::path(file).parent_path().string() : options.golden_dir;
  if (!options.report_dir.empty()) CreateOutputDirectory(options.report_dir);

  const std::unique_ptr<RenderContext> context = CreateOsmesaContext({640, 480});
  Renderer renderer(context.get());
  RendererOptions four;
  four.msaa_samples = 4;
  Renderer multisampled(context.get(), four);
  SceneRenderer scene_renderer(&renderer, &multisampled);
  SnapshotReport report;
  for (const SceneDescription& scene : scenes) {
    SnapshotResult r;
    r.name = scene.name;
    r.min_psnr_db = scene.min_psnr_db > 0 ? scene.min_psnr_db : default_psnr;
    r.allowed_pixel_error = scene.max_pixel_error > 0 ? scene.max_pixel_error : default_error;
    cv::Mat actual;
    scene_renderer.Render(scene, &actual, &report.unsupported);
    const std::string golden = golden_dir + "/" + scene.name + ".png";
    if (options.update) {
      WritePngAtomically(actual, golden);
      r.passed = r.updated = true;
      r.psnr_db = std::numeric_limits<double>::infinity();
      report.results.push_back(r);
      continue;
    }
    const cv::Mat expected = cv::imread(golden, cv::IMREAD_COLOR);
    if (expected.empty()) {
      r.problem = "no golden image " + golden + " (run with --update to create it)";
    } else if (expected.size() != actual.size()) {
      r.problem = "golden image is " + std::to_string(expected.cols) + "x" +
                  std::to_string(expected.rows) + ", render is " + std::to_string(actual.cols) +
                  "x" + std::to_string(actual.rows);
    } else {
      CompareImages(actual, expected, &r.psnr_db, &r.max_pixel_error);
      r.passed = r.psnr_db >= r.min_psnr_db && r.max_pixel_error <= r.allowed_pixel_error;
      if (!r.passed) r.problem = "differs from " + golden;
    }
    if (!r.passed && !options.report_dir.empty())
      WriteReport(r, actual, expected, options.report_dir);
    report.results.push_back(r);
  }
  if (!options.report_dir.empty()) WriteSummary(report, options.report_dir);
  return report;
}

}  // namespace handar
