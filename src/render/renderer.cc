#include "render/renderer.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "core/paths.h"
#include "render/gl_api.h"
#include "render/gl_mesh.h"
#include "render/gl_texture.h"
#include "render/gpu_model.h"
#include "render/shader_program.h"

namespace handar {
namespace {

glm::vec3 ToGlm(const cv::Vec3d& v) { return {v[0], v[1], v[2]}; }

glm::mat4 ToGlm(const cv::Matx44d& m) {
  glm::mat4 out;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) out[col][row] = static_cast<float>(m(row, col));
  return out;
}

// One primitive to draw, with everything it needs fixed at queue time.
struct DrawItem {
  const GpuModel* model;
  int mesh, primitive, material;
  glm::mat4 model_view;
  std::vector<glm::mat4> joints;  // empty: not skinned
  float eye_depth;                // -z of the bounds centre, for sorting blended items
  bool blend, double_sided;
  float opacity;
};

struct ShadowItem {
  const GpuModel::ContactShadow* shadow;
  glm::mat4 model_view;
  float strength;
};

// A multisampled colour and depth target of one size, resolved into the context's
// framebuffer (0).
class MultisampleTarget {
 public:
  ~MultisampleTarget() { Release(); }
  // Binds the target for drawing, (re)made for `size` and `samples`.
  void Bind(cv::Size size, int samples) {
    if (size != size_ || samples != samples_) Make(size, samples);
    gl::BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  }
  // Resolves `buffers` (GL_COLOR_BUFFER_BIT, GL_DEPTH_BUFFER_BIT) into framebuffer 0 and
  // leaves framebuffer 0 bound.
  void Resolve(GLbitfield buffers) {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl::BlitFramebuffer(0, 0, size_.width, size_.height, 0, 0, size_.width, size_.height, buffers,
                        GL_NEAREST);
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::CheckError("resolving the multisampled frame");
  }

 private:
  void Make(cv::Size size, int samples) {
    Release();
    gl::GenFramebuffers(1, &framebuffer_);
    gl::GenRenderbuffers(2, renderbuffers_);
    gl::BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    const GLenum formats[] = {GL_RGBA8, GL_DEPTH24_STENCIL8};
    const GLenum attachments[] = {GL_COLOR_ATTACHMENT0, GL_DEPTH_STENCIL_ATTACHMENT};
    for (int k = 0; k < 2; ++k) {
      gl::BindRenderbuffer(GL_RENDERBUFFER, renderbuffers_[k]);
      gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, formats[k], size.width,
                                         size.height);
      gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, attachments[k], GL_RENDERBUFFER,
                                  renderbuffers_[k]);
    }
    if (gl::CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw RuntimeFailure("render: the driver cannot make a " + std::to_string(samples) +
                           "x multisampled framebuffer");
    gl::CheckError("making the multisampled framebuffer");
    size_ = size;
    samples_ = samples;
  }
  void Release() {
    if (framebuffer_) gl::DeleteFramebuffers(1, &framebuffer_);
    if (renderbuffers_[0]) gl::DeleteRenderbuffers(2, renderbuffers_);
    framebuffer_ = 0;
    renderbuffers_[0] = renderbuffers_[1] = 0;
    size_ = cv::Size();
  }

  GLuint framebuffer_ = 0, renderbuffers_[2] = {0, 0};
  cv::Size size_;
  int samples_ = 0;
};

}  // namespace

struct Renderer::Impl {
  explicit Impl(const std::string& dir)
      : pbr(dir + "/pbr.vert", dir + "/pbr.frag"),
        background(dir + "/fullscreen.vert", dir + "/textured.frag"),
        widget(dir + "/widget.vert", dir + "/textured.frag"),
        overlay(dir + "/overlay.vert", dir + "/overlay.frag"),
        occluder(dir + "/fullscreen.vert", dir + "/occluder.frag") {
    fullscreen.set_vertex_count(3);
    const float corners[] = {-0.5f, -0.5f, 0, 0.5f, -0.5f, 0, 0.5f,  0.5f, 0,
                             -0.5f, -0.5f, 0, 0.5f, 0.5f,  0, -0.5f, 0.5f, 0};
    const float uvs[] = {0, 0, 1, 0, 1, 1, 0, 0, 1, 1, 0, 1};
    widget_quad.SetFloats(kPositionAttribute, 3, corners, 6);
    widget_quad.SetFloats(kUv0Attribute, 2, uvs, 6);
    glyphs.Upload(GlyphAtlas::Default().coverage(), TextureParams{});
  }

  void DrawShadows();
  void DrawItems();
  void DrawOccluder();
  void DrawWidgets();
  void DrawImageOverlays();
  // The window rectangle that holds every queued model and shadow; the viewport when
  // one cannot be bounded (skinned, or reaching behind the camera).
  cv::Rect DrawnBounds() const;

  ShaderProgram pbr, background, widget, overlay, occluder;
  DefaultTextures defaults;
  GlMesh fullscreen, widget_quad, overlay_mesh;
  GlTexture background_texture, glyphs, occluder_depth, occluder_coverage;
  bool has_background = false, has_occluder = false;
  int msaa_samples = 0;
  MultisampleTarget multisample;
  std::vector<ShadowItem> shadows;
  cv::Mat background_bgra;  // upload scratch, reused frame to frame
  std::map<std::string, std::unique_ptr<GlTexture>> widget_faces;
  glm::mat4 projection{1.0f};
  double near = 0.01, far = 100;
  LightParams light;
  cv::Size viewport;
  std::vector<DrawItem> items;
  std::vector<OverlayWidget> widgets;
  std::vector<OverlayVertex> overlay_vertices;
  std::vector<float> positions, styles, uvs, colors;  // overlay upload scratch, reused
};

Renderer::Renderer(RenderContext* context, const Options& options) : context_(context) {
  context_->MakeCurrent();
  impl_ =
      std::make_unique<Impl>(options.shader_dir.empty() ? DataPath("shaders") : options.shader_dir);
  if (options.msaa_samples > 1) {
    GLint most = 0;
    gl::GetIntegerv(GL_MAX_SAMPLES, &most);
    impl_->msaa_samples = std::min(options.msaa_samples, static_cast<int>(most));
    if (impl_->msaa_samples < 2) impl_->msaa_samples = 0;
  }
  SetCamera(CameraIntrinsics{}, 0.01, 100);
}

int Renderer::msaa_samples() const { return impl_->msaa_samples; }

Renderer::~Renderer() = default;

void Renderer::SetCamera(const CameraIntrinsics& camera, double near, double far) {
  impl_->projection = ProjectionFromIntrinsics(camera, near, far);
  impl_->near = near;
  impl_->far = far;
}

void Renderer::SetLight(const LightParams& light) { impl_->light = light; }

std::shared_ptr<GpuModel> Renderer::Upload(const GltfModel& model) {
  context_->MakeCurrent();
  return std::make_shared<GpuModel>(model);
}

void Renderer::BeginFrame(const cv::Mat& background) {
  context_->MakeCurrent();
  impl_->viewport = context_->size();
  impl_->items.clear();
  impl_->widgets.clear();
  impl_->overlay_vertices.clear();
  impl_->shadows.clear();
  impl_->has_occluder = false;
  impl_->has_background = !background.empty();
  if (impl_->msaa_samples > 0) impl_->multisample.Bind(impl_->viewport, impl_->msaa_samples);
  gl::Viewport(0, 0, impl_->viewport.width, impl_->viewport.height);
  gl::DepthMask(GL_TRUE);
  gl::ClearColor(0, 0, 0, 1);
  gl::ClearDepth(1.0);
  gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (background.empty()) return;
  if (background.type() != CV_8UC3) throw InputError("render: the background must be BGR8");
  // BGRA is llvmpipe's native layout: the upload is a copy, not a per-pixel swizzle
  // (measured: background upload and draw 3.2 -> 1.5 ms at 640x480).
  cv::cvtColor(background, impl_->background_bgra, cv::COLOR_BGR2BGRA);
  TextureParams params;
  params.bgra = true;
  // A frame of the viewport's size is sampled at texel centres: nearest is exact.
  if (background.size() == impl_->viewport) params.min_filter = params.mag_filter = GL_NEAREST;
  impl_->background_texture.Upload(impl_->background_bgra, params);
  gl::Disable(GL_DEPTH_TEST);
  gl::Disable(GL_BLEND);
  gl::Disable(GL_CULL_FACE);
  impl_->background.Use();
  impl_->background_texture.Bind(0);
  impl_->background.Set("u_texture", 0);
  impl_->background.Set("u_tint", glm::vec4(1.0f));
  impl_->fullscreen.Draw();
}

void Renderer::DrawModel(const GpuModel& gpu, const ModelPose& pose,
                         const cv::Matx44d& model_to_camera, float opacity) {
  const GltfModel& model = gpu.model();
  const glm::mat4 view = OpenCvToGlCamera() * ToGlm(model_to_camera);
  for (int node : gpu.drawn_nodes()) {
    const GltfNode& n = model.nodes[static_cast<size_t>(node)];
    if (n.mesh < 0) continue;
    const GltfMesh& mesh = model.meshes[static_cast<size_t>(n.mesh)];
    for (size_t k = 0; k < mesh.primitives.size(); ++k) {
      const GltfPrimitive& p = mesh.primitives[k];
      DrawItem item{
          &gpu,  n.mesh, static_cast<int>(k), p.material, view * pose.NodeTransform(node), {}, 0.0f,
          false, false, std::clamp(opacity, 0.0f, 1.0f)};
      if (n.skin >= 0 && !p.joints.empty()) item.joints = pose.JointMatrices(n.skin, node);
      const glm::vec4 centre = item.model_view * glm::vec4(0.5f * (p.min + p.max), 1.0f);
      item.eye_depth = -centre.z;
      if (p.material >= 0) {
        const GltfMaterial& m = model.materials[static_cast<size_t>(p.material)];
        item.blend = m.alpha_mode == AlphaMode::kBlend;
        item.double_sided = m.double_sided;
      }
      item.blend = item.blend || item.opacity < 1.0f;
      impl_->items.push_back(std::move(item));
    }
  }
}

void Renderer::DrawContactShadow(const GpuModel& gpu, const ModelPose& pose,
                                 const cv::Matx44d& model_to_camera, float strength) {
  const GpuModel::ContactShadow& shadow = gpu.contact_shadow(pose);
  if (shadow.image.rgba.empty() || strength <= 0) return;
  const ContactShadowImage& s = shadow.image;
  // Only seen from above the base plane: from below, the quad would cover the model.
  const cv::Vec4d base = model_to_camera * cv::Vec4d(0, s.base_y, 0, 1);
  const cv::Vec4d up = model_to_camera * cv::Vec4d(0, 1, 0, 0);
  if (up[0] * -base[0] + up[1] * -base[1] + up[2] * -base[2] <= 0) return;
  // The unit quad's corners (±0.5, ±0.5, 0) onto the base plane: x → x, y → z. It lies a
  // hair below the base so the model's own lowest faces win the depth test.
  const float below = 0.002f * std::max(s.x1 - s.x0, s.z1 - s.z0);
  const glm::mat4 quad(glm::vec4(s.x1 - s.x0, 0, 0, 0), glm::vec4(0, 0, s.z1 - s.z0, 0),
                       glm::vec4(0, 1, 0, 0),
                       glm::vec4(0.5f * (s.x0 + s.x1), s.base_y - below, 0.5f * (s.z0 + s.z1), 1));
  impl_->shadows.push_back({&shadow, OpenCvToGlCamera() * ToGlm(model_to_camera) * quad,
                            std::clamp(strength, 0.0f, 1.0f)});
}

void Renderer::SetOccluder(const cv::Mat& depth, const cv::Mat& coverage) {
  if (depth.type() != CV_32FC1 || coverage.type() != CV_8UC1 || depth.size() != impl_->viewport ||
      coverage.size() != impl_->viewport)
    throw InputError("render: the occluder needs a CV_32F depth and a CV_8U coverage of the "
                     "framebuffer's size");
  TextureParams params;
  params.min_filter = params.mag_filter = GL_NEAREST;
  impl_->occluder_depth.Upload(depth, params);
  impl_->occluder_coverage.Upload(coverage, params);
  impl_->has_occluder = true;
}

void Renderer::DrawOverlay(const Overlay& overlay) {
  impl_->widgets.insert(impl_->widgets.end(), overlay.widgets().begin(), overlay.widgets().end());
  impl_->overlay_vertices.insert(impl_->overlay_vertices.end(), overlay.vertices().begin(),
                                 overlay.vertices().end());
}

void Renderer::Impl::DrawItems() {
  // Opaque and masked first in queue order, then blended from far to near (spec 3.9.4).
  std::stable_sort(items.begin(), items.end(), [](const DrawItem& a, const DrawItem& b) {
    if (a.blend != b.blend) return !a.blend;
    return a.blend && a.eye_depth > b.eye_depth;
  });
  pbr.Use();
  pbr.Set("u_projection", projection);
  const glm::vec3 toward_light = ToGlm(light.toward_light) * glm::vec3(1, -1, -1);
  pbr.Set("u_light_direction", glm::normalize(toward_light));
  pbr.Set("u_light_radiance", ToGlm(light.color) * static_cast<float>(light.intensity));
  pbr.Set("u_sky_radiance", ToGlm(light.sky) * static_cast<float>(light.ambient));
  pbr.Set("u_ground_radiance", ToGlm(light.ground) * static_cast<float>(light.ambient));
  pbr.Set("u_up", glm::vec3(0, 1, 0));  // the camera's up, -y in OpenCV's frame
  pbr.Set("u_exposure", static_cast<float>(light.exposure));
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  for (const DrawItem& item : items) {
    gl::DepthMask(item.blend ? GL_FALSE : GL_TRUE);
    if (item.blend) {
      gl::Enable(GL_BLEND);
      gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    } else {
      gl::Disable(GL_BLEND);
    }
    if (item.double_sided) {
      gl::Disable(GL_CULL_FACE);
    } else {
      gl::Enable(GL_CULL_FACE);
      gl::CullFace(GL_BACK);
    }
    // A mirroring transform flips the winding of front faces (spec 3.7.4).
    gl::FrontFace(glm::determinant(glm::mat3(item.model_view)) < 0 ? GL_CW : GL_CCW);
    pbr.Set("u_model_view", item.model_view);
    pbr.Set("u_normal_matrix", glm::transpose(glm::inverse(glm::mat3(item.model_view))));
    pbr.Set("u_skinned", item.joints.empty() ? 0 : 1);
    pbr.Set("u_opacity", item.opacity);
    if (!item.joints.empty())
      pbr.Set("u_joints", item.joints.data(), static_cast<int>(item.joints.size()));
    const GlMesh& mesh = item.model->mesh(item.mesh, item.primitive);
    item.model->BindMaterial(item.material, mesh.has(kTangentAttribute), defaults, &pbr);
    if (!mesh.has(kColorAttribute)) gl::VertexAttrib4f(kColorAttribute, 1, 1, 1, 1);
    if (!mesh.has(kUv0Attribute)) gl::VertexAttrib4f(kUv0Attribute, 0, 0, 0, 1);
    mesh.Draw();
  }
  gl::FrontFace(GL_CCW);
  gl::DepthMask(GL_TRUE);
}

void Renderer::Impl::DrawShadows() {
  if (shadows.empty()) return;
  // Written into the depth buffer: the palm the shadow falls on (an occluder just
  // behind the base plane) must not draw over it.
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  gl::DepthMask(GL_TRUE);
  gl::Enable(GL_BLEND);
  gl::Disable(GL_CULL_FACE);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  widget.Use();
  widget.Set("u_texture", 0);
  for (const ShadowItem& s : shadows) {
    widget.Set("u_model_view_projection", projection * s.model_view);
    widget.Set("u_tint", glm::vec4(1, 1, 1, s.strength));
    s.shadow->texture.Bind(0);
    widget_quad.Draw();
  }
}

cv::Rect Renderer::Impl::DrawnBounds() const {
  const cv::Rect all(0, 0, viewport.width, viewport.height);
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  const auto add = [&](const glm::mat4& model_view, const glm::vec3& lo, const glm::vec3& hi) {
    for (int k = 0; k < 8; ++k) {
      const glm::vec4 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z,
                             1.0f);
      const glm::vec4 clip = projection * model_view * corner;
      if (clip.w <= static_cast<float>(near)) return false;
      const float x = (clip.x / clip.w * 0.5f + 0.5f) * viewport.width;
      const float y = (clip.y / clip.w * 0.5f + 0.5f) * viewport.height;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    return true;
  };
  for (const DrawItem& item : items) {
    const GltfPrimitive& p = item.model->model()
                                 .meshes[static_cast<size_t>(item.mesh)]
                                 .primitives[static_cast<size_t>(item.primitive)];
    if (!item.joints.empty() || !add(item.model_view, p.min, p.max)) return all;
  }
  for (const ShadowItem& s : shadows)
    if (!add(s.model_view, glm::vec3(-0.5f, -0.5f, 0), glm::vec3(0.5f, 0.5f, 0))) return all;
  if (x1 < x0) return cv::Rect();
  // GL window coordinates: rows from the bottom, as glScissor takes them.
  const cv::Rect box(cv::Point(static_cast<int>(std::floor(x0)) - 1,
                               static_cast<int>(std::floor(y0)) - 1),
                     cv::Point(static_cast<int>(std::ceil(x1)) + 2,
                               static_cast<int>(std::ceil(y1)) + 2));
  return box & all;
}

void Renderer::Impl::DrawOccluder() {
  if (!has_occluder || (items.empty() && shadows.empty())) return;
  const cv::Rect box = DrawnBounds();
  if (box.empty()) return;
  gl::Enable(GL_SCISSOR_TEST);
  gl::Scissor(box.x, box.y, box.width, box.height);
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  gl::DepthMask(GL_FALSE);
  gl::Disable(GL_CULL_FACE);
  gl::Enable(GL_BLEND);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  occluder.Use();
  background_texture.Bind(0);
  occluder_depth.Bind(1);
  occluder_coverage.Bind(2);
  occluder.Set("u_frame", 0);
  occluder.Set("u_depth", 1);
  occluder.Set("u_coverage", 2);
  occluder.Set("u_frame_weight", has_background ? 1.0f : 0.0f);
  // Window depth of a distance z along the axis: f/(f-n) - f n / ((f-n) z).
  occluder.Set("u_depth_scale", glm::vec2(far / (far - near), far * near / (far - near)));
  fullscreen.Draw();
  gl::Disable(GL_SCISSOR_TEST);
  gl::DepthMask(GL_TRUE);
}

void Renderer::Impl::DrawWidgets() {
  if (widgets.empty()) return;
  if (widget_faces.size() > 256) widget_faces.clear();
  gl::Enable(GL_DEPTH_TEST);
  gl::Enable(GL_BLEND);
  gl::Disable(GL_CULL_FACE);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  widget.Use();
  widget.Set("u_texture", 0);
  for (const OverlayWidget& w : widgets) {
    const std::string key =
        w.text + "|" + std::to_string(w.size.width / w.size.height) + "|" +
        std::to_string(w.background[0] + 256 * (w.background[1] + 256 * w.background[2])) + "|" +
        std::to_string(w.text_color[0] + 256 * (w.text_color[1] + 256 * w.text_color[2]));
    std::unique_ptr<GlTexture>& face = widget_faces[key];
    if (!face) {
      face = std::make_unique<GlTexture>();
      TextureParams params;
      params.min_filter = GL_LINEAR_MIPMAP_LINEAR;
      face->Upload(RenderWidgetFace(w, 256), params);
    }
    const glm::mat4 model_view =
        OpenCvToGlCamera() * ToGlm(PoseMatrix(w.rvec, w.tvec)) *
        glm::scale(glm::mat4(1.0f), glm::vec3(w.size.width, w.size.height, 1));
    widget.Set("u_model_view_projection", projection * model_view);
    widget.Set("u_tint", glm::vec4(1, 1, 1, w.alpha));
    face->Bind(0);
    widget_quad.Draw();
  }
}

void Renderer::Impl::DrawImageOverlays() {
  if (overlay_vertices.empty()) return;
  positions.clear(), styles.clear(), uvs.clear(), colors.clear();
  for (const OverlayVertex& v : overlay_vertices) {
    positions.insert(positions.end(), {v.position.x, v.position.y, 0.0f});
    styles.insert(styles.end(), {v.style, 0.0f, 0.0f});
    uvs.insert(uvs.end(), {v.uv.x, v.uv.y});
    colors.insert(colors.end(), {v.color.r, v.color.g, v.color.b, v.color.a});
  }
  const size_t n = overlay_vertices.size();
  overlay_mesh.SetFloats(kPositionAttribute, 3, positions.data(), n);
  overlay_mesh.SetFloats(kNormalAttribute, 3, styles.data(), n);
  overlay_mesh.SetFloats(kUv0Attribute, 2, uvs.data(), n);
  overlay_mesh.SetFloats(kColorAttribute, 4, colors.data(), n);
  gl::Disable(GL_DEPTH_TEST);
  gl::Disable(GL_CULL_FACE);
  gl::Enable(GL_BLEND);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  overlay.Use();
  overlay.Set("u_viewport", glm::vec2(viewport.width, viewport.height));
  overlay.Set("u_glyphs", 0);
  glyphs.Bind(0);
  overlay_mesh.Draw();
}

void Renderer::EndFrame() {
  context_->MakeCurrent();
  impl_->DrawShadows();
  impl_->DrawItems();
  impl_->DrawOccluder();
  impl_->DrawWidgets();
  impl_->DrawImageOverlays();
  impl_->items.clear();
  impl_->widgets.clear();
  impl_->overlay_vertices.clear();
  impl_->shadows.clear();
  gl::CheckError("drawing the frame");
  // Colour only: the depth is resolved when it is read.
  if (impl_->msaa_samples > 0) impl_->multisample.Resolve(GL_COLOR_BUFFER_BIT);
}

void Renderer::ReadColor(cv::Mat* bgr) { context_->ReadColor(bgr); }

void Renderer::ReadDepth(cv::Mat* metric_depth) {
  if (impl_->msaa_samples > 0) impl_->multisample.Resolve(GL_DEPTH_BUFFER_BIT);
  cv::Mat window;
  context_->ReadDepth(&window);
  LinearizeDepth(window, impl_->near, impl_->far, metric_depth);
}

cv::Matx44d PoseMatrix(const cv::Vec3d& rvec, const cv::Vec3d& tvec, double scale) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  return cv::Matx44d(r(0, 0) * scale, r(0, 1) * scale, r(0, 2) * scale, tvec[0], r(1, 0) * scale,
                     r(1, 1) * scale, r(1, 2) * scale, tvec[1], r(2, 0) * scale, r(2, 1) * scale,
                     r(2, 2) * scale, tvec[2], 0, 0, 0, 1);
}

}  // namespace handar
