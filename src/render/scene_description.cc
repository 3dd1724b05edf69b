#include "render/scene_description.h"

#include <algorithm>

#include <glm/gtc/quaternion.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/errors.h"
#include "core/paths.h"

namespace handar {
namespace {

using nlohmann::json;

// Reads JSON fields with errors naming the key path.
class Fields {
 public:
  Fields(const json& object, std::string where) : object_(object), where_(std::move(where)) {
    if (!object.is_object()) Fail("must be an object");
  }
  [[noreturn]] void Fail(const std::string& message) const {
    throw InputError(where_ + " " + message);
  }
  bool has(const char* key) const {
    asked_.insert(key);
    return object_.contains(key);
  }
  // A key nobody asked for is a typo or a feature this version lacks: say so.
  void RejectUnknownKeys() const {
    for (const auto& item : object_.items())
      if (!asked_.count(item.key())) Fail("has an unknown key \"" + item.key() + "\"");
  }
  const json& at(const char* key) const {
    if (!has(key)) Fail("needs \"" + std::string(key) + "\"");
    return object_.at(key);
  }
  std::string Path(const char* key) const { return where_ + "." + key; }

  double Number(const char* key, double fallback) const {
    if (!has(key)) return fallback;
    if (!at(key).is_number()) Fields(object_, Path(key)).Fail("must be a number");
    return at(key).get<double>();
  }
  std::string String(const char* key, const std::string& fallback = "") const {
    if (!has(key)) return fallback;
    if (!at(key).is_string()) Fields(object_, Path(key)).Fail("must be a string");
    return at(key).get<std::string>();
  }
  std::vector<double> Numbers(const char* key, size_t count) const {
    const json& v = at(key);
    if (!v.is_array() || (count && v.size() != count))
      throw InputError(Path(key) + " must be an array of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const json& x : v) {
      if (!x.is_number()) throw InputError(Path(key) + " must hold numbers");
      out.push_back(x.get<double>());
    }
    return out;
  }
  cv::Vec3d Vec3(const char* key, const cv::Vec3d& fallback) const {
    if (!has(key)) return fallback;
    const std::vector<double> v = Numbers(key, 3);
    return {v[0], v[1], v[2]};
  }
  cv::Point2f Point(const char* key) const {
    const std::vector<double> v = Numbers(key, 2);
    return {static_cast<float>(v[0]), static_cast<float>(v[1])};
  }
  // Each element of array `key` as Fields.
  std::vector<Fields> Array(const char* key) const {
    std::vector<Fields> out;
    if (!has(key)) return out;
    if (!at(key).is_array()) Fields(object_, Path(key)).Fail("must be an array");
    for (size_t i = 0; i < at(key).size(); ++i)
      out.emplace_back(at(key)[i], Path(key) + "[" + std::to_string(i) + "]");
    return out;
  }

 private:
  const json& object_;
  std::string where_;
  mutable std::set<std::string> asked_;
};

SceneModel ParseModel(const Fields& f) {
  SceneModel m;
  m.file = f.String("file");
  if (m.file.empty()) f.Fail("needs \"file\"");
  m.rvec = f.Vec3("rvec", {0, 0, 0});
  m.tvec = f.Vec3("tvec", {0, 0, 0.5});
  m.scale = f.Number("scale", 1.0);
  for (const Fields& j : f.Array("joints")) {
    m.joints.push_back({j.String("name"), j.Vec3("rotation_deg", {0, 0, 0})});
    j.RejectUnknownKeys();
  }
  for (const Fields& c : f.Array("chains")) {
    JointChain chain;
    if (!c.at("joints").is_array()) c.Fail("needs \"joints\": an array of joint names");
    for (const json& name : c.at("joints")) {
      if (!name.is_string()) c.Fail("needs \"joints\": an array of joint names");
      chain.joints.push_back(name.get<std::string>());
    }
    chain.axis = c.Vec3("axis", {1, 0, 0});
    chain.angles_deg = c.Numbers("angles_deg", 0);
    c.RejectUnknownKeys();
    m.chains.push_back(chain);
  }
  m.animation = static_cast<int>(f.Number("animation", -1));
  m.animation_time = f.Number("animation_time", 0);
  m.in_frame = f.Number("in_frame", 0) != 0;
  m.shadow = f.Number("shadow", 0);
  f.RejectUnknownKeys();
  return m;
}

cv::Scalar Color(const Fields& f, const cv::Scalar& fallback) {
  if (!f.has("color")) return fallback;
  const std::vector<double> c = f.Numbers("color", 3);
  return {c[0], c[1], c[2]};
}

void ParseOverlay(const Fields& f, const CameraIntrinsics& camera, Overlay* overlay) {
  for (const Fields& p : f.Array("points")) {
    overlay->AddPoint(p.Point("at"), static_cast<float>(p.Number("radius", 4)),
                      Color(p, {0, 255, 255}), static_cast<float>(p.Number("alpha", 1)));
    p.RejectUnknownKeys();
  }
  for (const Fields& p : f.Array("polylines")) {
    std::vector<cv::Point2f> points;
    const std::vector<double> xy = p.Numbers("points", 0);
    for (size_t i = 0; i + 1 < xy.size(); i += 2)
      points.emplace_back(static_cast<float>(xy[i]), static_cast<float>(xy[i + 1]));
    overlay->AddPolyline(points, p.Number("closed", 0) != 0,
                         static_cast<float>(p.Number("thickness", 2)), Color(p, {0, 255, 0}),
                         static_cast<float>(p.Number("alpha", 1)));
    p.RejectUnknownKeys();
  }
  for (const Fields& t : f.Array("texts")) {
    overlay->AddText(t.Point("at"), t.String("text"), static_cast<float>(t.Number("height", 20)),
                     Color(t, {255, 255, 255}), static_cast<float>(t.Number("alpha", 1)));
    t.RejectUnknownKeys();
  }
  for (const Fields& a : f.Array("axes")) {
    overlay->AddAxes(camera, a.Vec3("rvec", {0, 0, 0}), a.Vec3("tvec", {0, 0, 0.5}),
                     static_cast<float>(a.Number("length", 0.05)),
                     static_cast<float>(a.Number("thickness", 3)));
    a.RejectUnknownKeys();
  }
  for (const Fields& w : f.Array("widgets")) {
    OverlayWidget widget;
    widget.rvec = w.Vec3("rvec", {0, 0, 0});
    widget.tvec = w.Vec3("tvec", {0, 0, 0.5});
    const std::vector<double> size = w.Numbers("size", 2);
    widget.size = cv::Size2f(static_cast<float>(size[0]), static_cast<float>(size[1]));
    widget.text = w.String("text");
    widget.background = Color(w, widget.background);
    widget.alpha = static_cast<float>(w.Number("alpha", widget.alpha));
    w.RejectUnknownKeys();
    overlay->AddWidget(widget);
  }
  f.RejectUnknownKeys();
}

SceneDescription ParseScene(const Fields& f) {
  SceneDescription s;
  s.name = f.String("name");
  if (s.name.empty() || s.name.find_first_of("/\\. ") != std::string::npos)
    f.Fail("needs a \"name\" without '/', '\\', '.' or spaces (it names the golden PNG)");
  const Fields k(f.at("intrinsics"), f.Path("intrinsics"));
  const std::vector<double> size = f.Numbers("size", 2);
  s.camera = {k.Number("fx", 0), k.Number("fy", 0),         k.Number("cx", 0),
              k.Number("cy", 0), static_cast<int>(size[0]), static_cast<int>(size[1])};
  k.RejectUnknownKeys();
  s.near = f.Number("near", s.near);
  s.far = f.Number("far", s.far);
  s.background = f.String("background");
  if (f.has("light")) {
    const Fields l(f.at("light"), f.Path("light"));
    s.light.toward_light = l.Vec3("toward_light", s.light.toward_light);
    s.light.intensity = l.Number("intensity", s.light.intensity);
    s.light.ambient = l.Number("ambient", s.light.ambient);
    s.light.exposure = l.Number("exposure", s.light.exposure);
    l.RejectUnknownKeys();
  }
  for (const Fields& m : f.Array("models")) s.models.push_back(ParseModel(m));
  if (f.has("overlay"))
    ParseOverlay(Fields(f.at("overlay"), f.Path("overlay")), s.camera, &s.overlay);
  s.min_psnr_db = f.Number("min_psnr_db", 0);
  s.max_pixel_error = f.Number("max_pixel_error", 0);
  s.msaa = static_cast<int>(f.Number("msaa", 0));
  f.RejectUnknownKeys();
  return s;
}

glm::quat EulerXyz(const cv::Vec3d& degrees) {
  const glm::vec3 r = glm::radians(glm::vec3(degrees[0], degrees[1], degrees[2]));
  return glm::angleAxis(r.z, glm::vec3(0, 0, 1)) * glm::angleAxis(r.y, glm::vec3(0, 1, 0)) *
         glm::angleAxis(r.x, glm::vec3(1, 0, 0));
}

}  // namespace

std::vector<SceneDescription> ParseScenes(const json& scenes, const std::string& where) {
  if (!scenes.is_array() || scenes.empty())
    throw InputError(where + ": \"scenes\" must be a non-empty array");
  std::vector<SceneDescription> out;
  for (size_t i = 0; i < scenes.size(); ++i)
    out.push_back(ParseScene(Fields(scenes[i], where + ": scenes[" + std::to_string(i) + "]")));
  return out;
}

const SceneRenderer::LoadedModel& SceneRenderer::Load(const std::string& file,
                                                      std::vector<std::string>* unsupported) {
  auto it = models_.find(file);
  if (it != models_.end()) return it->second;
  LoadedModel loaded;
  loaded.model = std::make_unique<GltfModel>(LoadGltf(DataPath(file)));
  loaded.gpu = renderer_->Upload(*loaded.model);
  if (unsupported)
    for (const std::string& feature : loaded.model->unsupported)
      unsupported->emplace_back(file).append(": ").append(feature);
  return models_.emplace(file, std::move(loaded)).first->second;
}

void SceneRenderer::Render(const SceneDescription& scene, cv::Mat* bgr,
                           std::vector<std::string>* unsupported) {
  const cv::Size size(scene.camera.width, scene.camera.height);
  if (scene.msaa > 0 && !multisampled_)
    throw InputError("render: scene " + scene.name + " asks for msaa, and no multisampled "
                     "renderer was given");
  Renderer& renderer = scene.msaa > 0 ? *multisampled_ : *renderer_;
  if (renderer.context().size() != size) renderer.context().Resize(size);
  renderer.SetCamera(scene.camera, scene.near, scene.far);
  renderer.SetLight(scene.light);
  cv::Mat background;
  if (!scene.background.empty()) {
    cv::Mat& cached = backgrounds_[scene.background + "@" + std::to_string(size.width)];
    if (cached.empty()) {
      const cv::Mat photo = cv::imread(DataPath(scene.background), cv::IMREAD_COLOR);
      if (photo.empty()) throw InputError("render: cannot read background " + scene.background);
      cv::resize(photo, cached, size, 0, 0, cv::INTER_AREA);
    }
    background = cached;
  }
  std::vector<ModelPose> poses;
  poses.reserve(scene.models.size());
  for (const SceneModel& m : scene.models) {
    const LoadedModel& loaded = Load(m.file, unsupported);
    poses.emplace_back(*loaded.model);
    ModelPose& pose = poses.back();
    if (m.animation >= 0) pose.Animate(m.animation, m.animation_time);
    for (const JointRotation& j : m.joints)
      pose.SetJointRotation(j.joint, EulerXyz(j.rotation_deg));
    for (const JointChain& c : m.chains) {
      std::vector<float> radians;
      for (double a : c.angles_deg) radians.push_back(static_cast<float>(a * M_PI / 180));
      BendChain(c.joints, radians, glm::normalize(glm::vec3(c.axis[0], c.axis[1], c.axis[2])),
                &pose);
    }
  }
  // The camera frame: the background with the in_frame models drawn into it, whose depth
  // (with a soft edge of a pixel at the border) then hides the others.
  const auto draw = [&](bool in_frame) {
    for (size_t i = 0; i < scene.models.size(); ++i) {
      const SceneModel& m = scene.models[i];
      if (m.in_frame != in_frame) continue;
      const LoadedModel& loaded = Load(m.file, unsupported);
      const cv::Matx44d place = PoseMatrix(m.rvec, m.tvec, m.scale);
      if (m.shadow > 0)
        renderer.DrawContactShadow(*loaded.gpu, poses[i], place, static_cast<float>(m.shadow));
      renderer.DrawModel(*loaded.gpu, poses[i], place);
    }
  };
  const bool has_frame = std::any_of(scene.models.begin(), scene.models.end(),
                                     [](const SceneModel& m) { return m.in_frame; });
  if (has_frame) {
    renderer.BeginFrame(background);
    draw(true);
    renderer.EndFrame();
    renderer.ReadColor(&frame_);
    renderer.ReadDepth(&depth_);
    cv::compare(depth_, 0, coverage_, cv::CMP_GT);
    // Half a percent farther: a model standing on the frame's surface, and its shadow,
    // stay in front of it (about 2 mm at 0.4 m, as the marker's palm in the live view).
    depth_ *= 1.005;
    cv::Mat soft;
    cv::blur(coverage_, soft, {3, 3});
    soft.copyTo(coverage_, coverage_);
    background = frame_;
  }
  renderer.BeginFrame(background);
  if (has_frame) renderer.SetOccluder(depth_, coverage_);
  draw(false);
  renderer.DrawOverlay(scene.overlay);
  renderer.EndFrame();
  renderer.ReadColor(bgr);
}

}  // namespace handar
