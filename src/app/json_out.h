// JSON forms of the per-frame results, as fixed by the contracts of DESIGN.md.
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

#include "core/types.h"

namespace handar {

// A coordinate rounded to 0.01 px, so JSON lines stay short.
double RoundTo(double value, double step = 0.01);
nlohmann::json PointJson(cv::Point2f p);

// One hand of the detect line: side, area, bbox, palm, palm_radius, fingertips
// (thumb→little), plus the finger names and track ids where known.
nlohmann::json HandJson(const Hand& hand);

}  // namespace handar
