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
  // CLI11 would call a stray word a missing subcommand; name it instead.
  const auto named = [&](const CLI::App* sub) { return argc > 1 && sub->check_name(argv[1]); };
  if (argc > 1 && argv[1][0] != '-' && app.get_subcommands(named).empty()) {
    handar::PrintError(std::string("unknown subcommand '") + argv[1] + "' (see --help)");
    return static_cast<int>(handar::ExitCode::kBadInput);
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
