#include "app/json_out.h"

#include <cmath>
#include <string>

namespace handar {

double RoundTo(double value, double step) { return std::round(value / step) * step; }

nlohmann::json PointJson(cv::Point2f p) { return {RoundTo(p.x), RoundTo(p.y)}; }

nlohmann::json HandJson(const Hand& hand) {
  nlohmann::json tips = nlohmann::json::array(), names = nlohmann::json::array(),
                 ids = nlohmann::json::array();
  for (const Fingertip& tip : hand.fingertips) {
    tips.push_back(PointJson(tip.position));
    names.push_back(tip.finger == Finger::kUnknown
                        ? nlohmann::json(nullptr)
                        : nlohmann::json(std::string(kFingerNames[static_cast<int>(tip.finger)])));
    if (tip.id >= 0) ids.push_back(tip.id);
  }
  nlohmann::json out = {
      {"side", std::string(HandSideName(hand.side))},
      {"area", RoundTo(hand.area, 1)},
      {"bbox", {hand.bbox.x, hand.bbox.y, hand.bbox.width, hand.bbox.height}},
      {"palm", PointJson(hand.palm_center)},
      {"palm_radius", RoundTo(hand.palm_radius)},
      {"fingertips", tips},
      {"fingers", names},
  };
  if (!ids.empty()) out["ids"] = ids;
  return out;
}

}  // namespace handar
