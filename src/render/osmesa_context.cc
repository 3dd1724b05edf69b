// The off-screen backend: an OSMesa core-profile context rendering into client memory.
// osmesa.h pulls in GL/gl.h; this file calls no gl* function, only OSMesa*, so no GL
// symbol of libOSMesa is bound directly (see gl_api.h).
#include <GL/osmesa.h>

#include <cstdlib>
#include <vector>

#include "core/errors.h"
#include "render/render_context.h"

namespace handar {
namespace {

void* OsmesaProcAddress(const char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

class OsmesaContext : public RenderContext {
 public:
  explicit OsmesaContext(cv::Size size) {
    CheckRenderSize(size, kMaxSide);
    // One rasteriser thread: llvmpipe's tiling across threads is deterministic, but a
    // fixed count keeps timing and results independent of the machine's core count.
    setenv("LP_NUM_THREADS", "1", 0);
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              8,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              3,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_)
      throw RuntimeFailure("render: OSMesa could not create an OpenGL 3.3 core context");
    Resize(size);
  }
  ~OsmesaContext() override {
    Unbind();
    OSMesaDestroyContext(context_);
  }

  void Bind() override {
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, size_.width, size_.height))
      throw RuntimeFailure("render: OSMesaMakeCurrent failed");
    UseProcAddress(&OsmesaProcAddress);
  }
  cv::Size size() const override { return size_; }
  void Resize(cv::Size size) override {
    CheckRenderSize(size, kMaxSide);
    size_ = size;
    buffer_.assign(static_cast<size_t>(size.width) * size.height * 4, 0);
    Unbind();  // the buffer moved: bind it again
    MakeCurrent();
  }
  void Present() override {}

 private:
  static constexpr int kMaxSide = 8192;
  OSMesaContext context_ = nullptr;
  cv::Size size_;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<RenderContext> CreateOsmesaContext(cv::Size size) {
  return std::make_unique<OsmesaContext>(size);
}

}  // namespace handar
