#include "imuposer/pose/text_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "imuposer/pose/error.h"

namespace imuposer {
namespace fs = std::filesystem;

std::string read_text_file(const std::string& path, const std::string& kind) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + kind);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read " + kind);
  return std::move(s).str();
}

std::string temporary_path_for(const std::string& path) {
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp")).string();
}

void rename_into_place(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw InputError(path + ": cannot write (" + ec.message() + ")");
  }
}

void write_text_file(const std::string& path, const std::string& content) {
  const std::string tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    if (!(out << std::flush)) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw InputError(path + ": cannot write");
    }
  }
  rename_into_place(tmp, path);
}

}  // namespace imuposer
