// The per-stage benchmarks, registered with Google Benchmark. Shared by the bench/
// binary (`make bench`) and `handar bench`.
#pragma once

#include "vision/hand_features.h"

namespace handar {

// Registers the vision benchmarks: skin segmentation and the whole hand-feature chain
// on 640x480 and 1280x720 frames, next to a memory-floor reference (one cvtColor pass
// over the same frame), with `params`, and the gesture stage (normalisation and Pearson
// scores against 50 templates). Each runs `repetitions` times; medians are reported.
void RegisterVisionBenchmarks(const HandFeatureParams& params, int repetitions);

}  // namespace handar
