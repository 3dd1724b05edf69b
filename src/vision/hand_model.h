// The hand as a marker (004 section 3.3, Fig. 5b): 3D positions of the five fingertips
// and the palm centre of the outstretched left hand, in millimetres, in the hand frame:
// origin at the palm centre, z the palm normal out of the palm side, y from the palm
// centre toward the middle fingertip (orthogonalised to z), x = y × z. For a left hand
// the thumb lies at negative x.
//
// File form (JSON): {"format":"handar-hand-model","version":1,"side":"left","units":"mm",
// "palm_center":[x,y,z],"fingertips":[[x,y,z] x5 thumb→little],"source":TEXT}.
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>

namespace handar {

inline constexpr int kHandModelVersion = 1;
inline constexpr const char* kDefaultHandModel = "assets/hand_model/default.json";

struct HandModel {
  std::array<Eigen::Vector3d, 5> fingertips;  // thumb→little, mm
  Eigen::Vector3d palm_center = Eigen::Vector3d::Zero();
  std::string source;  // how the layout was obtained
};

// Parses a hand model; `origin` names the file in errors. InputError on a wrong format or
// version, a missing field, a point that is not three finite numbers, or a layout that
// cannot be a hand (fingertips closer than 10 mm to each other or the palm centre).
HandModel HandModelFromJson(const nlohmann::json& json, const std::string& origin);
HandModel LoadHandModel(const std::string& path);
nlohmann::ordered_json HandModelToJson(const HandModel& model);

// Expresses points measured in any frame in the hand frame of the definition above:
// `palm_normal` is the palm side's normal in that frame.
HandModel HandModelFromPoints(const std::array<Eigen::Vector3d, 5>& fingertips,
                              const Eigen::Vector3d& palm_center, const Eigen::Vector3d& palm_normal,
                              const std::string& source);

}  // namespace handar
