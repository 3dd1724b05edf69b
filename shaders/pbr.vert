#version 330 core
// Model vertices: optional linear-blend skinning (glTF 2.0 spec 3.7.3), then the
// node's model-view and the intrinsics projection (src/render/camera.h).
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv0;
in vec4 a_color;
in uvec4 a_joints;
in vec4 a_weights;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform bool u_skinned;
uniform mat4 u_joints[64];

out vec3 v_position;  // eye space (GL: looking down -z)
out vec3 v_normal;
out vec2 v_uv0;
out vec4 v_color;

void main() {
  mat4 skin = mat4(1.0);
  if (u_skinned) {
    skin = a_weights.x * u_joints[a_joints.x] + a_weights.y * u_joints[a_joints.y] +
           a_weights.z * u_joints[a_joints.z] + a_weights.w * u_joints[a_joints.w];
  }
  mat4 model_view = u_model_view * skin;
  vec4 eye = model_view * vec4(a_position, 1.0);
  v_position = eye.xyz;
  v_normal = transpose(inverse(mat3(model_view))) * a_normal;
  v_uv0 = a_uv0;
  v_color = a_color;
  gl_Position = u_projection * eye;
}
