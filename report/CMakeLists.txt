# What a comparison frame, video and figure look like (torch-free: `render` and `figure` run without
# libtorch): the overlay compositor (cairo + FreeType), comparison videos, figures and tables.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo freetype2)
add_library(imuposer_figures
  src/compositor.cpp
  src/overlay_font.cpp
  src/comparison_video.cpp
  src/figures.cpp
)
add_library(imuposer::figures ALIAS imuposer_figures)
target_include_directories(imuposer_figures PUBLIC include PRIVATE src)
target_link_libraries(imuposer_figures PUBLIC imuposer::renderer imuposer::video imuposer::scoring PRIVATE PkgConfig::CAIRO nlohmann_json::nlohmann_json)

# Reports: sequences × combinations predicted by the model, then videos, figures and index.html.
add_library(imuposer_report src/report.cpp)
add_library(imuposer::report ALIAS imuposer_report)
target_include_directories(imuposer_report PUBLIC include PRIVATE src)
target_link_libraries(imuposer_report PUBLIC imuposer::figures imuposer::model PRIVATE nlohmann_json::nlohmann_json)
