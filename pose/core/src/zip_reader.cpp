#include "imuposer/core/zip_reader.h"

#include <zip.h>
#include <zlib.h>

#include <algorithm>

#include "imuposer/core/error.h"

namespace imuposer {
namespace {

constexpr std::uint64_t kMaxMemberBytes = 4ull << 30;  // refuse absurd sizes before allocating
// Deflate's largest expansion is about 1032:1; anything claiming more is not what it says.
constexpr std::uint64_t kMaxDeflateRatio = 1100;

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

// Stored members are as large as their bytes in the file; deflated ones expand at most
// kMaxDeflateRatio times; other methods (bzip2, xz, zstd) are bounded by kMaxMemberBytes only.
void check_declared_size(const zip_stat_t& st, std::size_t archive_bytes, const std::string& member) {
  if (st.size > kMaxMemberBytes) throw InputError(member + ": member too large");
  if (!(st.valid & ZIP_STAT_COMP_SIZE)) return;
  if (st.comp_size > archive_bytes) throw InputError(member + ": compressed size exceeds the archive (damaged file)");
  const bool stored = (st.valid & ZIP_STAT_COMP_METHOD) && st.comp_method == ZIP_CM_STORE;
  if (stored && st.size != st.comp_size) throw InputError(member + ": stored member's sizes disagree (damaged file)");
  const bool deflated = (st.valid & ZIP_STAT_COMP_METHOD) && st.comp_method == ZIP_CM_DEFLATE;
  if (deflated && st.size > st.comp_size * kMaxDeflateRatio + 1024)
    throw InputError(member + ": declares " + std::to_string(st.size) + " bytes from " + std::to_string(st.comp_size) +
                     " compressed bytes, more than compression can give (damaged or hostile file)");
}

}  // namespace

struct ZipReader::State {
  zip_t* z = nullptr;
  ~State() {
    if (z) zip_discard(z);
  }
};

struct ZipReader::Member::State {
  zip_file_t* f = nullptr;
  std::string name;  // "ARCHIVE:member" for errors
  std::uint64_t size = 0;
  std::uint32_t crc = 0;
  bool has_crc = false;
  ~State() {
    if (f) zip_fclose(f);
  }
};

ZipReader::ZipReader(std::span<const std::uint8_t> data, const std::string& what, const std::string& kind)
    : s_(std::make_unique<State>()), what_(what) {
  zip_error_t err;
  zip_error_init(&err);
  zip_source_t* src = zip_source_buffer_create(data.data(), data.size(), 0, &err);
  if (!src) throw InputError(what + ": cannot read (" + std::string(zip_error_strerror(&err)) + ")");
  s_->z = zip_open_from_source(src, ZIP_RDONLY | ZIP_CHECKCONS, &err);
  if (!s_->z) {
    zip_source_free(src);
    const std::string reason = zip_error_strerror(&err);
    zip_error_fini(&err);
    throw InputError(what + ": not a valid " + kind + ": " + reason);
  }
  zip_error_fini(&err);
  const zip_int64_t n = zip_get_num_entries(s_->z, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(s_->z, i, 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME) || !(st.valid & ZIP_STAT_SIZE))
      throw InputError(what + ": unreadable zip entry " + std::to_string(i));
    const std::string name = st.name;
    if (!name.empty() && name.back() == '/') continue;  // folder entry
    check_declared_size(st, data.size(), what + ":" + name);
    by_name_.try_emplace(name, entries_.size());
    entries_.push_back({name, st.size, static_cast<std::uint64_t>(i)});
  }
}

ZipReader::~ZipReader() = default;

const ZipEntry* ZipReader::find(const std::string& name) const {
  const auto it = by_name_.find(name);
  return it == by_name_.end() ? nullptr : &entries_[it->second];
}

ZipReader::Member::Member(std::unique_ptr<State> s) : s_(std::move(s)) {}
ZipReader::Member::Member(Member&&) noexcept = default;
ZipReader::Member::~Member() = default;

ZipReader::Member ZipReader::open(const ZipEntry& e) const {
  auto m = std::make_unique<Member::State>();
  m->name = what_ + ":" + e.name;
  m->size = e.size;
  zip_stat_t st;
  zip_stat_init(&st);
  if (zip_stat_index(s_->z, e.index, 0, &st) == 0 && (st.valid & ZIP_STAT_CRC)) {
    m->crc = st.crc;
    m->has_crc = true;
  }
  m->f = zip_fopen_index(s_->z, e.index, 0);
  if (!m->f) throw InputError(m->name + ": cannot open member (" + std::string(zip_strerror(s_->z)) + ")");
  return Member(std::move(m));
}

void ZipReader::Member::read_to(std::vector<std::uint8_t>& buf, std::uint64_t n) {
  n = std::min(n, s_->size);
  const std::size_t had = buf.size();
  if (n <= had) return;
  buf.resize(n);
  const zip_int64_t got = zip_fread(s_->f, buf.data() + had, n - had);
  if (got < 0 || static_cast<std::uint64_t>(got) != n - had)
    throw InputError(s_->name + ": truncated or corrupt member (" + std::string(zip_file_strerror(s_->f)) + ")");
}

void ZipReader::Member::finish(const std::vector<std::uint8_t>& buf) const {
  if (s_->has_crc && crc32_of(buf) != s_->crc) throw InputError(s_->name + ": CRC mismatch (the file is damaged)");
}

std::vector<std::uint8_t> ZipReader::read(const ZipEntry& e) const {
  Member m = open(e);
  std::vector<std::uint8_t> buf;
  m.read_to(buf, e.size);
  m.finish(buf);
  return buf;
}

bool looks_like_zip(std::span<const std::uint8_t> data) {
  return data.size() >= 4 && data[0] == 'P' && data[1] == 'K' && data[2] == 3 && data[3] == 4;
}

}  // namespace imuposer
