// `handar config`: print the default config, or check a config file.
#include <iostream>

#include "app/cli_common.h"

namespace handar {

void AddConfigCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto dump = std::make_shared<bool>(false);
  CLI::App* command =
      AddCommand(app, "config", "print the default configuration, or check one given with --config",
                 common, exit_code, [common, dump](const Config& config) {
                   if (*dump || common->config_path.empty()) {
                     std::cout << ConfigToJson(*dump ? Config{} : config).dump(2) << std::endl;
                   } else {
                     std::cout << common->config_path << ": ok" << std::endl;
                   }
                   return 0;
                 });
  command->add_flag("--dump", *dump, "print every stage's parameters with their defaults");
}

}  // namespace handar
