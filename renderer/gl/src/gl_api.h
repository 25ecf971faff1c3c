// The OpenGL 3.3 core functions the renderer uses, loaded through the current context's
// GetProcAddress (OSMesa or EGL), so no libGL is linked and the two back ends cannot clash.
#pragma once
#include <GL/glcorearb.h>

#include <functional>

namespace imuposer::gl {

#define IMUPOSER_GL_FUNCTIONS(X)                                                                                       \
  X(PFNGLGETSTRINGPROC, GetString)                                                                                     \
  X(PFNGLGETERRORPROC, GetError) X(PFNGLGETINTEGERVPROC, GetIntegerv) X(PFNGLVIEWPORTPROC, Viewport) X(                \
      PFNGLCLEARCOLORPROC, ClearColor) X(PFNGLCLEARPROC, Clear) X(PFNGLENABLEPROC, Enable)                             \
      X(PFNGLDISABLEPROC, Disable) X(PFNGLDEPTHFUNCPROC, DepthFunc) X(PFNGLCULLFACEPROC, CullFace) X(                  \
          PFNGLPOLYGONOFFSETPROC, PolygonOffset) X(PFNGLFINISHPROC, Finish) X(PFNGLGENBUFFERSPROC, GenBuffers)         \
          X(PFNGLBINDBUFFERPROC, BindBuffer) X(PFNGLBUFFERDATAPROC, BufferData) X(                                     \
              PFNGLDELETEBUFFERSPROC, DeleteBuffers) X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                      \
              X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray) X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) X(       \
                  PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                           \
                  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer) X(PFNGLCREATESHADERPROC, CreateShader) X(       \
                      PFNGLSHADERSOURCEPROC, ShaderSource) X(PFNGLCOMPILESHADERPROC, CompileShader)                    \
                      X(PFNGLGETSHADERIVPROC, GetShaderiv) X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) X(           \
                          PFNGLDELETESHADERPROC, DeleteShader) X(PFNGLCREATEPROGRAMPROC, CreateProgram)                \
                          X(PFNGLATTACHSHADERPROC, AttachShader) X(PFNGLLINKPROGRAMPROC, LinkProgram) X(               \
                              PFNGLGETPROGRAMIVPROC, GetProgramiv) X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)    \
                              X(PFNGLUSEPROGRAMPROC, UseProgram) X(PFNGLDELETEPROGRAMPROC, DeleteProgram) X(           \
                                  PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation) X(PFNGLUNIFORM1IPROC, Uniform1i)    \
                                  X(PFNGLUNIFORM1FPROC, Uniform1f) X(PFNGLUNIFORM2FPROC, Uniform2f) X(                 \
                                      PFNGLUNIFORM3FVPROC, Uniform3fv) X(PFNGLUNIFORM4FVPROC, Uniform4fv)              \
                                      X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv) X(                                \
                                          PFNGLDRAWELEMENTSPROC, DrawElements) X(PFNGLDRAWARRAYSPROC, DrawArrays)      \
                                          X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) X(                              \
                                              PFNGLBINDFRAMEBUFFERPROC,                                                \
                                              BindFramebuffer) X(PFNGLFRAMEBUFFERTEXTURE2DPROC, FramebufferTexture2D)  \
                                              X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)             \
                                                  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus) X(        \
                                                      PFNGLDELETEFRAMEBUFFERSPROC,                                     \
                                                      DeleteFramebuffers) X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer) \
                                                      X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers) X(                \
                                                          PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                 \
                                                          X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage) X(      \
                                                              PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC,                 \
                                                              RenderbufferStorageMultisample)                          \
                                                              X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)     \
                                                                  X(PFNGLGENTEXTURESPROC, GenTextures) X(              \
                                                                      PFNGLBINDTEXTUREPROC, BindTexture)               \
                                                                      X(PFNGLTEXIMAGE2DPROC, TexImage2D) X(            \
                                                                          PFNGLTEXPARAMETERIPROC, TexParameteri)       \
                                                                          X(PFNGLACTIVETEXTUREPROC, ActiveTexture) X(  \
                                                                              PFNGLDELETETEXTURESPROC, DeleteTextures) \
                                                                              X(PFNGLREADPIXELSPROC, ReadPixels) X(    \
                                                                                  PFNGLPIXELSTOREIPROC, PixelStorei)   \
                                                                                  X(PFNGLREADBUFFERPROC, ReadBuffer)   \
                                                                                      X(PFNGLDRAWBUFFERSPROC,          \
                                                                                        DrawBuffers)

struct Api {
#define IMUPOSER_GL_MEMBER(type, name) type name = nullptr;
  IMUPOSER_GL_FUNCTIONS(IMUPOSER_GL_MEMBER)
#undef IMUPOSER_GL_MEMBER
  // Loads every function; returns the name of the first one missing, or "" on success.
  std::string load(const std::function<void*(const char*)>& get_proc);
};

}  // namespace imuposer::gl
