# Comparison videos and reports: the frame compositor (cairo + FreeType), sequence rendering.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo freetype2)
add_library(imuposer_report
  src/compositor.cpp
  src/overlay_font.cpp
  src/comparison_video.cpp
  src/figures.cpp
  src/report.cpp
)
add_library(imuposer::report ALIAS imuposer_report)
target_include_directories(imuposer_report PUBLIC include PRIVATE src)
target_link_libraries(imuposer_report PUBLIC imuposer::renderer imuposer::video imuposer::model PRIVATE PkgConfig::CAIRO nlohmann_json::nlohmann_json)
