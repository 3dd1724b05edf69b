// Table 1 of Kurz (000, section 5.2.1) on simulated sequences (synth/thermal_protocol):
// per material, true positives and false positives of the sequences with a touch,
// false positives of the sequences without, the mean position error and the median
// delay after release, for the touch detector and for the plain Kurz 4.2 baseline run
// on the very same frames. A detection is correct when it comes after the release and
// within 5 px of the true position (5.2.1); an event elsewhere or before the release is a
// false positive; a further event at a touch already found is counted as a repeat.
// Shared by the test suite (a small version) and `make eval-thermal` (the full table).
#pragma once

#include <string>
#include <vector>

#include "synth/thermal_protocol.h"
#include "thermal/kurz_detector.h"
#include "thermal/touch_detector.h"

namespace handar {

struct TouchTally {
  int touch_sequences = 0, true_positives = 0, false_with_touch = 0;
  int plain_sequences = 0, false_without_touch = 0;
  // Further events at a touch already found (after release, within 5 px): the paper's
  // per-frame metric does not count them as false; handar promises one event per touch.
  int repeats = 0;
  std::vector<double> errors_px, delays_s;
  void Add(const TouchTally& other);
  double TruePositiveRate() const;
  double FalseWithTouchRate() const;
  double FalseWithoutTouchRate() const;
  double MeanError() const;    // px, over true positives; NaN when none
  double MedianDelay() const;  // s, over true positives; NaN when none
};

struct MaterialResult {
  std::string material;
  TouchTally ours, kurz;
};

struct ThermalEvalOptions {
  std::vector<std::string> materials;  // empty = all ten
  std::vector<int> users;              // empty = all eight
  int frames = 400;                    // per sequence (paper: 400 at 96 Hz)
  double fps = 96;
  uint64_t seed = 1;
  TouchDetectorParams touch;
  KurzDetectorParams kurz;
};

std::vector<MaterialResult> EvaluateThermalProtocol(const ThermalEvalOptions& options);

// Scores one sequence's events against its ground truth into `tally`.
void ScoreSequence(const std::vector<TouchEvent>& events, const std::vector<TouchTruth>& truth,
                   TouchTally* tally);

// Table 1 layout: one column per material plus "all" (without steel, as the paper).
std::string FormatThermalTable(const std::vector<MaterialResult>& results);

}  // namespace handar
