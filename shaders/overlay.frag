#version 330 core
// Solid fills, anti-aliased discs (uv in [-1, 1]^2) and glyphs from the atlas (red =
// coverage). Colours are display values, blended over the frame as they are.
in vec2 v_uv0;
in vec4 v_color;
flat in int v_style;
uniform sampler2D u_glyphs;
out vec4 frag_color;

void main() {
  float coverage = 1.0;
  if (v_style == 1) {
    float r = length(v_uv0);
    coverage = clamp((1.0 - r) / max(fwidth(r), 1e-4) + 0.5, 0.0, 1.0);
  } else if (v_style == 2) {
    coverage = texture(u_glyphs, v_uv0).r;
  }
  if (coverage <= 0.0) discard;
  frag_color = vec4(v_color.rgb, v_color.a * coverage);
}
