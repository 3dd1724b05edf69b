// What every subcommand shares: the --config option, loading the config once the
// command line is parsed, and the error boundary that turns exceptions into the one
// line "handar: error: ..." with the documented exit code (README, "Errors and exit codes").
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/config.h"

namespace handar {

struct CommonOptions {
  std::string config_path;
  // Loads the config file if one was given, else the defaults.
  Config LoadConfig() const;
};

// A subcommand's body: returns the process exit code.
using CommandBody = std::function<int(const Config&)>;

// Adds a subcommand with --config, whose callback runs `body` inside the error boundary.
CLI::App* AddCommand(CLI::App& app, const std::string& name, const std::string& description,
                     std::shared_ptr<CommonOptions> common, int* exit_code, CommandBody body);

// Prints "handar: error: <message>" on stderr.
void PrintError(const std::string& message);

// Runs `body`, mapping handar::Error, cv::Exception and std::exception to an error
// line and exit code.
int RunGuarded(const std::function<int()>& body);

// Loads each image and runs `body` on it inside the error boundary: a bad image gets its
// error line and the rest still run. Returns the first non-zero exit code, else 0.
int ForEachImage(const std::vector<std::string>& paths,
                 const std::function<void(const std::string& path, const cv::Mat& image)>& body);

void AddDetectCommand(CLI::App& app, int* exit_code);
void AddConfigCommand(CLI::App& app, int* exit_code);
void AddBenchCommand(CLI::App& app, int* exit_code);
void AddRenderSnapshotsCommand(CLI::App& app, int* exit_code);
void AddRecordTemplatesCommand(CLI::App& app, int* exit_code);
void AddClassifyCommand(CLI::App& app, int* exit_code);
void AddDevicesCommand(CLI::App& app, int* exit_code);
void AddSynthCommand(CLI::App& app, int* exit_code);
void AddCalibrateCameraCommand(CLI::App& app, int* exit_code);
void AddCalibrateHandCommand(CLI::App& app, int* exit_code);
void AddPoseCommand(CLI::App& app, int* exit_code);
void AddReplayCommand(CLI::App& app, int* exit_code);
void AddEvalPoseCommand(CLI::App& app, int* exit_code);
void AddEvalHandsCommand(CLI::App& app, int* exit_code);
void AddEvalGesturesCommand(CLI::App& app, int* exit_code);
void AddEvalOcclusionCommand(CLI::App& app, int* exit_code);

// --hand-model FILE, defaulting to the bundled hand model.
void AddHandModelOption(CLI::App* command, std::string* path);
void AddTouchCommand(CLI::App& app, int* exit_code);
void AddSynthThermalCommand(CLI::App& app, int* exit_code);
void AddCalibrateThermalCommand(CLI::App& app, int* exit_code);
void AddLocateSurfaceCommand(CLI::App& app, int* exit_code);
void AddContactsCommand(CLI::App& app, int* exit_code);
void AddSynthContactsCommand(CLI::App& app, int* exit_code);
void AddRunCommand(CLI::App& app, int* exit_code);
void AddDemoCommand(CLI::App& app, int* exit_code);

}  // namespace handar
