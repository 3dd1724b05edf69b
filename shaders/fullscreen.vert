#version 330 core
// One triangle covering the viewport, without vertex data (gl_VertexID). Texture row
// 0 (image top) maps to the top of the viewport; at each pixel centre the texture
// coordinate is a texel centre, so a frame of the viewport's size is copied exactly.
out vec2 v_uv0;

void main() {
  vec2 corner = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  v_uv0 = vec2(0.5 * (corner.x + 1.0), 0.5 * (1.0 - corner.y));
  gl_Position = vec4(corner, 1.0, 1.0);
}
