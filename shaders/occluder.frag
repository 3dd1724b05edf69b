#version 330 core
// What the camera frame shows in front of the models (Renderer::SetOccluder): where the
// occluder is nearer than what was drawn (the depth test), the frame shows again,
// blended by the occluder's coverage.
in vec2 v_uv0;
uniform sampler2D u_frame;     // the background frame
uniform sampler2D u_depth;     // distance along the optical axis, 0: nothing
uniform sampler2D u_coverage;  // 1 inside, less at the soft edge
uniform float u_frame_weight;  // 0: a black background
uniform vec2 u_depth_scale;    // window depth = x - y / distance
out vec4 frag_color;

void main() {
  float z = texture(u_depth, v_uv0).r;
  float c = texture(u_coverage, v_uv0).r;
  if (z <= 0.0 || c <= 0.0) discard;
  gl_FragDepth = clamp(u_depth_scale.x - u_depth_scale.y / z, 0.0, 1.0);
  frag_color = vec4(texture(u_frame, v_uv0).rgb * u_frame_weight, c);
}
