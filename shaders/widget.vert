#version 330 core
// A flat textured quad placed in 3D (a widget on a surface).
in vec3 a_position;
in vec2 a_uv0;
uniform mat4 u_model_view_projection;
out vec2 v_uv0;

void main() {
  v_uv0 = a_uv0;
  gl_Position = u_model_view_projection * vec4(a_position, 1.0);
}
