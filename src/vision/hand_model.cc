#include "vision/hand_model.h"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/types.h"

namespace handar {
namespace {

Eigen::Vector3d ReadPoint(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3)
    throw InputError(where + " must be an array of three numbers");
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number()) throw InputError(where + " must be an array of three numbers");
    p[i] = value[i].get<double>();
    if (!std::isfinite(p[i])) throw InputError(where + " holds a non-finite number");
  }
  return p;
}

const nlohmann::json& Field(const nlohmann::json& json, const char* key,
                            const std::string& origin) {
  if (!json.contains(key)) throw InputError(origin + ": hand model has no '" + key + "'");
  return json.at(key);
}

void CheckLayout(const HandModel& model, const std::string& origin) {
  constexpr double kMinSeparationMm = 10;
  for (int i = 0; i < 5; ++i) {
    if ((model.fingertips[i] - model.palm_center).norm() < kMinSeparationMm)
      throw InputError(origin + ": " + std::string(kFingerNames[i]) +
                       " tip is within 10 mm of the palm centre");
    for (int j = i + 1; j < 5; ++j)
      if ((model.fingertips[i] - model.fingertips[j]).norm() < kMinSeparationMm)
        throw InputError(origin + ": " + std::string(kFingerNames[i]) + " and " +
                         std::string(kFingerNames[j]) + " tips are within 10 mm of each other");
  }
}

nlohmann::ordered_json PointJson3(const Eigen::Vector3d& p) {
  const auto round = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  return {round(p.x()), round(p.y()), round(p.z())};
}

}  // namespace

HandModel HandModelFromJson(const nlohmann::json& json, const std::string& origin) {
  if (!json.is_object()) throw InputError(origin + ": a hand model must be a JSON object");
  const auto& format = Field(json, "format", origin);
  if (format != "handar-hand-model")
    throw InputError(origin + ": 'format' must be \"handar-hand-model\"");
  const auto& version = Field(json, "version", origin);
  if (!version.is_number_integer() || version.get<int>() != kHandModelVersion)
    throw InputError(origin + ": unsupported hand model version " + version.dump() +
                     " (this build reads version " + std::to_string(kHandModelVersion) + ")");
  if (json.contains("units") && json.at("units") != "mm")
    throw InputError(origin + ": 'units' must be \"mm\"");
  HandModel model;
  model.palm_center = ReadPoint(Field(json, "palm_center", origin), origin + ": 'palm_center'");
  const auto& tips = Field(json, "fingertips", origin);
  if (!tips.is_array() || tips.size() != 5)
    throw InputError(origin + ": 'fingertips' must hold five points, thumb to little finger");
  for (int i = 0; i < 5; ++i)
    model.fingertips[i] =
        ReadPoint(tips[i], origin + ": 'fingertips' " + std::string(kFingerNames[i]));
  if (json.contains("source") && json.at("source").is_string())
    model.source = json.at("source").get<std::string>();
  CheckLayout(model, origin);
  return model;
}

HandModel LoadHandModel(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such hand model file");
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open hand model file");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": hand model is not valid JSON (" + std::string(e.what()) + ")");
  }
  return HandModelFromJson(json, path);
}

nlohmann::ordered_json HandModelToJson(const HandModel& model) {
  nlohmann::ordered_json tips = nlohmann::ordered_json::array();
  for (const auto& tip : model.fingertips) tips.push_back(PointJson3(tip));
  return {{"format", "handar-hand-model"},
          {"version", kHandModelVersion},
          {"side", "left"},
          {"units", "mm"},
          {"palm_center", PointJson3(model.palm_center)},
          {"fingertips", tips},
          {"source", model.source}};
}

HandModel HandModelFromPoints(const std::array<Eigen::Vector3d, 5>& fingertips,
                              const Eigen::Vector3d& palm_center,
                              const Eigen::Vector3d& palm_normal, const std::string& source) {
  const Eigen::Vector3d z = palm_normal.normalized();
  Eigen::Vector3d y = fingertips[2] - palm_center;
  y = (y - y.dot(z) * z).normalized();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d to_hand;
  to_hand << x.transpose(), y.transpose(), z.transpose();
  HandModel model;
  for (int i = 0; i < 5; ++i) model.fingertips[i] = to_hand * (fingertips[i] - palm_center);
  model.palm_center = Eigen::Vector3d::Zero();
  model.source = source;
  return model;
}

}  // namespace handar
