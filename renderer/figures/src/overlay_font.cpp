#include "overlay_font.h"

#include <cairo-ft.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <filesystem>
#include <mutex>
#include <string>

#include "imuposer/core/error.h"
#include "imuposer/figures/compositor.h"

namespace imuposer {

cairo_font_face_t* overlay_font_face() {
  static std::mutex mutex;
  static cairo_font_face_t* font = nullptr;
  const std::lock_guard<std::mutex> lock(mutex);
  if (font) return font;
  const std::string path = overlay_font_path();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path + ": font missing (install fonts-dejavu-core)");
  FT_Library ft = nullptr;
  FT_Face face = nullptr;
  if (FT_Init_FreeType(&ft)) throw InputError(path + ": cannot start FreeType");
  if (FT_New_Face(ft, path.c_str(), 0, &face)) {
    FT_Done_FreeType(ft);
    throw InputError(path + ": cannot load the font");
  }
  cairo_font_face_t* f = cairo_ft_font_face_create_for_ft_face(face, 0);
  if (cairo_font_face_status(f) != CAIRO_STATUS_SUCCESS) {
    cairo_font_face_destroy(f);
    FT_Done_Face(face);
    FT_Done_FreeType(ft);
    throw InputError(path + ": cairo cannot use the font");
  }
  font = f;  // process lifetime, with its FT_Face and FT_Library: see the header
  return font;
}

}  // namespace imuposer
