// Rasterizes a Scene off-screen and reads it back as an Image (RGBA, top row first).
#pragma once
#include <memory>
#include <string>

#include "imuposer/core/image.h"
#include "imuposer/gl/gl_context.h"
#include "imuposer/gl/scene.h"

namespace imuposer {

enum class AntiAliasing {
  none,
  fxaa,   // edge-smoothing post-process on the read-back image, on the CPU (the default: fastest for its quality)
  msaa4,  // 4 samples per pixel, resolved by a blit
  ssaa2,  // rendered at 2× width and height, box-filtered down
};
AntiAliasing parse_anti_aliasing(const std::string& text);  // none | fxaa | msaa4 | ssaa2

struct RenderSettings {
  int width = 1280, height = 720;  // 16 … 8192 each
  AntiAliasing anti_aliasing = AntiAliasing::fxaa;
};

class Renderer {
 public:
  // Starts a GL context of `backend` (throws InputError when none can start, or for a bad size).
  Renderer(GlBackend backend, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `scene` and reads it back: settings.width × settings.height, 4 channels, sRGB.
  Image render(const Scene& scene);
  // The same into `out`, reusing its memory (for sequences: no per-frame allocation).
  void render(const Scene& scene, Image& out);

  const std::string& gl_description() const;  // the GL renderer and version strings
  const RenderSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws InputError unless 16 ≤ width, height ≤ 8192.
void check_image_size(int width, int height);
// Throws InputError when the anti-aliasing's render target would hold more than kMaxRenderSamples
// samples (msaa4 and ssaa2 take 4 per pixel: 8192×8192 with ssaa2 is a 16384² target, ~2 GB with its
// depth; 4096×4096 is the largest square they allow).
inline constexpr long long kMaxRenderSamples = 8192LL * 8192;
void check_render_size(int width, int height, AntiAliasing aa);
// "WIDTHxHEIGHT" → width, height within check_image_size's range; InputError naming `what` otherwise
// (also for numbers too large for an int).
void parse_image_size(const std::string& text, const std::string& what, int& width, int& height);

}  // namespace imuposer
