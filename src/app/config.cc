#include "app/config.h"

#include <filesystem>
#include <fstream>

namespace handar {

nlohmann::json ConfigToJson(const Config& config) {
  nlohmann::json out = nlohmann::json::object();
  ForEachSection(config,
                 [&](const char* name, const auto& params) { out[name] = ParamsToJson(params); });
  return out;
}

Config ConfigFromJson(const nlohmann::json& json, const std::string& origin) {
  if (!json.is_object()) throw InputError(origin + ": the config must be a JSON object");
  Config config;
  for (const auto& item : json.items()) {
    bool known = false;
    ForEachSection(config, [&](const char* name, auto&) { known = known || item.key() == name; });
    if (!known) throw InputError(origin + ": config: unknown section '" + item.key() + "'");
  }
  try {
    ForEachSection(config, [&](const char* name, auto& params) {
      if (json.contains(name)) ParamsFromJson(json.at(name), name, &params);
    });
  } catch (const Error& e) {
    throw InputError(origin + ": " + e.what());
  }
  return config;
}

Config LoadConfig(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open config file");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in, nullptr, true, /*ignore_comments=*/true);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  return ConfigFromJson(json, path);
}

}  // namespace handar
