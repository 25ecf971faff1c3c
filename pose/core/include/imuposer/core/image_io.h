// PNG reading and writing through OpenCV.
#pragma once
#include <string>

#include "imuposer/core/image.h"

namespace imuposer {

// Writes `image` (RGB or RGBA) as PNG, atomically (temporary name, then rename). Throws InputError.
void write_png(const Image& image, const std::string& path);
// Reads a PNG (or any format OpenCV reads) as RGB or RGBA, 8 bits. Throws InputError naming the path
// when it is missing, unreadable or corrupt.
Image read_png(const std::string& path);

}  // namespace imuposer
