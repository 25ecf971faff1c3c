// `--size WIDTHxHEIGHT`, shared by the commands that render.
#pragma once
#include <stdexcept>
#include <string>

#include "imuposer/pose/error.h"
#include "imuposer/renderer/renderer.h"

namespace imuposer::cli {

// Throws InputError naming the flag for anything but WIDTHxHEIGHT within check_image_size's range.
inline void parse_size(const std::string& text, int& w, int& h) {
  const auto x = text.find('x');
  try {
    std::size_t a = 0, b = 0;
    if (x == std::string::npos) throw std::invalid_argument("no x");
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError("--size '" + text + "': expected WIDTHxHEIGHT, e.g. 1280x720");
  }
  check_image_size(w, h);
}

}  // namespace imuposer::cli
