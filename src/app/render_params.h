// How the AR view draws (config section "render"): anti-aliasing and the model's contact
// shadow. What hides the model behind the hands is the "occlusion" section
// (app/hand_occluder.h).
#pragma once

#include "core/params.h"

namespace handar {

struct RenderParams {
  int msaa_samples = 0;         // 0: none; 4: smooth edges, about 7 ms a frame on llvmpipe
  double contact_shadow = 0.5;  // darkness of the model's shadow on the palm, 0: none
  // Where the model stands: the palm's skin this far above the hand frame's origin along
  // the palm normal (the bundled hand's, measured by `handar eval-occlusion`).
  double palm_surface_mm = 22;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("msaa_samples", self.msaa_samples, IntRange{0, 16},
      "samples per pixel of anti-aliasing (0: none; above the driver's limit: the limit)");
    v("contact_shadow", self.contact_shadow, RealRange{0, 1},
      "darkness of the model's contact shadow on the palm (0: none)");
    v("palm_surface_mm", self.palm_surface_mm, RealRange{-100, 100},
      "the palm's skin (where the model stands) above the hand frame's origin, mm");
  }
};

}  // namespace handar
