// GLSL 3.30 sources of the renderer's passes.
//
// Colour contract: vertex colours and materials are sRGB. Lighting is summed in linear units and
// applied as one scalar brightness in sRGB terms (k^(1/2.2) — exact for a 2.2 power law), so a lit
// pixel is its colour scaled: brightness changes, hue never does. Unlit pixels are the colour exactly.
#pragma once

namespace imuposer::shaders {

inline constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
uniform mat4 u_view_proj;
out vec3 v_normal;
out vec3 v_colour;
out vec3 v_world;
void main() {
  v_normal = a_normal;
  v_colour = a_colour;
  v_world = a_pos;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

inline constexpr const char* kMeshFragment = R"(#version 330 core
uniform vec3 u_key_dir;  // unit vectors toward each light
uniform vec3 u_fill_dir;
uniform vec3 u_rim_dir;
uniform vec3 u_eye;
in vec3 v_normal;
in vec3 v_colour;
in vec3 v_world;
uniform int u_unlit;
out vec4 o_colour;
void main() {
  if (u_unlit == 1) {
    o_colour = vec4(v_colour, 1.0);
    return;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 to_eye = normalize(u_eye - v_world);
  float key = max(dot(n, u_key_dir), 0.0);
  float fill = max(dot(n, u_fill_dir), 0.0);
  float rim = pow(1.0 - max(dot(n, to_eye), 0.0), 2.0) * max(dot(n, u_rim_dir) + 0.3, 0.0);
  float sky = 0.5 + 0.5 * n.y;
  float light = 0.03 + 0.12 * sky + 0.80 * key + 0.22 * fill + 0.35 * rim;
  o_colour = vec4(v_colour * pow(clamp(light, 0.0, 1.0), 1.0 / 2.2), 1.0);
}
)";

inline constexpr const char* kFloorVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
out vec2 v_xz;
void main() {
  v_xz = a_pos.xz;
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

// The ground: a checker in sRGB, darkened by the CPU-computed shadow mask (floor_shadow.h), faded
// into the background (colour and alpha) toward its edge.
inline constexpr const char* kFloorFragment = R"(#version 330 core
in vec2 v_xz;
uniform vec2 u_centre;
uniform float u_fade_start;
uniform float u_fade_width;
uniform vec4 u_background;     // sRGB + alpha
uniform float u_inv_tile;      // 1 / checker square size
uniform vec2 u_tile_origin;    // a checker corner (x, z)
uniform sampler2D u_shadow;    // R: darkness
uniform vec2 u_shadow_origin;
uniform float u_inv_shadow_extent;
out vec4 o_colour;
void main() {
  vec2 q = floor((v_xz - u_tile_origin) * u_inv_tile);
  float base = mod(q.x + q.y, 2.0) > 0.5 ? 0.72 : 0.84;
  float dark = texture(u_shadow, (v_xz - u_shadow_origin) * u_inv_shadow_extent).r;
  vec3 lit = vec3(base * (1.0 - 0.5 * dark));
  float fade = clamp((length(v_xz - u_centre) - u_fade_start) / u_fade_width, 0.0, 1.0);
  o_colour = mix(vec4(lit, 1.0), u_background, fade);
}
)";

}  // namespace imuposer::shaders
