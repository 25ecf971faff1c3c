# What a comparison frame, video and figure look like (torch-free: `render` and `figure` run without
# libtorch): the overlay compositor (cairo + FreeType), comparison videos, figures and tables.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo freetype2)
imuposer_part(figures
  src/compositor.cpp
  src/overlay_font.cpp
  src/comparison_video.cpp
  src/methods_video.cpp
  src/figures.cpp
  src/top_view.cpp
)
target_link_libraries(imuposer_figures PUBLIC imuposer::gl imuposer::video imuposer::scoring PRIVATE PkgConfig::CAIRO)
