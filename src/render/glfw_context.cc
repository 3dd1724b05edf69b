// The window backend: a GLFW window with a core-profile 3.3 context.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <mutex>
#include <string>
#include <vector>

#include "core/errors.h"
#include "render/render_context.h"

namespace handar {
namespace {

std::string& LastGlfwError() {
  static std::string message;
  return message;
}

void OnGlfwError(int, const char* description) { LastGlfwError() = description; }

void* GlfwProcAddress(const char* name) {
  return reinterpret_cast<void*>(glfwGetProcAddress(name));
}

// glfwInit once per process; glfwTerminate at exit destroys what is left.
void InitGlfw() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    glfwSetErrorCallback(&OnGlfwError);
    ok = glfwInit() == GLFW_TRUE;
    if (ok) std::atexit(glfwTerminate);
  });
  if (!ok) throw RuntimeFailure("render: no window system (GLFW: " + LastGlfwError() + ")");
}

class GlfwContext : public RenderContext {
 public:
  GlfwContext(cv::Size size, const std::string& title, bool visible) {
    CheckRenderSize(size, kMaxSide);
    InitGlfw();
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    window_ = glfwCreateWindow(size.width, size.height, title.c_str(), nullptr, nullptr);
    if (!window_)
      throw RuntimeFailure(
          "render: could not open a window with OpenGL 3.3 core (GLFW: " + LastGlfwError() + ")");
    MakeCurrent();
    glfwSwapInterval(0);
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, &GlfwContext::OnKey);
  }
  ~GlfwContext() override {
    Unbind();
    glfwDestroyWindow(window_);
  }

  void Bind() override {
    glfwMakeContextCurrent(window_);
    UseProcAddress(&GlfwProcAddress);
  }
  cv::Size size() const override {
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    return {width, height};
  }
  void Resize(cv::Size size) override {
    CheckRenderSize(size, kMaxSide);
    glfwSetWindowSize(window_, size.width, size.height);
  }
  void Present() override {
    glfwSwapBuffers(window_);
    glfwPollEvents();
  }
  bool IsOpen() const override { return !glfwWindowShouldClose(window_); }
  void TakeKeys(std::vector<int>* keys) override {
    keys->swap(keys_);
    keys_.clear();
  }

 private:
  static void OnKey(GLFWwindow* window, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    auto* self = static_cast<GlfwContext*>(glfwGetWindowUserPointer(window));
    if (key == GLFW_KEY_ESCAPE)
      self->keys_.push_back(27);
    else if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z)
      self->keys_.push_back('a' + (key - GLFW_KEY_A));
    else if (key >= 32 && key < 127)
      self->keys_.push_back(key);
  }

  static constexpr int kMaxSide = 8192;
  GLFWwindow* window_ = nullptr;
  std::vector<int> keys_;
};

}  // namespace

std::unique_ptr<RenderContext> CreateGlfwContext(cv::Size size, const std::string& title,
                                                 bool visible) {
  return std::make_unique<GlfwContext>(size, title, visible);
}

}  // namespace handar
