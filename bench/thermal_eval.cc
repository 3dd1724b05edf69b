#include "bench/thermal_eval.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "synth/thermal_material.h"

namespace handar {
namespace {

constexpr double kMatchPx = 5;  // paper 5.2.1

double Percent(int n, int of) { return of ? 100.0 * n / of : std::nan(""); }

}  // namespace

void TouchTally::Add(const TouchTally& o) {
  touch_sequences += o.touch_sequences, true_positives += o.true_positives;
  false_with_touch += o.false_with_touch, plain_sequences += o.plain_sequences;
  false_without_touch += o.false_without_touch, repeats += o.repeats;
  errors_px.insert(errors_px.end(), o.errors_px.begin(), o.errors_px.end());
  delays_s.insert(delays_s.end(), o.delays_s.begin(), o.delays_s.end());
}
double TouchTally::TruePositiveRate() const { return Percent(true_positives, touch_sequences); }
double TouchTally::FalseWithTouchRate() const { return Percent(false_with_touch, touch_sequences); }
double TouchTally::FalseWithoutTouchRate() const {
  return Percent(false_without_touch, plain_sequences);
}
double TouchTally::MeanError() const {
  if (errors_px.empty()) return std::nan("");
  double sum = 0;
  for (double e : errors_px) sum += e;
  return sum / errors_px.size();
}
double TouchTally::MedianDelay() const {
  if (delays_s.empty()) return std::nan("");
  std::vector<double> d = delays_s;
  std::sort(d.begin(), d.end());
  return d.size() % 2 ? d[d.size() / 2] : (d[d.size() / 2 - 1] + d[d.size() / 2]) / 2;
}

void ScoreSequence(const std::vector<TouchEvent>& events, const std::vector<TouchTruth>& truth,
                   TouchTally* tally) {
  if (truth.empty()) {
    ++tally->plain_sequences;
    if (!events.empty()) ++tally->false_without_touch;
    return;
  }
  ++tally->touch_sequences;
  std::vector<bool> found(truth.size(), false);
  bool false_positive = false;
  for (const TouchEvent& e : events) {
    int match = -1;
    double best = kMatchPx;
    for (size_t i = 0; i < truth.size(); ++i) {
      const double d = std::hypot(e.px.x - truth[i].px.x, e.px.y - truth[i].px.y);
      if (e.t >= truth[i].release && d <= best) best = d, match = static_cast<int>(i);
    }
    if (match < 0) {
      false_positive = true;
      continue;
    }
    if (found[match]) {
      ++tally->repeats;
      continue;
    }
    found[match] = true;
    tally->errors_px.push_back(best);
    tally->delays_s.push_back(e.t - truth[match].release);
  }
  if (std::all_of(found.begin(), found.end(), [](bool f) { return f; })) ++tally->true_positives;
  if (false_positive) ++tally->false_with_touch;
}

std::vector<MaterialResult> EvaluateThermalProtocol(const ThermalEvalOptions& options) {
  std::vector<std::string> materials = options.materials;
  if (materials.empty())
    for (const ThermalMaterial& m : ThermalMaterials()) materials.push_back(m.name);
  std::vector<MaterialResult> results;
  for (size_t mi = 0; mi < materials.size(); ++mi) {
    MaterialResult row;
    row.material = materials[mi];
    for (const SimulatedUser& user : SimulatedUsers()) {
      if (!options.users.empty() &&
          std::find(options.users.begin(), options.users.end(), user.id) == options.users.end())
        continue;
      for (ProtocolAction action : {ProtocolAction::kTouch, ProtocolAction::kNoTouch}) {
        const uint64_t seed = options.seed * 1000003ull + mi * 1009ull + user.id * 31ull +
                              (action == ProtocolAction::kTouch ? 0 : 7);
        ThermalSceneSpec spec = ProtocolSequence(user, materials[mi], action, seed);
        spec.frames = options.frames;
        spec.fps = options.fps;
        ThermalSceneSimulator simulator(spec);
        TouchDetector ours(options.touch, spec.mm_per_px);
        KurzDetector kurz(options.kurz, spec.mm_per_px);
        BlobEventGrouper grouper;
        std::vector<TouchEvent> ours_all, kurz_all, events;
        std::vector<ThermalBlob> blobs;
        cv::Mat frame;
        double t;
        for (int64_t i = 0; simulator.Next(&frame, &t); ++i) {
          ours.Process(frame, t, i, &events);
          ours_all.insert(ours_all.end(), events.begin(), events.end());
          kurz.Detect(frame, &blobs);
          grouper.Process(blobs, t, i, spec.mm_per_px, &events);
          kurz_all.insert(kurz_all.end(), events.begin(), events.end());
        }
        ScoreSequence(ours_all, simulator.touches(), &row.ours);
        ScoreSequence(kurz_all, simulator.touches(), &row.kurz);
      }
    }
    results.push_back(row);
  }
  return results;
}

std::string FormatThermalTable(const std::vector<MaterialResult>& results) {
  std::ostringstream out;
  out << std::fixed;
  TouchTally ours_all, kurz_all;
  for (const MaterialResult& r : results)
    if (r.material != "steel") ours_all.Add(r.ours), kurz_all.Add(r.kurz);
  const auto cell = [&](double v, int precision) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(precision);
    if (std::isnan(v))
      s << "-";
    else
      s << v;
    return s.str();
  };
  const auto line = [&](const std::string& label, auto value, int precision) {
    out << std::left << std::setw(26) << label << std::right;
    for (const MaterialResult& r : results)
      out << std::setw(9) << cell(value(r.ours, r.kurz), precision);
    out << std::setw(9) << cell(value(ours_all, kurz_all), precision) << "\n";
  };
  out << std::left << std::setw(26) << "material" << std::right;
  for (const MaterialResult& r : results) out << std::setw(9) << r.material.substr(0, 8);
  out << std::setw(9) << "all"
      << "\n";
  for (int which = 0; which < 2; ++which) {
    const std::string name = which == 0 ? "ours" : "kurz";
    const auto pick = [which](const TouchTally& a, const TouchTally& b) -> const TouchTally& {
      return which == 0 ? a : b;
    };
    line(
        name + " TP %",
        [&](const TouchTally& a, const TouchTally& b) { return pick(a, b).TruePositiveRate(); }, 1);
    line(
        name + " FP with touch %",
        [&](const TouchTally& a, const TouchTally& b) { return pick(a, b).FalseWithTouchRate(); },
        1);
    line(
        name + " FP without %",
        [&](const TouchTally& a, const TouchTally& b) {
          return pick(a, b).FalseWithoutTouchRate();
        },
        1);
    line(
        name + " repeated events",
        [&](const TouchTally& a, const TouchTally& b) { return double(pick(a, b).repeats); }, 0);
    line(
        name + " mean error px",
        [&](const TouchTally& a, const TouchTally& b) { return pick(a, b).MeanError(); }, 2);
    line(
        name + " median delay ms",
        [&](const TouchTally& a, const TouchTally& b) { return 1000 * pick(a, b).MedianDelay(); },
        0);
  }
  out << "(\"all\" leaves out steel, as the paper's Table 1 does)\n";
  return out.str();
}

}  // namespace handar
