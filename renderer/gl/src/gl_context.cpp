#include "imuposer/gl/gl_context.h"

#include "gl_api.h"
#include "imuposer/core/error.h"

namespace imuposer {

std::string gl::Api::load(const std::function<void*(const char*)>& get_proc) {
#define IMUPOSER_GL_LOAD(type, name)                   \
  name = reinterpret_cast<type>(get_proc("gl" #name)); \
  if (!name) return "gl" #name;
  IMUPOSER_GL_FUNCTIONS(IMUPOSER_GL_LOAD)
#undef IMUPOSER_GL_LOAD
  return "";
}

GlBackend parse_gl_backend(const std::string& text) {
  if (text == "auto") return GlBackend::automatic;
  if (text == "osmesa") return GlBackend::osmesa;
  if (text == "egl") return GlBackend::egl;
  throw InputError("unknown GL back end '" + text + "' (expected auto, osmesa or egl)");
}

std::string to_string(GlBackend b) {
  switch (b) {
    case GlBackend::automatic:
      return "auto";
    case GlBackend::osmesa:
      return "osmesa";
    case GlBackend::egl:
      return "egl";
  }
  return "";
}

GlContext::GlContext() : api_(std::make_unique<gl::Api>()) {}
GlContext::~GlContext() = default;

void GlContext::load_api(const std::function<void*(const char*)>& get_proc, GlBackend backend) {
  backend_ = backend;
  const std::string missing = api_->load(get_proc);
  if (!missing.empty()) throw InputError(to_string(backend) + ": OpenGL function " + missing + " is unavailable");
  const auto* renderer = reinterpret_cast<const char*>(api_->GetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(api_->GetString(GL_VERSION));
  description_ = std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?");
}

std::unique_ptr<GlContext> create_gl_context(GlBackend backend) {
  if (backend == GlBackend::osmesa) return create_osmesa_context();
  if (backend == GlBackend::egl) return create_egl_context();
  std::string why;
  try {
    return create_osmesa_context();
  } catch (const InputError& e) {
    why = e.what();
  }
  try {
    return create_egl_context();
  } catch (const InputError& e) {
    throw InputError("no off-screen OpenGL context could start (" + why + "; " + e.what() + ")");
  }
}

}  // namespace imuposer
