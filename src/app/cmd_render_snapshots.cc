// `handar render-snapshots`: the headless render regression (render/snapshots.h). Exit
// 0 iff every scene matches its golden PNG; 1 when one differs; 2 for a bad scenes file.
#include <iomanip>
#include <iostream>

#include "app/cli_common.h"
#include "render/snapshots.h"

namespace handar {
namespace {

int RunRenderSnapshots(const SnapshotOptions& options) {
  const SnapshotReport report = RunSnapshots(options);
  for (const SnapshotResult& r : report.results) {
    std::cout << std::left << std::setw(28) << r.name << std::right;
    if (r.updated) {
      std::cout << "updated\n";
      continue;
    }
    std::cout << (r.passed ? "ok    " : "FAILED") << std::fixed << std::setprecision(2) << "  PSNR "
              << std::setw(6) << r.psnr_db << " dB (min " << r.min_psnr_db << ")  max error "
              << std::setw(3) << std::setprecision(0) << r.max_pixel_error << " (allowed "
              << r.allowed_pixel_error << ")" << (r.problem.empty() ? "" : "  " + r.problem)
              << "\n";
  }
  for (const std::string& u : report.unsupported) std::cout << "unsupported: " << u << "\n";
  if (!report.all_passed() && !options.report_dir.empty())
    std::cout << "report: " << options.report_dir << "\n";
  std::cout.flush();
  return report.all_passed() ? 0 : static_cast<int>(ExitCode::kRuntimeFailure);
}

}  // namespace

void AddRenderSnapshotsCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<SnapshotOptions>();
  CLI::App* command = AddCommand(
      app, "render-snapshots", "headless render regression against the golden PNGs", common,
      exit_code, [options](const Config&) { return RunRenderSnapshots(*options); });
  command->add_flag("--update", options->update, "rewrite the golden PNGs from this build");
  command->add_option("--report", options->report_dir,
                      "folder for actual, expected and diff images of failures, and a summary");
  command->add_option("--scenes", options->scenes_file,
                      "scenes file (default: render_snapshots/scenes.json)");
  command->add_option("--golden-dir", options->golden_dir,
                      "folder of the golden PNGs (default: the scenes file's folder)");
}

}  // namespace handar
