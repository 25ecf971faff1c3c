#include "gl_program.h"

#include <stdexcept>
#include <vector>

namespace imuposer::gl {
namespace {

GLuint compile(const Api& gl, GLenum type, const std::string& text, const std::string& what) {
  const GLuint s = gl.CreateShader(type);
  const char* source = text.c_str();
  gl.ShaderSource(s, 1, &source, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::vector<char> log(4096);
    gl.GetShaderInfoLog(s, static_cast<GLsizei>(log.size()), nullptr, log.data());
    gl.DeleteShader(s);
    throw std::runtime_error(what + " shader: " + log.data());
  }
  return s;
}

}  // namespace

Program::Program(const Api& gl, const std::string& vs, const std::string& fs, const char* name) : gl_(gl) {
  const GLuint v = compile(gl, GL_VERTEX_SHADER, vs, std::string(name) + " vertex");
  const GLuint f = compile(gl, GL_FRAGMENT_SHADER, fs, std::string(name) + " fragment");
  id_ = gl.CreateProgram();
  gl.AttachShader(id_, v);
  gl.AttachShader(id_, f);
  gl.LinkProgram(id_);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::vector<char> log(4096);
    gl.GetProgramInfoLog(id_, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw std::runtime_error(std::string(name) + " program: " + log.data());
  }
}

Program::~Program() {
  gl_.DeleteProgram(id_);
}

}  // namespace imuposer::gl
