#include "imuposer/core/text_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sys/stat.h>

#include "imuposer/core/error.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

std::string what_it_is(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a folder";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISCHR(st.st_mode)) return "a character device";
  if (S_ISBLK(st.st_mode)) return "a block device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a plain file";
}

template <typename Bytes>
Bytes read_whole(const std::string& path, const std::string& kind, std::uint64_t max_bytes) {
  const std::uint64_t size = regular_file_size(path, kind);
  if (size > max_bytes)
    throw InputError(path + ": " + kind + " of " + std::to_string(size) + " bytes is larger than the " +
                     std::to_string(max_bytes) + " bytes read at most");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open " + kind);
  Bytes out;
  out.resize(size);
  if (size > 0) in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size));
  if (static_cast<std::uint64_t>(in.gcount()) != size && size > 0) throw InputError(path + ": cannot read " + kind);
  return out;
}

// What `path` names when it exists and is neither a regular file nor a folder (a FIFO, a device, a
// socket; symlinks followed), else "".
std::string special_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) return "";
  return what_it_is(st);
}

}  // namespace

std::uint64_t regular_file_size(const std::string& path, const std::string& kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw InputError(path + ": no such file");
    throw InputError(path + ": cannot open " + kind + " (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": " + what_it_is(st) + ", not a regular file; expected " + kind);
  return static_cast<std::uint64_t>(st.st_size);
}

void require_regular_file(const std::string& path, const std::string& kind) {
  regular_file_size(path, kind);
}

std::string read_text_file(const std::string& path, const std::string& kind, std::uint64_t max_bytes) {
  return read_whole<std::string>(path, kind, max_bytes);
}

std::vector<std::uint8_t> read_binary_file(const std::string& path, const std::string& kind, std::uint64_t max_bytes) {
  return read_whole<std::vector<std::uint8_t>>(path, kind, max_bytes);
}

std::string output_target(const std::string& path) {
  if (const std::string special = special_file(path); !special.empty())
    throw InputError(path + ": " + special + ", not a regular file; this output is written as a file");
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(p, ec)) return p.string();
    const fs::path next = fs::read_symlink(p, ec);
    if (ec) return p.string();
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  throw InputError(path + ": too many levels of symbolic links");
}

std::string temporary_path_for(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  // A random token beside the PID: processes on other hosts or in other containers (the same small
  // PIDs) writing into a shared folder must not meet on one temporary either.
  static const std::string token = [] {
    char b[16];
    std::snprintf(b, sizeof b, "%08x", static_cast<unsigned>(std::random_device{}()));
    return std::string(b);
  }();
  const fs::path p = output_target(path);
  const std::string suffix = "." + std::to_string(::getpid()) + "-" + token + "-" + std::to_string(counter++) + ".tmp";
  std::string name = p.filename().string();
  std::size_t room = 255 - 1 - suffix.size();  // "." + NAME + suffix ≤ 255 bytes
  if (name.size() > room) {
    while (room > 0 && (static_cast<unsigned char>(name[room]) & 0xC0) == 0x80) --room;  // not inside a UTF-8 character
    name.resize(room);
  }
  return (p.parent_path() / ("." + name + suffix)).string();
}

void remove_temporaries_of(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string name = p.filename().string();
  std::error_code ec;
  static const std::regex pattern(R"(\.(.+)\.[0-9]+-[0-9a-f]{8}-[0-9]+\.tmp)");
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    std::smatch m;
    if (!std::regex_match(f, m, pattern)) continue;
    const std::string stem = m[1];
    // NAME itself, or NAME shortened to fit 255 bytes (then the name is within 3 bytes of the limit).
    if (stem == name || (name.compare(0, stem.size(), stem) == 0 && f.size() + 3 >= 255)) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

void ensure_directory(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (!fs::is_directory(path))
    throw InputError(path + ": cannot create the folder" + (ec ? " (" + ec.message() + ")" : ""));
}

void rename_into_place(const std::string& temporary, const std::string& path) {
  std::error_code ec;
  std::string target;
  try {
    target = output_target(path);
  } catch (const InputError&) {
    fs::remove(temporary, ec);
    throw;
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw InputError(path + ": cannot write (" + ec.message() + ")");
  }
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  // A FIFO or a character device (/dev/stdout into a pipe or a terminal) takes the bytes as they come:
  // there is no file to replace, and nothing to half-write under a name.
  const std::string special = special_file(path);
  const bool direct = special == "a FIFO" || special == "a character device";
  const std::string tmp = direct ? path : temporary_path_for(path);
  std::string reason;
  {
    std::ofstream out(tmp, std::ios::binary | (direct ? std::ios::out : std::ios::trunc));
    if (!out) {
      reason = std::strerror(errno);
    } else {
      errno = 0;
      write(out);
      out.flush();
      if (!out) reason = errno ? std::strerror(errno) : "write failed";
      out.close();
      if (reason.empty() && !out) reason = errno ? std::strerror(errno) : "close failed";
    }
  }
  if (!reason.empty()) {
    std::error_code ec;
    if (!direct) fs::remove(tmp, ec);
    throw InputError(path + ": cannot write (" + reason + ")");
  }
  if (!direct) rename_into_place(tmp, path);
}

void write_text_file(const std::string& path, const std::string& content) {
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace imuposer
