// Visible-thermal camera pair calibrations (locate-surface --rig F, written by
// calibrate-thermal): OpenCV FileStorage YAML with both camera models and the extrinsics.
#include "fuzz_target.h"
#include "thermal/thermal_calibration.h"

HANDAR_FUZZ_TARGET(thermal_rig) {
  const std::string path = handar::fuzz::WriteScratchFile("rig.yml", data);
  handar::fuzz::ExpectAcceptedOrInputError([&] { handar::ReadThermalRig(path); });
}
