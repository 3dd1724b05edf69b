// handar: one binary, one subcommand per job (README, "Subcommands").
#include <CLI/CLI.hpp>

#include "app/cli_common.h"
#include "core/version.h"

int main(int argc, char** argv) {
  CLI::App app{"handar: hand-anchored augmented reality from one webcam"};
  app.set_version_flag("--version", std::string("handar ") + handar::kVersion);
  app.require_subcommand(1);
  int exit_code = 0;
  handar::AddDetectCommand(app, &exit_code);
  handar::AddConfigCommand(app, &exit_code);
  handar::AddBenchCommand(app, &exit_code);
  handar::AddRenderSnapshotsCommand(app, &exit_code);
  handar::AddRecordTemplatesCommand(app, &exit_code);
  handar::AddClassifyCommand(app, &exit_code);
  handar::AddDevicesCommand(app, &exit_code);
  handar::AddSynthCommand(app, &exit_code);
  handar::AddCalibrateCameraCommand(app, &exit_code);
  handar::AddCalibrateHandCommand(app, &exit_code);
  handar::AddPoseCommand(app, &exit_code);
  handar::AddReplayCommand(app, &exit_code);
  handar::AddEvalPoseCommand(app, &exit_code);
  handar::AddEvalOcclusionCommand(app, &exit_code);
  handar::AddEvalHandsCommand(app, &exit_code);
  handar::AddEvalGesturesCommand(app, &exit_code);
  handar::AddTouchCommand(app, &exit_code);
  handar::AddSynthThermalCommand(app, &exit_code);
  handar::AddCalibrateThermalCommand(app, &exit_code);
  handar::AddLocateSurfaceCommand(app, &exit_code);
  handar::AddContactsCommand(app, &exit_code);
  handar::AddSynthContactsCommand(app, &exit_code);
  handar::AddRunCommand(app, &exit_code);
  handar::AddDemoCommand(app, &exit_code);
  // CLI11 would call a stray first word or option a missing subcommand; name it instead.
  if (argc > 1) {
    const std::string first = argv[1];
    const auto named = [&](const CLI::App* sub) { return sub->check_name(first); };
    const bool option = first[0] == '-';
    const bool known = option ? (first == "-h" || first == "--help" || first == "--version")
                              : !app.get_subcommands(named).empty();
    if (!known) {
      handar::PrintError("unknown " + std::string(option ? "option" : "subcommand") + " '" + first +
                         "' (see --help)");
      return static_cast<int>(handar::ExitCode::kBadInput);
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    handar::PrintError(std::string(e.what()) + " (see --help)");
    return static_cast<int>(handar::ExitCode::kBadInput);
  }
  return exit_code;
}
