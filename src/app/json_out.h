// JSON forms of the per-frame results. Field names are a contract scripts rely on;
// ordered_json keeps them in the documented order.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "core/types.h"

namespace handar {

// A coordinate rounded to 0.01 px, so JSON lines stay short.
double RoundTo(double value, double step = 0.01);
nlohmann::ordered_json PointJson(cv::Point2f p);

// The median of `values` (the upper one of an even count), NaN when there are none: the
// figure the evaluation summaries report.
double Median(std::vector<double> values);
// part / whole in percent, 0 when whole is 0.
inline double Percent(int part, int whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }
// The nearest-rank percentile of `values` (q in (0, 1]), NaN when there are none.
double Percentile(std::vector<double> values, double q);

// One hand of the detect line: side, area, bbox, palm, palm_radius, fingertips
// (thumb→little), plus the finger names and track ids where known.
nlohmann::ordered_json HandJson(const Hand& hand);

}  // namespace handar
