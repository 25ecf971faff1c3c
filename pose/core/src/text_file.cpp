#include "imuposer/core/text_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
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

int own_descriptor(const std::string& path) {
  if (path == "/dev/stdout") return 1;
  if (path == "/dev/stderr") return 2;
  for (const std::string prefix : {"/dev/fd/", "/proc/self/fd/"}) {
    if (path.size() <= prefix.size() || path.size() > prefix.size() + 6 || path.compare(0, prefix.size(), prefix) != 0)
      continue;
    const std::string n = path.substr(prefix.size());
    if (std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; })) return std::stoi(n);
  }
  return -1;
}

bool written_directly(const std::string& path) {
  struct stat st {};
  return own_descriptor(path) >= 0 || (::stat(path.c_str(), &st) == 0 && (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)));
}

std::string output_target(const std::string& path) {
  if (own_descriptor(path) >= 0)
    throw InputError(path + ": a standard stream or descriptor, not a file; this output is written as a file");
  if (const std::string special = special_file(path); !special.empty())
    throw InputError(path + ": " + special + ", not a regular file; this output is written as a file");
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(p, ec)) {
      // A link to a folder (a checkpoint folder, say) is replaced as a whole, as a folder is: its
      // temporary stays beside the link, on the link's file system.
      return fs::is_directory(p, ec) && p.string() != path ? path : p.string();
    }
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
  // "." + NAME + suffix ≤ 247 bytes: libzip writes an npz through its own temporary, this name plus
  // ".XXXXXX", and every name must stay within NAME_MAX (255).
  std::size_t room = 255 - 8 - 1 - suffix.size();
  if (name.size() > room) {
    while (room > 0 && (static_cast<unsigned char>(name[room]) & 0xC0) == 0x80) --room;  // not inside a UTF-8 character
    name.resize(room);
  }
  return (p.parent_path() / ("." + name + suffix)).string();
}

std::vector<std::string> temporaries_of(const std::string& path) {
  std::string target = path;  // where temporary_path_for puts them
  try {
    target = output_target(path);
  } catch (const InputError&) {
  }
  const fs::path p(target);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string name = p.filename().string();
  std::error_code ec;
  static const std::regex pattern(R"(\.(.+)\.[0-9]+-[0-9a-f]{8}-[0-9]+\.tmp)");
  std::vector<std::string> found;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string f = it->path().filename().string();
    std::smatch m;
    if (!std::regex_match(f, m, pattern)) continue;
    const std::string stem = m[1];
    // NAME itself, or NAME shortened to fit 255 bytes (then the name is within 3 bytes of the limit).
    if (stem == name || (name.compare(0, stem.size(), stem) == 0 && f.size() + 3 >= 255))
      found.push_back(it->path().string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

void remove_temporaries_of(const std::string& path) {
  for (const std::string& t : temporaries_of(path)) {
    std::error_code ignored;
    fs::remove_all(t, ignored);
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

namespace {

// Writes `bytes` straight into `path` (a FIFO or character device) or this process's descriptor
// `own` (≥ 0). A FIFO without a reader is refused at once instead of waiting for one.
void write_direct(const std::string& path, int own, const std::string& bytes) {
  int fd = own;
  if (fd < 0) {
    fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
      throw InputError(path + (errno == ENXIO ? ": a FIFO with no reader"
                                              : ": cannot write (" + std::string(std::strerror(errno)) + ")"));
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  } else {
    std::cout.flush();  // what the program printed before comes first
  }
  std::string reason;
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      reason = w < 0 ? std::strerror(errno) : "nothing written";
      break;
    }
    done += static_cast<std::size_t>(w);
  }
  if (own < 0) ::close(fd);
  if (!reason.empty()) throw InputError(path + ": cannot write (" + reason + ")");
}

}  // namespace

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  // A standard stream, a FIFO or a character device takes the bytes as they come: there is no file
  // to replace (nor one to half-write under its name). The stream's own descriptor is written, so
  // that `--out /dev/stdout >> log` appends to the log instead of replacing it.
  if (written_directly(path)) {
    std::ostringstream buffer;
    write(buffer);
    write_direct(path, own_descriptor(path), std::move(buffer).str());
    return;
  }
  const std::string tmp = temporary_path_for(path);
  std::string reason;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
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
    fs::remove(tmp, ec);
    throw InputError(path + ": cannot write (" + reason + ")");
  }
  rename_into_place(tmp, path);
}

void write_text_file(const std::string& path, const std::string& content) {
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(content.data(), static_cast<std::streamsize>(content.size())); });
}

}  // namespace imuposer
