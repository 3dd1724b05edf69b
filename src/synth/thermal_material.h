// Materials of the thermal simulator, with the properties that decide how visible a
// fingerprint is (Kurz 000, section 5 and figure 5): conductivity k and volumetric heat
// capacity rho*c (together the diffusivity alpha = k / rho c, which spreads and sinks
// the print, and the effusivity e = sqrt(k rho c), which sets how much of the finger's
// temperature the surface takes at contact), the sheet thickness and what lies under
// it, the finger-to-surface contact conductance, and the long-wave emissivity (a shiny
// surface shows the reflected surroundings more than its own temperature).
// Values are textbook figures at room temperature.
#pragma once

#include <string>
#include <vector>

namespace handar {

struct ThermalSolid {
  double conductivity = 0;                                             // k, W/(m K)
  double heat_capacity = 0;                                            // rho * c, J/(m^3 K)
  double Diffusivity() const { return conductivity / heat_capacity; }  // m^2/s
  double Effusivity() const;                                           // W s^0.5 / (m^2 K)
};

struct ThermalMaterial {
  std::string name;
  ThermalSolid solid;
  double thickness_mm = 0;
  // What the sheet lies on (e.g. paper on a plastic table top); thickness 0 = nothing,
  // the underside then loses heat to the air like the top.
  ThermalSolid substrate;
  double substrate_thickness_mm = 0;
  double contact_conductance = 0;  // finger pad to surface, W/(m^2 K)
  double emissivity = 0.95;
};

// The materials of the paper's figure 5 (paper, ceramic, rigid PVC, foam, cardboard,
// laminate, glass, thin plastic, steel, multi-layer board), in its numbering 0..9.
const std::vector<ThermalMaterial>& ThermalMaterials();
// Throws InputError listing the known names.
const ThermalMaterial& ThermalMaterialByName(const std::string& name);

// Human skin (finger pad) for the contact model.
inline constexpr ThermalSolid kSkin{0.37, 3.7e6};

}  // namespace handar
