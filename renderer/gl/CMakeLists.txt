# Off-screen rendering of bodies: GL contexts (OSMesa, EGL), cameras, scenes, colour maps, per-vertex
# error, shading, FXAA, floor shadows.
imuposer_part(gl
  src/colour_map.cpp
  src/vertex_error.cpp
  src/camera.cpp
  src/gl_context.cpp
  src/gl_context_osmesa.cpp
  src/gl_context_egl.cpp
  src/gl_program.cpp
  src/scene.cpp
  src/body_scene.cpp
  src/fxaa.cpp
  src/floor_shadow.cpp
  src/renderer.cpp
)
target_link_libraries(imuposer_gl PUBLIC imuposer::body PRIVATE PkgConfig::OSMESA PkgConfig::EGL)
