#version 330 core
// A texture drawn as stored (display-referred colours: camera frames, widget faces).
in vec2 v_uv0;
uniform sampler2D u_texture;
uniform vec4 u_tint;
out vec4 frag_color;

void main() { frag_color = texture(u_texture, v_uv0) * u_tint; }
