// Models built in code for the renderer tests: a square of two triangles with a given
// material, so a test controls every vertex and material field.
#pragma once

#include <memory>
#include <string>

#include "render/gltf_model.h"
#include "render/render_context.h"
#include "render/renderer.h"

namespace handar::testing {

// A square of side `size` in the z = 0 plane of its frame, centred at the origin, with
// normals toward -z (toward an OpenCV camera looking down +z), one material.
GltfModel SquareModel(double size, const GltfMaterial& material, bool indexed = true);

// Tangents for the square's normal map (as the loader computes them for files).
void ComputeSquareTangents(GltfModel* model);

// An unlit-looking material: black base, bright emissive `rgb` (linear).
GltfMaterial EmissiveMaterial(const glm::vec3& rgb, AlphaMode mode = AlphaMode::kOpaque,
                              float alpha = 1.0f);

// Off-screen context and renderer of `size`, shared across a test.
struct Offscreen {
  explicit Offscreen(cv::Size size = {640, 480});
  std::unique_ptr<RenderContext> context;
  std::unique_ptr<Renderer> renderer;
};

// Centroid of the pixels whose colour differs from `background` by more than
// `threshold` (any channel); (-1, -1) when none.
cv::Point2d DrawnCentroid(const cv::Mat& bgr, const cv::Vec3b& background, int threshold,
                          int* count = nullptr);

}  // namespace handar::testing
