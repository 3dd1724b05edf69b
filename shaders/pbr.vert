#version 330 core
// Model vertices: optional linear-blend skinning (glTF 2.0 spec 3.7.3), then the
// node's model-view and the intrinsics projection (src/render/camera.h).
in vec3 a_position;
in vec3 a_normal;
in vec2 a_uv0;
in vec4 a_color;
in uvec4 a_joints;
in vec4 a_weights;
in vec4 a_tangent;  // xyz, w = bitangent sign (glTF TANGENT)

uniform mat4 u_model_view;
uniform mat3 u_normal_matrix;  // inverse transpose of u_model_view's 3x3 part
uniform mat4 u_projection;
uniform bool u_skinned;
uniform mat4 u_joints[64];

out vec3 v_position;  // eye space (GL: looking down -z)
out vec3 v_normal;
out vec2 v_uv0;
out vec4 v_color;
out vec4 v_tangent;

void main() {
  vec4 eye;
  if (u_skinned) {
    mat4 skin = a_weights.x * u_joints[a_joints.x] + a_weights.y * u_joints[a_joints.y] +
                a_weights.z * u_joints[a_joints.z] + a_weights.w * u_joints[a_joints.w];
    mat4 model_view = u_model_view * skin;
    eye = model_view * vec4(a_position, 1.0);
    v_normal = transpose(inverse(mat3(model_view))) * a_normal;
    v_tangent = vec4(mat3(model_view) * a_tangent.xyz, a_tangent.w);
  } else {
    eye = u_model_view * vec4(a_position, 1.0);
    v_normal = u_normal_matrix * a_normal;
    v_tangent = vec4(mat3(u_model_view) * a_tangent.xyz, a_tangent.w);
  }
  v_position = eye.xyz;
  v_uv0 = a_uv0;
  v_color = a_color;
  gl_Position = u_projection * eye;
}
