#include <GL/osmesa.h>

#include <vector>

#include "imuposer/core/error.h"
#include "imuposer/gl/gl_context.h"

namespace imuposer {
namespace {

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw InputError("osmesa: cannot create an OpenGL 3.3 core context");
    make_current();
    load_api([](const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }, GlBackend::osmesa);
  }
  ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
  void make_current() override {
    // Rendering goes to framebuffer objects; OSMesa still needs a (tiny) buffer to be current.
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw InputError("osmesa: cannot make the context current");
  }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(4);
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() {
  return std::make_unique<OsmesaContext>();
}

}  // namespace imuposer
