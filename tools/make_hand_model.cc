// Writes the bundled hand model (assets/hand_model/default.json): the synthetic
// generator's outstretched left hand as the detector sees it. Each fingertip is
// triangulated in the hand frame from the detector's tips over rendered frames of known
// pose (synth/hand_model_fit.h, the default HandModelFitSpec and detector parameters), the
// way `handar calibrate-hand` measures a user's hand; the palm centre is the origin.
//   build/tools/handar_make_hand_model [OUT.json]
#include <cstdio>
#include <iostream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/paths.h"
#include "synth/hand_model_fit.h"
#include "vision/hand_model.h"

int main(int argc, char** argv) {
  using namespace handar;
  const std::string out = argc > 1 ? argv[1] : DataPath(kDefaultHandModel);
  try {
    const HandModelFitSpec spec;
    HandModelFit fit = FitHandModelToDetector(SynthParams{}, HandFeatureParams{}, spec);
    fit.model.source =
        "synthetic generator: assets/models/generic-hand-left.glb in the named pose "
        "'outstretched', fingertips triangulated from the detector's tips on " +
        std::to_string(spec.views) + " rendered views of seed " + std::to_string(spec.seed) +
        " (build/tools/handar_make_hand_model)";
    WriteFileAtomically(out, HandModelToJson(fit.model).dump(2) + "\n");
    for (int f = 0; f < 5; ++f)
      std::printf("finger %d: %d views, RMS reprojection %.2f px\n", f, fit.rays[f], fit.rms_px[f]);
    std::cout << out << "\n";
  } catch (const Error& e) {
    std::cerr << "handar_make_hand_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
