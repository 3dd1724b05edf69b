#include "app/cli_common.h"

#include <cmath>
#include <iostream>
#include <opencv2/core.hpp>

#include "io/image_io.h"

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

int ForEachImage(const std::vector<std::string>& paths,
                 const std::function<void(const std::string& path, const cv::Mat& image)>& body) {
  int exit_code = 0;
  for (const std::string& path : paths) {
    const int code = RunGuarded([&] {
      body(path, LoadBgrImage(path));
      return 0;
    });
    if (code != 0 && exit_code == 0) exit_code = code;
  }
  std::cout.flush();
  return exit_code;
}

namespace {

// CLI11's Range and PositiveNumber checks let NaN through (every comparison with it is
// false): a floating-point option given "nan" (or "inf") is refused here.
void CheckFiniteNumbers(const CLI::App& command) {
  for (const CLI::Option* option : command.get_options()) {
    if (option->get_type_name().rfind("FLOAT", 0) != 0) continue;
    for (const std::string& value : option->results()) {
      char* end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (end != value.c_str() && !std::isfinite(number))
        throw InputError(option->get_name() + ": '" + value + "' is not a finite number");
    }
  }
}

}  // namespace

CLI::App* AddCommand(CLI::App& app, const std::string& name, const std::string& description,
                     std::shared_ptr<CommonOptions> common, int* exit_code, CommandBody body) {
  CLI::App* command = app.add_subcommand(name, description);
  command
      ->add_option("--config", common->config_path, "JSON config file (see `handar config --dump`)")
      ->check(CLI::ExistingFile);
  command->callback([command, common, exit_code, body] {
    *exit_code = RunGuarded([&] {
      CheckFiniteNumbers(*command);
      return body(common->LoadConfig());
    });
  });
  return command;
}

}  // namespace handar
