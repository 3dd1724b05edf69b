// Shared by the thermal fuzz targets: what `handar touch` does with a sequence folder
// (open it, read every frame, run the touch detector over them).
#pragma once

#include <string>

#include "io/thermal_sequence.h"
#include "thermal/touch_detector.h"

namespace handar::fuzz {

inline void ReadThermalSequence(const std::string& dir) {
  ThermalSequenceSource source(dir);
  const double mm_per_px = source.meta().mm_per_px.value_or(2.0);
  TouchDetector detector(TouchDetectorParams{}, mm_per_px);
  std::vector<TouchEvent> events;
  Frame frame;
  while (source.Read(frame)) detector.Process(frame.image, frame.t, frame.index, &events);
}

}  // namespace handar::fuzz
