#version 330 core
// Overlay vertices in OpenCV image pixels (x right, y down, pixel centres at integers)
// to normalised device coordinates; a_normal.x carries the style (0 solid, 1 disc,
// 2 glyph).
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv0;
in vec4 a_color;
uniform vec2 u_viewport;
out vec2 v_uv0;
out vec4 v_color;
flat out int v_style;

void main() {
  v_uv0 = a_uv0;
  v_color = a_color;
  v_style = int(a_normal.x + 0.5);
  vec2 ndc = vec2(2.0 * (a_position.x + 0.5) / u_viewport.x - 1.0,
                  1.0 - 2.0 * (a_position.y + 0.5) / u_viewport.y);
  gl_Position = vec4(ndc, 0.0, 1.0);
}
