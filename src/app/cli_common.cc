#include "app/cli_common.h"

#include <iostream>
#include <opencv2/core.hpp>

namespace handar {

Config CommonOptions::LoadConfig() const {
  return config_path.empty() ? Config{} : handar::LoadConfig(config_path);
}

void PrintError(const std::string& message) {
  std::cerr << "handar: error: " << message << std::endl;
}

int RunGuarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const Error& e) {
    PrintError(e.what());
    return static_cast<int>(e.code());
  } catch (const cv::Exception& e) {
    PrintError("OpenCV: " + e.msg);
    return static_cast<int>(ExitCode::kRuntimeFailure);
  } catch (const std::bad_alloc&) {
    PrintError("out of memory");
    return static_cast<int>(ExitCode::kRuntimeFailure);
  } catch (const std::exception& e) {
    PrintError(e.what());
    return static_cast<int>(ExitCode::kRuntimeFailure);
  }
}

CLI::App* AddCommand(CLI::App& app, const std::string& name, const std::string& description,
                     std::shared_ptr<CommonOptions> common, int* exit_code, CommandBody body) {
  CLI::App* command = app.add_subcommand(name, description);
  command
      ->add_option("--config", common->config_path, "JSON config file (see `handar config --dump`)")
      ->check(CLI::ExistingFile);
  command->callback([common, exit_code, body] {
    *exit_code = RunGuarded([&] { return body(common->LoadConfig()); });
  });
  return command;
}

}  // namespace handar
