#version 330 core
// glTF metallic-roughness shading (spec appendix B): Cook-Torrance with the GGX
// distribution, height-correlated Smith visibility and Schlick's Fresnel for one key
// directional light, plus a hemispherical ambient (sky/ground) for diffuse and an
// analytic split-sum approximation for its specular part (Karis 2014, "Physically
// based shading on mobile"). Linear radiance is tone-mapped (ACES fit, Narkowicz
// 2015) and encoded to sRGB here, since the default framebuffer is not sRGB.
in vec3 v_position;
in vec3 v_normal;
in vec2 v_uv0;
in vec4 v_color;
in vec4 v_tangent;

uniform vec4 u_base_color_factor;
uniform float u_metallic_factor;
uniform float u_roughness_factor;
uniform vec3 u_emissive_factor;
uniform float u_normal_scale;
uniform float u_occlusion_strength;
uniform bool u_has_normal_texture;
// Empty slots are not sampled at all: on llvmpipe every texture fetch costs.
uniform bool u_has_base_color_texture;
uniform bool u_has_metallic_roughness_texture;
uniform bool u_has_occlusion_texture;
uniform bool u_has_emissive_texture;
uniform sampler2D u_base_color_texture;  // sRGB, decoded by the sampler
uniform sampler2D u_metallic_roughness_texture;
uniform sampler2D u_normal_texture;
uniform sampler2D u_occlusion_texture;
uniform sampler2D u_emissive_texture;    // sRGB
uniform int u_alpha_mode;                // 0 opaque, 1 mask, 2 blend
uniform float u_alpha_cutoff;
uniform float u_opacity;                 // the whole model's, 1 unless it fades

uniform vec3 u_light_direction;  // eye space, from the surface toward the light
uniform vec3 u_light_radiance;
uniform vec3 u_sky_radiance;
uniform vec3 u_ground_radiance;
uniform vec3 u_up;               // eye space
uniform float u_exposure;

out vec4 frag_color;

const float kPi = 3.14159265358979;

// The normal map in the vertex tangent frame (glTF 3.9.3: bitangent =
// cross(normal, tangent.xyz) * tangent.w), re-orthogonalised per pixel.
vec3 MappedNormal(vec3 n) {
  if (!u_has_normal_texture) return n;
  vec3 t = normalize(v_tangent.xyz - n * dot(n, v_tangent.xyz));
  vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
  vec3 m = texture(u_normal_texture, v_uv0).xyz * 2.0 - 1.0;
  m.xy *= u_normal_scale;
  return normalize(mat3(t, b, n) * m);
}

vec3 Aces(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 EncodeSrgb(vec3 c) {
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

void main() {
  vec4 base = u_base_color_factor * v_color;
  if (u_has_base_color_texture) base *= texture(u_base_color_texture, v_uv0);
  if (u_alpha_mode == 1 && base.a < u_alpha_cutoff) discard;
  float alpha = u_alpha_mode == 2 ? base.a : 1.0;

  vec4 mr = u_has_metallic_roughness_texture ? texture(u_metallic_roughness_texture, v_uv0)
                                             : vec4(1.0);
  float metallic = clamp(u_metallic_factor * mr.b, 0.0, 1.0);
  float roughness = clamp(u_roughness_factor * mr.g, 0.04, 1.0);
  float a = roughness * roughness;

  vec3 n = MappedNormal(normalize(v_normal));
  if (!gl_FrontFacing) n = -n;  // double-sided materials light their back faces
  vec3 v = normalize(-v_position);
  vec3 l = normalize(u_light_direction);
  vec3 h = normalize(l + v);
  float n_dot_l = max(dot(n, l), 0.0);
  float n_dot_v = max(dot(n, v), 1e-4);
  float n_dot_h = max(dot(n, h), 0.0);
  float v_dot_h = max(dot(v, h), 0.0);

  vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
  float m = 1.0 - v_dot_h, m2 = m * m;
  vec3 fresnel = f0 + (1.0 - f0) * (m2 * m2 * m);
  float a2 = a * a;
  float denominator = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
  float d = a2 / (kPi * denominator * denominator);
  float visibility = 0.5 / (n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2) +
                            n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2) + 1e-6);
  vec3 diffuse_color = base.rgb * (1.0 - metallic);
  vec3 direct = ((1.0 - fresnel) * diffuse_color / kPi + fresnel * d * visibility) *
                u_light_radiance * n_dot_l;

  // Hemispherical ambient: irradiance for diffuse, the mirror direction for specular.
  vec3 irradiance = mix(u_ground_radiance, u_sky_radiance, 0.5 + 0.5 * dot(n, u_up));
  vec3 r = reflect(-v, n);
  vec3 prefiltered = mix(irradiance, mix(u_ground_radiance, u_sky_radiance,
                                         0.5 + 0.5 * dot(r, u_up)), 1.0 - roughness);
  vec4 c0 = vec4(-1.0, -0.0275, -0.572, 0.022), c1 = vec4(1.0, 0.0425, 1.04, -0.04);
  vec4 k = roughness * c0 + c1;
  float a004 = min(k.x * k.x, exp2(-9.28 * n_dot_v)) * k.x + k.y;
  vec2 env = vec2(-1.04, 1.04) * a004 + k.zw;
  float occlusion = u_has_occlusion_texture
                        ? mix(1.0, texture(u_occlusion_texture, v_uv0).r, u_occlusion_strength)
                        : 1.0;
  vec3 ambient = (irradiance * diffuse_color + prefiltered * (f0 * env.x + env.y)) * occlusion;

  vec3 emissive = u_emissive_factor;
  if (u_has_emissive_texture) emissive *= texture(u_emissive_texture, v_uv0).rgb;
  vec3 color = Aces((direct + ambient + emissive) * u_exposure);
  frag_color = vec4(EncodeSrgb(color), alpha * u_opacity);
}
