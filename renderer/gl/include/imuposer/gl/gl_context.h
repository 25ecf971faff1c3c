// Off-screen OpenGL 3.3 core contexts behind one interface, with no X server: OSMesa (Mesa's
// llvmpipe; removed in Mesa 25.1) and EGL (surfaceless/device platforms; the path to NVIDIA GPUs).
// The renderer draws into framebuffer objects, so the context's own surface is never read.
#pragma once
#include <functional>
#include <memory>
#include <string>

namespace imuposer {

namespace gl {
struct Api;
}

enum class GlBackend { automatic, osmesa, egl };
GlBackend parse_gl_backend(const std::string& text);  // auto | osmesa | egl; throws InputError
std::string to_string(GlBackend b);

class GlContext {
 public:
  virtual ~GlContext();
  virtual void make_current() = 0;
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
  const std::string& description() const { return description_; }
  GlBackend backend() const { return backend_; }
  const gl::Api& api() const { return *api_; }

 protected:
  GlContext();
  void load_api(const std::function<void*(const char*)>& get_proc, GlBackend backend);

 private:
  std::unique_ptr<gl::Api> api_;
  std::string description_;
  GlBackend backend_ = GlBackend::osmesa;
};

// automatic: OSMesa, then EGL. Throws InputError naming what failed when no context can start.
std::unique_ptr<GlContext> create_gl_context(GlBackend backend);

// One back end (used by create_gl_context); throw InputError when it cannot start.
std::unique_ptr<GlContext> create_osmesa_context();
std::unique_ptr<GlContext> create_egl_context();

}  // namespace imuposer
