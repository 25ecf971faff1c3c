#include "imuposer/core/npz.h"

#include <zip.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/core/zip_reader.h"

namespace imuposer {
namespace {

constexpr std::uint64_t kMaxArchiveBytes = 8ull << 30;  // read whole into memory
constexpr time_t kFixedMtime = 315532800;               // 1980-01-01, the zip epoch: deterministic bytes

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};

constexpr std::uint64_t kHeaderPrefix = 64 * 1024;  // holds any npy header numpy writes

bool is_npy_name(const std::string& name) {
  return name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0;
}

std::string zip_error_text(int code) {
  zip_error_t e;
  zip_error_init_with_code(&e, code);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}

}  // namespace

NpzArchive read_npz_bytes(std::span<const std::uint8_t> data, const std::string& what) {
  const ZipReader zip(data, what, ".npz (zip) archive");
  NpzArchive out;
  for (const ZipEntry& e : zip.entries()) {
    const std::string member = what + ":" + e.name;
    const std::string key =
        is_npy_name(e.name) ? e.name.substr(0, e.name.size() - 4) : e.name;  // "poses.npy" → "poses"
    ZipReader::Member f = zip.open(e);
    std::vector<std::uint8_t> buf;
    // The npy header first: the member's declared size must be the one its shape and dtype give,
    // before the rest is allocated.
    f.read_to(buf, kHeaderPrefix);
    if (e.size > buf.size() && is_npy_name(e.name)) {
      try {
        const std::optional<std::uint64_t> implied = npy_file_size(buf, member);
        if (implied && *implied != e.size)
          throw InputError(member + ": the zip entry declares " + std::to_string(e.size) +
                           " bytes but its npy header describes " + std::to_string(*implied));
      } catch (const UnsupportedDtypeError& e) {
        out[key].unsupported = e.what();  // not read: fails only if someone asks for this key
        continue;
      }
    }
    f.read_to(buf, e.size);
    f.finish(buf);
    try {
      out[key] = parse_npy(buf, what + ":" + key);
    } catch (const UnsupportedDtypeError& e) {
      out[key].unsupported = e.what();  // fails only if someone asks for this key
    }
  }
  return out;
}

NpzArchive read_npz(const std::string& path) {
  const std::vector<std::uint8_t> data = read_binary_file(path, ".npz archive", kMaxArchiveBytes);
  if (data.empty()) throw InputError(path + ": empty file, not an .npz archive");
  return read_npz_bytes(data, path);
}

void write_npz(const std::string& path, const NpzArchive& archive, bool compress) {
  const std::filesystem::path target(path);
  const std::filesystem::path tmp = temporary_path_for(path);  // same folder: the final rename is atomic
  std::error_code ec;
  if (!target.parent_path().empty() && !std::filesystem::is_directory(target.parent_path(), ec))
    throw InputError(path + ": folder does not exist");
  int code = 0;
  std::unique_ptr<zip_t, ZipCloser> z(zip_open(tmp.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code));
  if (!z) throw InputError(path + ": cannot create (" + zip_error_text(code) + ")");
  // libzip reads the buffers at zip_close, so they must outlive the loop.
  std::vector<std::vector<std::uint8_t>> blobs;
  blobs.reserve(archive.size());
  for (const auto& [key, array] : archive) {
    blobs.push_back(serialize_npy(array));
    auto& blob = blobs.back();
    zip_source_t* s = zip_source_buffer(z.get(), blob.data(), blob.size(), 0);
    const zip_int64_t idx = s ? zip_file_add(z.get(), (key + ".npy").c_str(), s, ZIP_FL_ENC_UTF_8) : -1;
    if (idx < 0) {
      if (s) zip_source_free(s);
      throw InputError(path + ": cannot add '" + key + "' (" + zip_strerror(z.get()) + ")");
    }
    zip_set_file_compression(z.get(), idx, compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, compress ? 6 : 0);
    zip_file_set_mtime(z.get(), idx, kFixedMtime, 0);
  }
  if (zip_close(z.get()) != 0) {
    const std::string reason = zip_strerror(z.get());
    std::filesystem::remove(tmp, ec);
    throw InputError(path + ": cannot write (" + reason + ")");
  }
  z.release();
  rename_into_place(tmp.string(), path);
}

const NpyArray& npz_get(const NpzArchive& archive, const std::string& key, const std::string& what) {
  auto it = archive.find(key);
  if (it == archive.end()) throw InputError(what + ": missing key '" + key + "'");
  if (!it->second.unsupported.empty()) throw InputError(it->second.unsupported);
  return it->second;
}

}  // namespace imuposer
