#include "imuposer/gl/renderer.h"

#include <Eigen/Geometry>

#include <cstring>
#include <stdexcept>

#include "gl_api.h"
#include "gl_program.h"
#include "imuposer/core/error.h"
#include "imuposer/gl/floor_shadow.h"
#include "imuposer/gl/fxaa.h"
#include "shaders.h"

namespace imuposer {
namespace {

constexpr int kFloats = 9;  // position, normal, colour per vertex

// An off-screen colour + depth target. `samples` > 1: multisampled renderbuffers; `texture`: the
// colour is a texture (for the FXAA pass to read).
struct Target {
  const gl::Api* gl = nullptr;
  GLuint fbo = 0, colour_rb = 0, colour_tex = 0, depth_rb = 0;
  int width = 0, height = 0;

  void create(const gl::Api& api, int w, int h, int samples, bool texture) {
    gl = &api;
    width = w;
    height = h;
    api.GenFramebuffers(1, &fbo);
    api.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    if (texture) {
      api.GenTextures(1, &colour_tex);
      api.BindTexture(GL_TEXTURE_2D, colour_tex);
      api.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
      api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      api.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      api.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_tex, 0);
    } else {
      api.GenRenderbuffers(1, &colour_rb);
      api.BindRenderbuffer(GL_RENDERBUFFER, colour_rb);
      api.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
      api.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb);
    }
    api.GenRenderbuffers(1, &depth_rb);
    api.BindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    api.RenderbufferStorageMultisample(GL_RENDERBUFFER, texture ? 0 : samples, GL_DEPTH_COMPONENT24, w, h);
    api.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    if (api.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw InputError("OpenGL: cannot create a " + std::to_string(w) + "×" + std::to_string(h) +
                       " off-screen framebuffer");
  }
  ~Target() {
    if (!gl) return;
    gl->DeleteFramebuffers(1, &fbo);
    if (colour_rb) gl->DeleteRenderbuffers(1, &colour_rb);
    if (colour_tex) gl->DeleteTextures(1, &colour_tex);
    gl->DeleteRenderbuffers(1, &depth_rb);
  }
};

struct MeshBuffers {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei indices = 0;
};

// Interleaved position, smooth normal (area-weighted, recomputed every frame) and colour.
void fill_vertices(const SceneBody& b, std::vector<float>& out) {
  const Eigen::Index V = b.vertices.rows();
  Eigen::MatrixX3d n = Eigen::MatrixX3d::Zero(V, 3);
  const Faces& F = *b.faces;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d p0 = b.vertices.row(F(t, 0)), p1 = b.vertices.row(F(t, 1)), p2 = b.vertices.row(F(t, 2));
    const Eigen::RowVector3d fn = (p1 - p0).cross(p2 - p0).transpose();
    n.row(F(t, 0)) += fn;
    n.row(F(t, 1)) += fn;
    n.row(F(t, 2)) += fn;
  }
  out.resize(static_cast<std::size_t>(V) * kFloats);
  const bool per_vertex = b.colours.rows() == V;
  for (Eigen::Index v = 0; v < V; ++v) {
    float* o = &out[static_cast<std::size_t>(v) * kFloats];
    const double len = n.row(v).norm();
    const Eigen::Vector3d nn = len > 0 ? Eigen::Vector3d(n.row(v) / len) : Eigen::Vector3d::UnitY();
    const Eigen::Vector3f c = per_vertex ? Eigen::Vector3f(b.colours.row(v)) : b.material;
    for (int k = 0; k < 3; ++k) {
      o[k] = static_cast<float>(b.vertices(v, k));
      o[3 + k] = static_cast<float>(nn[k]);
      o[6 + k] = c[k];
    }
  }
}

}  // namespace

AntiAliasing parse_anti_aliasing(const std::string& text) {
  if (text == "none") return AntiAliasing::none;
  if (text == "fxaa") return AntiAliasing::fxaa;
  if (text == "msaa4") return AntiAliasing::msaa4;
  if (text == "ssaa2") return AntiAliasing::ssaa2;
  throw InputError("unknown anti-aliasing '" + text + "' (expected none, fxaa, msaa4 or ssaa2)");
}

void check_image_size(int width, int height) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw InputError("image size " + std::to_string(width) + "×" + std::to_string(height) +
                     " is out of range (each side 16 to 8192 pixels)");
}

void check_render_size(int width, int height, AntiAliasing aa) {
  check_image_size(width, height);
  const int per_pixel = aa == AntiAliasing::msaa4 || aa == AntiAliasing::ssaa2 ? 4 : 1;
  if (static_cast<long long>(width) * height * per_pixel > kMaxRenderSamples)
    throw InputError("image size " + std::to_string(width) + "×" + std::to_string(height) + " with " +
                     (aa == AntiAliasing::msaa4 ? "msaa4" : "ssaa2") +
                     " anti-aliasing renders 4 samples a pixel: at most " + std::to_string(kMaxRenderSamples / 4) +
                     " pixels (e.g. 4096×4096; or --aa fxaa)");
}

void parse_image_size(const std::string& text, const std::string& what, int& w, int& h) {
  const auto x = text.find('x');
  try {
    std::size_t a = 0, b = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError(what + " '" + text + "': expected WIDTHxHEIGHT, e.g. 1280x720 (each side 16 to 8192 pixels)");
  }
  try {
    check_image_size(w, h);
  } catch (const InputError& e) {
    throw InputError(what + " '" + text + "': " + e.what());
  }
}

struct Renderer::Impl {
  std::unique_ptr<GlContext> ctx;
  RenderSettings settings;
  const gl::Api& gl;
  gl::Program mesh, floor;
  Target draw, resolve;   // draw: where the scene is rasterized; resolve: the multisample/supersample result
  GLuint shadow_tex = 0;  // the floor's shadow mask (R8)
  GLuint floor_vao = 0, floor_vbo = 0;
  std::vector<MeshBuffers> meshes;
  std::vector<float> scratch;
  std::vector<std::uint8_t> readback;

  Impl(std::unique_ptr<GlContext> c, const RenderSettings& s)
      : ctx(std::move(c)),
        settings(s),
        gl(ctx->api()),
        mesh(gl, shaders::kMeshVertex, shaders::kMeshFragment, "mesh"),
        floor(gl, shaders::kFloorVertex, shaders::kFloorFragment, "floor") {
    const int w = s.width, h = s.height;
    switch (s.anti_aliasing) {
      case AntiAliasing::none:
      case AntiAliasing::fxaa:
        draw.create(gl, w, h, 0, false);
        break;
      case AntiAliasing::msaa4:
        draw.create(gl, w, h, 4, false);
        resolve.create(gl, w, h, 0, false);
        break;
      case AntiAliasing::ssaa2:
        draw.create(gl, 2 * w, 2 * h, 0, false);
        resolve.create(gl, w, h, 0, false);
        break;
    }
    gl.GenTextures(1, &shadow_tex);
    gl.BindTexture(GL_TEXTURE_2D, shadow_tex);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl.GenVertexArrays(1, &floor_vao);
    gl.GenBuffers(1, &floor_vbo);
  }

  ~Impl() {
    for (auto& m : meshes) {
      gl.DeleteBuffers(1, &m.vbo);
      gl.DeleteBuffers(1, &m.ibo);
      gl.DeleteVertexArrays(1, &m.vao);
    }
    gl.DeleteTextures(1, &shadow_tex);
    gl.DeleteBuffers(1, &floor_vbo);
    gl.DeleteVertexArrays(1, &floor_vao);
  }

  void upload(const Scene& scene) {
    while (meshes.size() < scene.bodies.size()) {
      MeshBuffers m;
      gl.GenVertexArrays(1, &m.vao);
      gl.GenBuffers(1, &m.vbo);
      gl.GenBuffers(1, &m.ibo);
      gl.BindVertexArray(m.vao);
      gl.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
      gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
      for (GLuint a = 0; a < 3; ++a) {
        gl.EnableVertexAttribArray(a);
        gl.VertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, kFloats * sizeof(float),
                               reinterpret_cast<void*>(3 * a * sizeof(float)));
      }
      meshes.push_back(m);
    }
    for (std::size_t i = 0; i < scene.bodies.size(); ++i) {
      const SceneBody& b = scene.bodies[i];
      if (!b.faces) throw std::invalid_argument("render: body without faces");
      fill_vertices(b, scratch);
      gl.BindVertexArray(meshes[i].vao);
      gl.BindBuffer(GL_ARRAY_BUFFER, meshes[i].vbo);
      gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(scratch.size() * sizeof(float)), scratch.data(),
                    GL_STREAM_DRAW);
      gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(b.faces->size() * sizeof(int)), b.faces->data(),
                    GL_STREAM_DRAW);
      meshes[i].indices = static_cast<GLsizei>(b.faces->size());
    }
  }

  void draw_meshes(std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      gl.BindVertexArray(meshes[i].vao);
      gl.DrawElements(GL_TRIANGLES, meshes[i].indices, GL_UNSIGNED_INT, nullptr);
    }
  }

  void render(const Scene& scene, Image& out);
};

void Renderer::Impl::render(const Scene& scene, Image& out) {
  ctx->make_current();
  upload(scene);
  const Bounds bounds = scene.bounds();
  const Eigen::Vector3d centre = bounds.centre();
  const double radius = 0.5 * (bounds.hi - bounds.lo).norm();
  const double aspect = static_cast<double>(settings.width) / settings.height;
  // Lights (unit vectors toward them): key front-left-above, fill front-right, rim behind.
  const Eigen::Vector3f key = Eigen::Vector3f(0.45f, 1.0f, 0.65f).normalized();
  const Eigen::Vector3f fill = Eigen::Vector3f(-0.7f, 0.35f, 0.6f).normalized();
  const Eigen::Vector3f rim = Eigen::Vector3f(-0.2f, 0.6f, -1.0f).normalized();
  const Eigen::Matrix4f view_proj = perspective_matrix(scene.camera, aspect, 0.05, 100.0) * view_matrix(scene.camera);

  gl.BindFramebuffer(GL_FRAMEBUFFER, draw.fbo);
  gl.Viewport(0, 0, draw.width, draw.height);
  gl.ClearColor(scene.background[0], scene.background[1], scene.background[2], scene.background[3]);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  if (scene.floor) {
    const float y = static_cast<float>(std::isnan(scene.floor_y) ? bounds.lo.y() : scene.floor_y);
    const float r = static_cast<float>(std::max(3.0, 2.5 * radius));
    const Eigen::Vector2f c(static_cast<float>(centre.x()), static_cast<float>(centre.z()));
    const float quad[] = {c.x() - r, y, c.y() - r, c.x() + r, y, c.y() - r, c.x() + r, y, c.y() + r,
                          c.x() - r, y, c.y() - r, c.x() + r, y, c.y() + r, c.x() - r, y, c.y() + r};
    const float shadow_extent = static_cast<float>(2.0 * radius + 2.5);  // room for the cast shadow
    FloorShadow shadow;
    if (scene.shadows && scene.shading == Shading::lit)
      shadow = FloorShadow::compute(scene, key, y, c, shadow_extent);
    else
      shadow = {1, c, shadow_extent, {0}};
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, shadow_tex);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, shadow.size, shadow.size, 0, GL_RED, GL_UNSIGNED_BYTE, shadow.mask.data());
    gl.BindVertexArray(floor_vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, floor_vbo);
    gl.BufferData(GL_ARRAY_BUFFER, sizeof(quad), quad, GL_STREAM_DRAW);
    gl.EnableVertexAttribArray(0);
    gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    floor.use();
    gl.UniformMatrix4fv(floor.uniform("u_view_proj"), 1, GL_FALSE, view_proj.data());
    gl.Uniform2f(floor.uniform("u_centre"), c.x(), c.y());
    gl.Uniform1f(floor.uniform("u_fade_start"), 0.55f * r);
    gl.Uniform1f(floor.uniform("u_fade_width"), 0.45f * r);
    gl.Uniform4fv(floor.uniform("u_background"), 1, scene.background.data());
    gl.Uniform1f(floor.uniform("u_inv_tile"), 2.0f);
    gl.Uniform2f(floor.uniform("u_tile_origin"), scene.floor_world_tiles ? 0.0f : c.x(),
                 scene.floor_world_tiles ? 0.0f : c.y());
    gl.Uniform1i(floor.uniform("u_shadow"), 0);
    gl.Uniform2f(floor.uniform("u_shadow_origin"), shadow.origin.x(), shadow.origin.y());
    gl.Uniform1f(floor.uniform("u_inv_shadow_extent"), 1.0f / shadow.extent);
    gl.DrawArrays(GL_TRIANGLES, 0, 6);
  }
  // Bodies are closed, outward-wound meshes: drawing only front faces halves the work.
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);
  mesh.use();
  const Eigen::Vector3f eye = scene.camera.eye.cast<float>();
  gl.UniformMatrix4fv(mesh.uniform("u_view_proj"), 1, GL_FALSE, view_proj.data());
  gl.Uniform3fv(mesh.uniform("u_key_dir"), 1, key.data());
  gl.Uniform3fv(mesh.uniform("u_fill_dir"), 1, fill.data());
  gl.Uniform3fv(mesh.uniform("u_rim_dir"), 1, rim.data());
  gl.Uniform3fv(mesh.uniform("u_eye"), 1, eye.data());
  gl.Uniform1i(mesh.uniform("u_unlit"), scene.shading == Shading::unlit ? 1 : 0);
  draw_meshes(scene.bodies.size());
  gl.Disable(GL_CULL_FACE);

  GLuint final_fbo = draw.fbo;
  if (settings.anti_aliasing == AntiAliasing::msaa4 || settings.anti_aliasing == AntiAliasing::ssaa2) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, draw.fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve.fbo);
    gl.BlitFramebuffer(0, 0, draw.width, draw.height, 0, 0, resolve.width, resolve.height, GL_COLOR_BUFFER_BIT,
                       settings.anti_aliasing == AntiAliasing::ssaa2 ? GL_LINEAR : GL_NEAREST);
    final_fbo = resolve.fbo;
  }
  const int w = settings.width, h = settings.height;
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, final_fbo);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  readback.resize(static_cast<std::size_t>(w) * h * 4);
  gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
  if (const GLenum e = gl.GetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL error " + std::to_string(e) + " while rendering");
  if (out.width != w || out.height != h || out.channels != 4) out = Image(w, h, 4);
  for (int y = 0; y < h; ++y)  // GL rows are bottom-up
    std::memcpy(out.at(0, y), &readback[static_cast<std::size_t>(h - 1 - y) * w * 4], static_cast<std::size_t>(w) * 4);
  if (settings.anti_aliasing == AntiAliasing::fxaa) fxaa(out);
}

Renderer::Renderer(GlBackend backend, const RenderSettings& settings) {
  check_render_size(settings.width, settings.height, settings.anti_aliasing);
  impl_ = std::make_unique<Impl>(create_gl_context(backend), settings);
}

Renderer::~Renderer() = default;

Image Renderer::render(const Scene& scene) {
  Image out;
  impl_->render(scene, out);
  return out;
}
void Renderer::render(const Scene& scene, Image& out) {
  impl_->render(scene, out);
}
const std::string& Renderer::gl_description() const {
  return impl_->ctx->description();
}
const RenderSettings& Renderer::settings() const {
  return impl_->settings;
}

}  // namespace imuposer
