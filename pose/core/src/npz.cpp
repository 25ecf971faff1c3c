#include "imuposer/core/npz.h"

#include <zip.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

namespace imuposer {
namespace {

constexpr std::uint64_t kMaxMemberBytes = 4ull << 30;   // refuse absurd sizes before allocating
constexpr std::uint64_t kMaxArchiveBytes = 8ull << 30;  // read whole into memory
constexpr time_t kFixedMtime = 315532800;               // 1980-01-01, the zip epoch: deterministic bytes

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};

constexpr std::uint64_t kHeaderPrefix = 64 * 1024;  // holds any npy header numpy writes
// Deflate's largest expansion is about 1032:1; anything claiming more is not what it says.
constexpr std::uint64_t kMaxDeflateRatio = 1100;

bool is_npy_name(const std::string& name) {
  return name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0;
}

std::uint32_t crc32_of(const std::vector<std::uint8_t>& b) {
  uLong c = crc32(0L, Z_NULL, 0);
  std::size_t at = 0;
  while (at < b.size()) {  // zlib takes uInt lengths
    const uInt n = static_cast<uInt>(std::min<std::size_t>(b.size() - at, 1u << 30));
    c = crc32(c, b.data() + at, n);
    at += n;
  }
  return static_cast<std::uint32_t>(c);
}

// A member's declared size must fit what the archive can hold: stored members are as large as their
// bytes in the file; deflated ones (what numpy writes) expand at most kMaxDeflateRatio times; other
// methods (bzip2, xz, zstd) are bounded by kMaxMemberBytes and the npy header only.
void check_declared_size(const zip_stat_t& st, std::size_t archive_bytes, const std::string& member) {
  if (!(st.valid & ZIP_STAT_COMP_SIZE)) return;
  if (st.comp_size > archive_bytes) throw InputError(member + ": compressed size exceeds the archive (damaged file)");
  const bool stored = (st.valid & ZIP_STAT_COMP_METHOD) && st.comp_method == ZIP_CM_STORE;
  if (stored && st.size != st.comp_size) throw InputError(member + ": stored member's sizes disagree (damaged file)");
  const bool deflated = (st.valid & ZIP_STAT_COMP_METHOD) && st.comp_method == ZIP_CM_DEFLATE;
  if (deflated && st.size > st.comp_size * kMaxDeflateRatio + 1024)
    throw InputError(member + ": declares " + std::to_string(st.size) + " bytes from " + std::to_string(st.comp_size) +
                     " compressed bytes, more than compression can give (damaged or hostile file)");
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
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(data.data(), data.size(), 0, &err);
  if (!src) throw InputError(what + ": cannot read (" + std::string(zip_error_strerror(&err)) + ")");
  std::unique_ptr<zip_t, ZipCloser> z(zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err));
  if (!z) {
    zip_source_free(src);
    const std::string reason = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw InputError(what + ": not a valid .npz (zip) archive: " + reason);
  }
  zip_error_fini(&err);
  NpzArchive out;
  const zip_int64_t n = zip_get_num_entries(z.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z.get(), i, 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME) || !(st.valid & ZIP_STAT_SIZE))
      throw InputError(what + ": unreadable zip entry " + std::to_string(i));
    const std::string name = st.name;
    if (!name.empty() && name.back() == '/') continue;  // folder entry
    const std::string member = what + ":" + name;
    const std::string key = is_npy_name(name) ? name.substr(0, name.size() - 4) : name;  // "poses.npy" → "poses"
    if (st.size > kMaxMemberBytes) throw InputError(member + ": member too large");
    check_declared_size(st, data.size(), member);
    std::unique_ptr<zip_file_t, ZipFileCloser> f(zip_fopen_index(z.get(), i, 0));
    if (!f) throw InputError(member + ": cannot open member (" + std::string(zip_strerror(z.get())) + ")");
    std::vector<std::uint8_t> buf;
    const auto read_to = [&](std::uint64_t n) {
      const std::size_t had = buf.size();
      buf.resize(n);
      const zip_int64_t got = n == had ? 0 : zip_fread(f.get(), buf.data() + had, n - had);
      if (got < 0 || static_cast<std::uint64_t>(got) != n - had)
        throw InputError(member + ": truncated or corrupt member (" + std::string(zip_file_strerror(f.get())) + ")");
    };
    // The npy header first: the member's declared size must be the one its shape and dtype give,
    // before the rest is allocated.
    read_to(std::min<std::uint64_t>(st.size, kHeaderPrefix));
    if (st.size > buf.size() && is_npy_name(name)) {
      try {
        const std::optional<std::uint64_t> implied = npy_file_size(buf, member);
        if (implied && *implied != st.size)
          throw InputError(member + ": the zip entry declares " + std::to_string(st.size) +
                           " bytes but its npy header describes " + std::to_string(*implied));
      } catch (const UnsupportedDtypeError& e) {
        out[key].unsupported = e.what();  // not read: fails only if someone asks for this key
        continue;
      }
    }
    read_to(st.size);
    if ((st.valid & ZIP_STAT_CRC) && crc32_of(buf) != st.crc)
      throw InputError(member + ": CRC mismatch (the file is damaged)");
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
