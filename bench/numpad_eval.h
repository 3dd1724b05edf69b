// The numpad experiment of Kurz 5.2.2 in simulation: the paper's ten 25 mm keys placed on
// a surface beside a printed ArUco strip; the visible/thermal rig is calibrated first from
// simulated views of the heated pattern (3.1, so the calibration carries the errors of
// real corner detection in a 160x120 thermal image); then in each run the device takes a
// new pose, the surface pose is tracked in the rendered visible frame, and every key is
// touched once: the finger lands near the key's centre (user scatter), the print is seen
// at its true thermal pixel plus the touch detector's position error, and that pixel is
// mapped through the *estimated* calibration and surface pose (4.3) and hit-tested.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "thermal/thermal_calibration.h"

namespace handar {

struct NumpadEvalOptions {
  int runs = 10;               // each key touched once per run (paper: 10 runs, 100 touches)
  int calibration_views = 12;  // pattern poses offered to the calibration
  uint64_t seed = 1;
  double user_sigma_mm = 2.0;      // where the finger lands around the key centre
  double detector_sigma_px = 0.3;  // touch position error in the thermal image
  std::string dump_dir;            // when set, the calibration views and run frames go here
};

struct NumpadTouch {
  int run = 0;
  std::string intended, hit;    // key ids; hit empty when outside every key
  double mapping_error_mm = 0;  // mapped point vs where the finger truly landed
  double centre_error_mm = 0;   // mapped point vs the key's centre (the paper's measure)
};

struct NumpadEvalResult {
  ThermalRig estimated;
  int views_used = 0;
  double visible_rms_px = 0, thermal_rms_px = 0;
  double extrinsic_rotation_error_deg = 0, extrinsic_translation_error_mm = 0;
  std::vector<double> surface_reproj_px;  // per run, the tracked target's RMS
  std::vector<NumpadTouch> touches;

  double HitFraction() const;
};

NumpadEvalResult EvaluateNumpad(const NumpadEvalOptions& options);
std::string FormatNumpadResult(const NumpadEvalResult& result);

}  // namespace handar
