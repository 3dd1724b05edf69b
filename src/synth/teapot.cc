#include "synth/teapot.h"

#include <algorithm>
#include <array>

namespace handar {
namespace {

#include "synth/teapot_patches.inc"

// Cubic Bernstein basis and its derivative at t.
std::array<double, 4> Bernstein(double t) {
  const double s = 1 - t;
  return {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
}
std::array<double, 4> BernsteinDerivative(double t) {
  const double s = 1 - t;
  return {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
}

glm::dvec3 Point(int patch, int i, int j) {  // row i (u), column j (v), teapot z up
  const float* p = kTeapotPoints[kTeapotPatches[patch][4 * i + j]];
  return {p[0], p[1], p[2]};
}

glm::dvec3 Evaluate(int patch, const std::array<double, 4>& bu, const std::array<double, 4>& bv) {
  glm::dvec3 sum(0.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) sum += bu[i] * bv[j] * Point(patch, i, j);
  return sum;
}

// The surface normal at (u, v); at a degenerate corner (a patch edge collapsed to a
// point, as at the lid's knob and the bottom's centre) it is taken just inside.
glm::dvec3 Normal(int patch, double u, double v) {
  for (double inset : {0.0, 1e-3, 1e-2}) {
    const double uu = std::clamp(u, inset, 1 - inset), vv = std::clamp(v, inset, 1 - inset);
    const glm::dvec3 du = Evaluate(patch, BernsteinDerivative(uu), Bernstein(vv));
    const glm::dvec3 dv = Evaluate(patch, Bernstein(uu), BernsteinDerivative(vv));
    const glm::dvec3 n = glm::cross(du, dv);
    if (glm::length(n) > 1e-9) return glm::normalize(n);
  }
  return {0, 0, 1};
}

}  // namespace

GltfPrimitive TessellateTeapot(int segments, double scale) {
  GltfPrimitive out;
  const int n = std::max(segments, 1);
  for (int patch = 0; patch < 32; ++patch) {
    const uint32_t first = static_cast<uint32_t>(out.positions.size());
    for (int a = 0; a <= n; ++a) {
      for (int b = 0; b <= n; ++b) {
        const double u = static_cast<double>(a) / n, v = static_cast<double>(b) / n;
        const glm::dvec3 p = Evaluate(patch, Bernstein(u), Bernstein(v));
        // The data's patches face inward under (du x dv); z up becomes glTF's y up.
        const glm::dvec3 normal = -Normal(patch, u, v);
        out.positions.emplace_back(p.x * scale, p.z * scale, -p.y * scale);
        out.normals.emplace_back(normal.x, normal.z, -normal.y);
        out.uv0.emplace_back(v, u);
      }
    }
    const auto at = [&](int a, int b) { return first + static_cast<uint32_t>(a * (n + 1) + b); };
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        out.indices.insert(out.indices.end(), {at(a, b), at(a, b + 1), at(a + 1, b + 1), at(a, b),
                                               at(a + 1, b + 1), at(a + 1, b)});
  }
  out.min = out.max = out.positions[0];
  for (const glm::vec3& p : out.positions) {
    out.min = glm::min(out.min, p);
    out.max = glm::max(out.max, p);
  }
  return out;
}

}  // namespace handar
