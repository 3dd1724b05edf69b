#include "synth/thermal_surface.h"

#include <algorithm>
#include <cmath>

namespace handar {
namespace {

// The top layer is as thick as heat penetrates in this time, so the top follows the
// finger within a frame or two.
constexpr double kTopLayerTime = 0.02;  // s
constexpr double kMinLayer = 10e-6;     // m

}  // namespace

ThermalSurface::ThermalSurface(const ThermalMaterial& material, cv::Size2d extent_mm,
                               double cell_mm, double ambient_c)
    : cell_mm_(cell_mm), ambient_c_(ambient_c) {
  nx_ = std::max(1, static_cast<int>(std::ceil(extent_mm.width / cell_mm)));
  ny_ = std::max(1, static_cast<int>(std::ceil(extent_mm.height / cell_mm)));
  BuildLayers(material);
  theta_.assign(static_cast<size_t>(layers()) * nx_ * ny_, 0.f);
  next_ = theta_;
  exchange_h_.assign(static_cast<size_t>(nx_) * ny_, 0.f);
  exchange_ht_ = exchange_h_;
}

void ThermalSurface::BuildLayers(const ThermalMaterial& material) {
  const double top = material.thickness_mm * 1e-3;
  const double under = material.substrate_thickness_mm * 1e-3;
  const double total = top + under;
  double dz = std::max(kMinLayer,
                       std::min(top / 2, std::sqrt(material.solid.Diffusivity() * kTopLayerTime)));
  std::vector<const ThermalSolid*> solid_of;
  double z = 0;
  while (static_cast<int>(layer_dz_.size()) < kMaxLayers && z < total - 1e-9) {
    double step = std::min(dz, total - z);
    if (z < top && z + step > top) step = top - z;  // a layer never straddles the interface
    layer_dz_.push_back(step);
    solid_of.push_back(z < top - 1e-12 ? &material.solid : &material.substrate);
    z += step;
    dz *= 2;
  }
  const bool resolved = z >= total - 1e-9;
  const double dx = cell_mm_ * 1e-3;
  const int n = layers();
  layer_capacity_.resize(n);
  layer_lateral_.resize(n);
  layer_down_.resize(n);
  for (int i = 0; i < n; ++i) {
    layer_capacity_[i] = solid_of[i]->heat_capacity * layer_dz_[i];
    layer_lateral_[i] = solid_of[i]->Diffusivity() / (dx * dx);
    const double half = layer_dz_[i] / (2 * solid_of[i]->conductivity);
    if (i + 1 < n) {
      layer_down_[i] = 1.0 / (half + layer_dz_[i + 1] / (2 * solid_of[i + 1]->conductivity));
    } else {
      // A sheet's underside meets the air; a stack deeper than the layers reach is held
      // at the ambient below the last layer (it is a large heat sink at that depth).
      layer_down_[i] = resolved ? 1.0 / (half + 1.0 / kAirExchange) : 1.0 / half;
    }
  }
  max_exchange_h_ = material.contact_conductance + 2 * kAirExchange;
  double max_rate = 0;
  for (int i = 0; i < n; ++i) {
    const double up = i > 0 ? layer_down_[i - 1] : kAirExchange + max_exchange_h_;
    max_rate =
        std::max(max_rate, 4 * layer_lateral_[i] + (up + layer_down_[i]) / layer_capacity_[i]);
  }
  stable_dt_ = 0.9 / max_rate;
}

void ThermalSurface::RasteriseExchanges(const std::vector<HeatExchangeDisc>& exchanges,
                                        cv::Rect* area) {
  for (int y = rasterised_.y; y < rasterised_.y + rasterised_.height; ++y) {
    const size_t offset = static_cast<size_t>(y) * nx_ + rasterised_.x;
    std::fill_n(exchange_h_.begin() + offset, rasterised_.width, 0.f);
    std::fill_n(exchange_ht_.begin() + offset, rasterised_.width, 0.f);
  }
  *area = cv::Rect();
  const cv::Rect grid(0, 0, nx_, ny_);
  for (const HeatExchangeDisc& disc : exchanges) {
    if (disc.h <= 0) continue;
    const double reach = disc.radius_mm + disc.edge_mm / 2;
    const int x0 = static_cast<int>(std::floor((disc.center_mm.x - reach) / cell_mm_));
    const int y0 = static_cast<int>(std::floor((disc.center_mm.y - reach) / cell_mm_));
    const int x1 = static_cast<int>(std::ceil((disc.center_mm.x + reach) / cell_mm_));
    const int y1 = static_cast<int>(std::ceil((disc.center_mm.y + reach) / cell_mm_));
    const cv::Rect box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & grid;
    if (box.empty()) continue;
    *area = area->empty() ? box : (*area | box);
    for (int y = box.y; y < box.y + box.height; ++y)
      for (int x = box.x; x < box.x + box.width; ++x) {
        const double r = std::hypot((x + 0.5) * cell_mm_ - disc.center_mm.x,
                                    (y + 0.5) * cell_mm_ - disc.center_mm.y);
        const double w = std::clamp((reach - r) / std::max(disc.edge_mm, 1e-6), 0.0, 1.0);
        if (w <= 0) continue;
        exchange_h_[static_cast<size_t>(y) * nx_ + x] += static_cast<float>(disc.h * w);
        exchange_ht_[static_cast<size_t>(y) * nx_ + x] +=
            static_cast<float>(disc.h * w * (disc.temperature_c - ambient_c_));
      }
  }
  rasterised_ = *area;
}

void ThermalSurface::Advance(double dt, const std::vector<HeatExchangeDisc>& exchanges) {
  cv::Rect sources;
  RasteriseExchanges(exchanges, &sources);
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / stable_dt_)));
  const cv::Rect grid(0, 0, nx_, ny_);
  for (int s = 0; s < steps; ++s) {
    if (!sources.empty()) active_ = active_.empty() ? sources : (active_ | sources);
    if (active_.empty()) return;
    // Heat moves at most one cell per step: the window grows by one on every side.
    active_ = cv::Rect(active_.x - 1, active_.y - 1, active_.width + 2, active_.height + 2) & grid;
    Step(dt / steps, active_);
    if (++steps_since_shrink_ >= 32) ShrinkActive();
  }
}

void ThermalSurface::ShrinkActive() {
  steps_since_shrink_ = 0;
  constexpr float kNegligible = 1e-5f;  // K
  int x0 = nx_, y0 = ny_, x1 = -1, y1 = -1;
  for (int z = 0; z < layers(); ++z)
    for (int y = active_.y; y < active_.y + active_.height; ++y)
      for (int x = active_.x; x < active_.x + active_.width; ++x)
        if (std::abs(At(z, y, x)) > kNegligible) {
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
  const cv::Rect kept = x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  for (int z = 0; z < layers(); ++z)
    for (int y = active_.y; y < active_.y + active_.height; ++y)
      for (int x = active_.x; x < active_.x + active_.width; ++x)
        if (!kept.contains({x, y}))
          At(z, y, x) = next_[(static_cast<size_t>(z) * ny_ + y) * nx_ + x] = 0.f;
  active_ = kept;
}

void ThermalSurface::Step(double dt, const cv::Rect& window) {
  const int n = layers();
  for (int z = 0; z < n; ++z) {
    const float lateral = static_cast<float>(dt * layer_lateral_[z]);
    const float inv_c = static_cast<float>(dt / layer_capacity_[z]);
    const float g_up = z > 0 ? static_cast<float>(layer_down_[z - 1]) : 0.f;
    const float g_down = static_cast<float>(layer_down_[z]);
    const bool has_below = z + 1 < n;
    for (int y = window.y; y < window.y + window.height; ++y) {
      const int yn = std::max(y - 1, 0), ys = std::min(y + 1, ny_ - 1);  // insulated grid edges
      const float* row = &theta_[(static_cast<size_t>(z) * ny_ + y) * nx_];
      const float* north = &theta_[(static_cast<size_t>(z) * ny_ + yn) * nx_];
      const float* south = &theta_[(static_cast<size_t>(z) * ny_ + ys) * nx_];
      const float* above = z > 0 ? row - static_cast<size_t>(ny_) * nx_ : nullptr;
      const float* below = has_below ? row + static_cast<size_t>(ny_) * nx_ : nullptr;
      float* out = &next_[(static_cast<size_t>(z) * ny_ + y) * nx_];
      const float* ex_h = &exchange_h_[static_cast<size_t>(y) * nx_];
      const float* ex_ht = &exchange_ht_[static_cast<size_t>(y) * nx_];
      for (int x = window.x; x < window.x + window.width; ++x) {
        const float c = row[x];
        const float w = row[std::max(x - 1, 0)], e = row[std::min(x + 1, nx_ - 1)];
        float flux = g_down * ((has_below ? below[x] : 0.f) - c);
        if (z > 0) {
          flux += g_up * (above[x] - c);
        } else {
          flux += -static_cast<float>(kAirExchange) * c + ex_ht[x] - ex_h[x] * c;
        }
        out[x] = c + lateral * (w + e + north[x] + south[x] - 4 * c) + inv_c * flux;
      }
    }
  }
  // Only the window changed; copy it back so both buffers agree everywhere else.
  for (int z = 0; z < n; ++z)
    for (int y = window.y; y < window.y + window.height; ++y) {
      const size_t offset = (static_cast<size_t>(z) * ny_ + y) * nx_ + window.x;
      std::copy(next_.begin() + offset, next_.begin() + offset + window.width,
                theta_.begin() + offset);
    }
}

double ThermalSurface::TopTemperature(cv::Point2d mm) const {
  const double gx = mm.x / cell_mm_ - 0.5, gy = mm.y / cell_mm_ - 0.5;
  const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
  const double fx = gx - x0, fy = gy - y0;
  const auto sample = [&](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return 0.0;
    return At(0, y, x);
  };
  const double v = (1 - fy) * ((1 - fx) * sample(x0, y0) + fx * sample(x0 + 1, y0)) +
                   fy * ((1 - fx) * sample(x0, y0 + 1) + fx * sample(x0 + 1, y0 + 1));
  return ambient_c_ + v;
}

double ThermalSurface::StoredHeat() const {
  double sum = 0;
  for (int z = 0; z < layers(); ++z)
    for (int y = 0; y < ny_; ++y)
      for (int x = 0; x < nx_; ++x) sum += layer_capacity_[z] * At(z, y, x);
  return sum;
}

}  // namespace handar
