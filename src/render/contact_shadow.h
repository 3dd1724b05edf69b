// The contact shadow of a model on the plane of its base: what ties a model standing on
// the palm to it. Seen from straight above (glTF +y down onto the base plane), each
// triangle covers its footprint, darker the nearer it comes to the plane; the footprint
// is then blurred. The renderer draws the image as a dark, blended quad on the base
// plane under the model (Renderer::DrawContactShadow).
#pragma once

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "render/gltf_model.h"
#include "render/model_pose.h"

namespace handar {

struct ContactShadowImage {
  cv::Mat rgba;            // CV_8UC4: black, alpha = shadow density; row 0 at z = z0
  float x0 = 0, x1 = 0;    // the quad's extent in model units along x ...
  float z0 = 0, z1 = 0;    // ... and along z
  float base_y = 0;        // the model's lowest y: the plane the quad lies in
};

// `size`: the image's side in pixels. A model without triangles gives an empty image.
ContactShadowImage MakeContactShadow(const GltfModel& model, const ModelPose& pose, int size = 128);

}  // namespace handar
