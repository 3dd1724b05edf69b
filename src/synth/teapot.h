// The Utah teapot as triangles: Newell's 32 bicubic Bezier patches (1975, public
// domain; teapot_patches.inc) evaluated on a grid per patch, with analytic normals
// from the patch derivatives and per-patch texture coordinates.
#pragma once

#include "render/gltf_model.h"

namespace handar {

// The teapot as one primitive, glTF axes (y up), standing on y = 0, the spout toward
// +x, `scale` model units per teapot unit (the original is 3.15 units tall).
// `segments` is the grid resolution of each patch along u and v.
GltfPrimitive TessellateTeapot(int segments, double scale);

}  // namespace handar
