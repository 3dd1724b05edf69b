// Touch-detection benchmarks: the touch detector and the Kurz 4.2 baseline per thermal
// frame at the Lepton's 160x120 and at 640x480, on simulated frames of a touch on paper
// (hand in view, then the print). Shared by the bench/ binary and `handar bench`.
#pragma once

#include "thermal/touch_detector.h"

namespace handar {

void RegisterThermalBenchmarks(const TouchDetectorParams& params, int repetitions);

}  // namespace handar
