// `--size WIDTHxHEIGHT`, shared by the commands that render.
#pragma once
#include <stdexcept>
#include <string>

#include "imuposer/core/error.h"
#include "imuposer/gl/renderer.h"

namespace imuposer::cli {

// Throws InputError naming the flag for anything but WIDTHxHEIGHT within check_image_size's range.
inline void parse_size(const std::string& text, int& w, int& h) {
  parse_image_size(text, "--size", w, h);
}

}  // namespace imuposer::cli
