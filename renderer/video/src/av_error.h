// libav error codes as text (internal).
#pragma once
extern "C" {
#include <libavutil/error.h>
}
#include <string>

namespace imuposer {

inline std::string av_error_text(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

}  // namespace imuposer
