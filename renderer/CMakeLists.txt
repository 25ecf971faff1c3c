add_library(imuposer_renderer
  src/image.cpp
  src/image_io.cpp
  src/image_diff.cpp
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
add_library(imuposer::renderer ALIAS imuposer_renderer)
target_include_directories(imuposer_renderer PUBLIC include PRIVATE src)
target_include_directories(imuposer_renderer SYSTEM PRIVATE ${OpenCV_INCLUDE_DIR})
target_link_libraries(imuposer_renderer
  PUBLIC imuposer::pose Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA PkgConfig::EGL ${OpenCV_LIBS})
