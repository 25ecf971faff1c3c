// A linked GLSL program (vertex + fragment) and its uniform lookups.
#pragma once
#include <string>

#include "gl_api.h"

namespace imuposer::gl {

class Program {
 public:
  // Compiles and links; throws std::runtime_error with the GLSL log (a bug, not a user error).
  Program(const Api& gl, const std::string& vertex_source, const std::string& fragment_source, const char* name);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  void use() const { gl_.UseProgram(id_); }
  GLint uniform(const char* name) const { return gl_.GetUniformLocation(id_, name); }

 private:
  const Api& gl_;
  GLuint id_ = 0;
};

}  // namespace imuposer::gl
