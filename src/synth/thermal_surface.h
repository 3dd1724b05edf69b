// The temperature field of a touched surface: explicit finite differences on a
// millimetre grid in the surface plane and a few layers in depth, thin at the top and
// growing downward. Heat spreads sideways and into the depth by conduction (each layer
// with the conductivity and heat capacity of the material at its depth), leaves the top
// (and the underside of a sheet) to the air, and enters from whatever exchanges heat
// with the top: a finger pad in contact (contact conductance in series with the
// skin's own transient resistance) or a finger hovering close (radiation).
//
// Temperatures are kept as differences from the ambient so that tiny late-stage changes
// are not lost to float rounding. Cells outside the active window (the region any heat
// has reached) are exactly ambient and are not computed.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "synth/thermal_material.h"

namespace handar {

// Something exchanging heat with the top of the surface over a disc with a soft edge:
// flux = h * (temperature - surface top temperature).
struct HeatExchangeDisc {
  cv::Point2d center_mm;
  double radius_mm = 0;
  double edge_mm = 1.0;  // width of the linear fall-off at the rim
  double h = 0;          // W/(m^2 K)
  double temperature_c = 0;
};

class ThermalSurface {
 public:
  static constexpr double kAirExchange = 8.0;  // convection + radiation to the room, W/(m^2 K)
  static constexpr int kMaxLayers = 8;

  // extent_mm: the surface rectangle simulated, origin at (0, 0); cell_mm: grid step.
  ThermalSurface(const ThermalMaterial& material, cv::Size2d extent_mm, double cell_mm,
                 double ambient_c);

  // Advances by dt seconds (sub-stepped to stay stable) with the given exchanges.
  void Advance(double dt, const std::vector<HeatExchangeDisc>& exchanges);

  // Top temperature at a surface point (bilinear), in Celsius; ambient outside the grid.
  double TopTemperature(cv::Point2d mm) const;
  double ambient() const { return ambient_c_; }
  double StableTimeStep() const { return stable_dt_; }
  int layers() const { return static_cast<int>(layer_dz_.size()); }
  // Heat stored above the ambient per unit of surface area summed over the grid, J/m^2 * cells;
  // for conservation checks.
  double StoredHeat() const;

 private:
  void BuildLayers(const ThermalMaterial& material);
  void RasteriseExchanges(const std::vector<HeatExchangeDisc>& exchanges, cv::Rect* area);
  void Step(double dt, const cv::Rect& window);
  // Drops the rim of the active window where the field has returned to the ambient.
  void ShrinkActive();
  float& At(int z, int y, int x) { return theta_[(static_cast<size_t>(z) * ny_ + y) * nx_ + x]; }
  float At(int z, int y, int x) const {
    return theta_[(static_cast<size_t>(z) * ny_ + y) * nx_ + x];
  }

  double cell_mm_, ambient_c_;
  int nx_, ny_;
  std::vector<double> layer_dz_;        // m
  std::vector<double> layer_capacity_;  // rho c dz, J/(m^2 K)
  std::vector<double> layer_lateral_;   // alpha / dx^2, 1/s
  std::vector<double> layer_down_;      // conductance to the next layer (or the bottom), W/(m^2 K)
  double max_exchange_h_ = 0;
  double stable_dt_ = 0;
  std::vector<float> theta_, next_;              // T - ambient, layer-major
  std::vector<float> exchange_h_, exchange_ht_;  // per top cell: sum h, sum h * (T_src - ambient)
  cv::Rect active_;                              // cells that may differ from ambient
  int steps_since_shrink_ = 0;
  cv::Rect rasterised_;  // where the exchange maps are non-zero
};

}  // namespace handar
