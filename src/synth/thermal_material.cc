#include "synth/thermal_material.h"

#include <cmath>

#include "core/errors.h"

namespace handar {

double ThermalSolid::Effusivity() const { return std::sqrt(conductivity * heat_capacity); }

const std::vector<ThermalMaterial>& ThermalMaterials() {
  // name, {k, rho c}, thickness, substrate {k, rho c}, its thickness, contact conductance,
  // emissivity. Rough or soft surfaces (foam, cardboard) touch the skin on less of
  // their area, hence the lower contact conductance; polished steel reflects most of
  // the long-wave infrared.
  static const ThermalSolid kPvc{0.19, 1.4e6};
  static const std::vector<ThermalMaterial> materials = {
      {"paper", {0.05, 0.9e6}, 0.1, kPvc, 20.0, 1500, 0.93},
      {"ceramic", {1.5, 2.0e6}, 8.0, {}, 0, 3000, 0.92},
      {"pvc", kPvc, 3.0, {}, 0, 2500, 0.93},
      {"foam", {0.035, 0.045e6}, 20.0, {}, 0, 400, 0.90},
      {"cardboard", {0.065, 0.95e6}, 3.0, {}, 0, 1200, 0.92},
      {"laminate", {0.3, 1.9e6}, 2.0, {}, 0, 2500, 0.92},
      {"glass", {1.0, 2.1e6}, 4.0, {}, 0, 3000, 0.85},
      {"thin_plastic", {0.2, 1.7e6}, 0.3, {}, 0, 2000, 0.92},
      {"steel", {45.0, 3.8e6}, 2.0, {}, 0, 3000, 0.25},
      {"multilayer_board", {0.13, 1.0e6}, 12.0, {}, 0, 2000, 0.92},
  };
  return materials;
}

const ThermalMaterial& ThermalMaterialByName(const std::string& name) {
  std::string known;
  for (const ThermalMaterial& m : ThermalMaterials()) {
    if (m.name == name) return m;
    known += (known.empty() ? "" : "|") + m.name;
  }
  throw InputError("unknown material '" + name + "' (known: " + known + ")");
}

}  // namespace handar
