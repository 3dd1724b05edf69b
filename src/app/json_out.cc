#include "app/json_out.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace handar {

double RoundTo(double value, double step) {
  // Divide by an exact integer so 52.91 prints as 52.91, not 52.910000000000004.
  if (step < 1) {
    const double scale = std::round(1.0 / step);
    return std::round(value * scale) / scale;
  }
  return std::round(value / step) * step;
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  const double rank = std::ceil(q * static_cast<double>(values.size()));
  const size_t k = static_cast<size_t>(std::clamp(rank, 1.0, static_cast<double>(values.size()))) - 1;
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

nlohmann::ordered_json PointJson(cv::Point2f p) { return {RoundTo(p.x), RoundTo(p.y)}; }

nlohmann::ordered_json HandJson(const Hand& hand) {
  nlohmann::ordered_json tips = nlohmann::ordered_json::array(),
                         names = nlohmann::ordered_json::array(),
                         ids = nlohmann::ordered_json::array();
  for (const Fingertip& tip : hand.fingertips) {
    tips.push_back(PointJson(tip.position));
    names.push_back(
        tip.finger == Finger::kUnknown
            ? nlohmann::ordered_json(nullptr)
            : nlohmann::ordered_json(std::string(kFingerNames[static_cast<int>(tip.finger)])));
    if (tip.id >= 0) ids.push_back(tip.id);
  }
  nlohmann::ordered_json out = {
      {"side", std::string(HandSideName(hand.side))},
      {"area", RoundTo(hand.area, 1)},
      {"bbox", {hand.bbox.x, hand.bbox.y, hand.bbox.width, hand.bbox.height}},
      {"palm", PointJson(hand.palm_center)},
      {"palm_radius", RoundTo(hand.palm_radius)},
      {"fingertips", tips},
      {"fingers", names},
      {"cut_fingers", hand.cut_fingers},
  };
  if (!ids.empty()) out["ids"] = ids;
  return out;
}

}  // namespace handar
