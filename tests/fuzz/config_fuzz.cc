// The --config file of every subcommand (JSON with comments, one section per stage).
#include "app/config.h"
#include "fuzz_target.h"

HANDAR_FUZZ_TARGET(config) {
  const std::string path = handar::fuzz::WriteScratchFile("config.json", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::LoadConfig(path); });
}
