// The small glTF models bundled in assets/models/, authored here so their content is
// code under review rather than opaque binaries (tools/make_models writes them):
//  - teapot.glb: Newell's teapot with a glazed metallic-roughness material (base colour,
//    metallic/roughness and normal textures, mipmapped);
//  - panels.glb: one quad per material feature: vertex colours (opaque), an alpha-mask
//    lattice, two overlapping alpha-blended glass sheets and a double-sided card seen
//    from its back.
#pragma once

#include "render/gltf_model.h"

namespace handar {

// 10.5 cm tall (1/30 m per teapot unit), `segments` grid cells per patch side: 8 gives
// 4096 triangles, smooth at AR sizes; finer grids mostly cost llvmpipe rasterisation
// time (12: +1.5 ms a frame at 640x480).
GltfModel MakeTeapotModel(int segments = 8);

GltfModel MakePanelsModel();

}  // namespace handar
