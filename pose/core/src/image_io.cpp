#include "imuposer/core/image_io.h"

#include <fcntl.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

namespace imuposer {

void write_png(const Image& image, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (!target.parent_path().empty() && !fs::is_directory(target.parent_path(), ec))
    throw InputError(path + ": folder does not exist");
  cv::Mat rgb(image.height, image.width, image.channels == 4 ? CV_8UC4 : CV_8UC3,
              const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, image.channels == 4 ? cv::COLOR_RGBA2BGRA : cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw InputError(path + ": PNG encoding failed");
  write_text_file(path, std::string(bytes.begin(), bytes.end()));
}

Image read_png(const std::string& path) {
  require_regular_file(path, "PNG image");
  cv::Mat m;
  {
    // libpng prints its own "libpng error: ..." to stderr before OpenCV returns an empty image;
    // silence it so a corrupt file gives our one line only.
    std::fflush(stderr);
    const int saved = ::dup(2);
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) ::dup2(devnull, 2);
    try {
      m = cv::imread(path, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      m.release();
    }
    if (saved >= 0) {
      ::dup2(saved, 2);
      ::close(saved);
    }
    if (devnull >= 0) ::close(devnull);
  }
  if (m.empty()) throw InputError(path + ": not a readable image (corrupt or unsupported)");
  if (m.depth() != CV_8U) m.convertTo(m, CV_8U, m.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
  cv::Mat rgb;
  int channels = 3;
  switch (m.channels()) {
    case 1:
      cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB);
      break;
    case 3:
      cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
      break;
    case 4:
      cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGBA);
      channels = 4;
      break;
    default:
      throw InputError(path + ": unsupported channel count " + std::to_string(m.channels()));
  }
  Image out(rgb.cols, rgb.rows, channels);
  for (int y = 0; y < rgb.rows; ++y)
    std::memcpy(out.at(0, y), rgb.ptr(y), static_cast<std::size_t>(rgb.cols) * channels);
  return out;
}

}  // namespace imuposer
