#include "imuposer/pose/npz.h"

#include <zip.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <unistd.h>

#include "imuposer/pose/error.h"

namespace imuposer {
namespace {

constexpr std::uint64_t kMaxMemberBytes = 4ull << 30;  // refuse absurd sizes before allocating
constexpr time_t kFixedMtime = 315532800;              // 1980-01-01, the zip epoch: deterministic bytes

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
struct ZipFileCloser {
  void operator()(zip_file_t* f) const { zip_fclose(f); }
};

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
    std::string name = st.name;
    if (!name.empty() && name.back() == '/') continue;  // folder entry
    const std::string member = what + ":" + name;
    if (st.size > kMaxMemberBytes) throw InputError(member + ": member too large");
    std::unique_ptr<zip_file_t, ZipFileCloser> f(zip_fopen_index(z.get(), i, 0));
    if (!f) throw InputError(member + ": cannot open member (" + std::string(zip_strerror(z.get())) + ")");
    std::vector<std::uint8_t> buf(st.size);
    zip_int64_t got = buf.empty() ? 0 : zip_fread(f.get(), buf.data(), buf.size());
    if (got < 0 || static_cast<zip_uint64_t>(got) != st.size)
      throw InputError(member + ": truncated or corrupt member (" + std::string(zip_file_strerror(f.get())) + ")");
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    try {
      out[name] = parse_npy(buf, what + ":" + name);
    } catch (const UnsupportedDtypeError& e) {
      out[name].unsupported = e.what();  // fails only if someone asks for this key
    }
  }
  return out;
}

NpzArchive read_npz(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return read_npz_bytes(data, path);
}

void write_npz(const std::string& path, const NpzArchive& archive, bool compress) {
  const std::filesystem::path target(path);
  std::string tmp_name = ".";  // hidden, in the same folder so the final rename is atomic
  tmp_name += target.filename().string();
  tmp_name += ".tmp" + std::to_string(::getpid());
  const std::filesystem::path tmp = target.parent_path() / tmp_name;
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
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path + ": cannot move the finished file into place");
  }
}

const NpyArray& npz_get(const NpzArchive& archive, const std::string& key, const std::string& what) {
  auto it = archive.find(key);
  if (it == archive.end()) throw InputError(what + ": missing key '" + key + "'");
  if (!it->second.unsupported.empty()) throw InputError(it->second.unsupported);
  return it->second;
}

}  // namespace imuposer
