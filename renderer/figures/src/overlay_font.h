// The one cairo font face (DejaVu Sans through FreeType) that every overlay and figure in the process
// draws with. Why one: cairo caches its FreeType font data by FT_Face address and keeps it after the
// cairo face is destroyed; a face freed and a new one allocated at the same address then meets the
// old face's cached sizes and glyphs (labels drawn as giant or squashed glyphs, depending on timing).
// Created once, thread-safe (cairo locks the face while it uses it), never freed before exit.
#pragma once
#include <cairo.h>

namespace imuposer {

// The shared face. InputError naming the font file when it is missing or unreadable.
cairo_font_face_t* overlay_font_face();

}  // namespace imuposer
