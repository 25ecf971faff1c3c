#include "imuposer/core/digest.h"

#include <sys/stat.h>

#include <filesystem>

namespace imuposer {

void digest_file_facts(Digest& d, const std::string& path, const std::string& root) {
  struct stat st {};
  d.text(std::filesystem::path(path).lexically_relative(root).generic_string());
  if (::stat(path.c_str(), &st) != 0) return d.text("missing");
  const long long facts[3] = {static_cast<long long>(st.st_size), static_cast<long long>(st.st_mtim.tv_sec),
                              static_cast<long long>(st.st_mtim.tv_nsec)};
  d.bytes(facts, sizeof facts);
}

}  // namespace imuposer
