// Extended-finger counting on the sign-digit photos (digit d shows d fingers for
// d <= 5, three for 6-9): the real-image check of the hand-feature chain, shared by
// the test suite and `make eval`.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "synth/hand_composite.h"  // ExtendedFingersOfDigit
#include "vision/hand_features.h"

namespace handar {


struct FingerCountResult {
  std::array<int, 10> images{};  // per digit
  std::array<int, 10> exact{};   // per digit, count == ExtendedFingersOfDigit
  // counts[d][k]: images of digit d with k fingers found (k = 6 for six or more,
  // index 7 when no hand was found).
  std::array<std::array<int, 8>, 10> counts{};
  std::vector<std::string> misses;  // "path: expected E, found F"

  int total_images() const;
  int total_exact() const;
  double rate(int digit) const { return images[digit] ? double(exact[digit]) / images[digit] : 0; }
  double overall_rate() const;
};

// Runs the chain on every image under root/<digit>/ (sorted by name).
FingerCountResult EvaluateFingerCounts(const std::string& root, const HandFeatureParams& params);

// Chrominance statistics over a photo set: percentiles of Cb and Cr over the
// confident hand core (deeper than half a palm radius) and over the background
// (outside the hand grown by a palm radius). Used to measure the skin box.
struct ChromaPercentiles {
  std::array<double, 5> levels{0.01, 0.05, 0.5, 0.95, 0.99};
  std::array<double, 5> skin_cb{}, skin_cr{}, background_cb{}, background_cr{};
  double skin_in_box = 0;        // fraction of core pixels inside the configured box
  double background_in_box = 0;  // fraction of background pixels inside it
};
ChromaPercentiles MeasureChroma(const std::string& root, const HandFeatureParams& params);

}  // namespace handar
