// `--size WIDTHxHEIGHT`, shared by the commands that render.
#pragma once
#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>

#include "imuposer/core/error.h"
#include "imuposer/gl/renderer.h"

namespace imuposer::cli {

// Throws InputError naming the flag for anything but WIDTHxHEIGHT within check_image_size's range.
inline void parse_size(const std::string& text, int& w, int& h) {
  parse_image_size(text, "--size", w, h);
}

// Usage error (exit 2) naming --size when the anti-aliasing cannot render that size (check_render_size),
// before any work.
inline void check_size_for(int w, int h, AntiAliasing aa) {
  try {
    check_render_size(w, h, aa);
  } catch (const InputError& e) {
    throw CLI::ValidationError("--size", e.what());
  }
}

}  // namespace imuposer::cli
