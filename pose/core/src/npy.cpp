#include "imuposer/core/npy.h"

#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

#include "imuposer/core/error.h"

namespace imuposer {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicLen = 6;

[[noreturn]] void fail(const std::string& what, const std::string& msg) {
  throw InputError(what + ": " + msg);
}

[[noreturn]] void fail_dtype(const std::string& what, const std::string& d) {
  std::string hint = " (expected one of <f4 <f8 <i4 <i8 <u4 |u1)";
  if (d.find('O') != std::string::npos) hint = " (a pickled Python object: re-save it as a numeric array)";
  throw UnsupportedDtypeError(what + ": unsupported dtype '" + d + "'" + hint);
}

DType parse_descr(const std::string& d, const std::string& what) {
  if (d.size() < 2) fail_dtype(what, d);
  const char order = d[0];
  const std::string kind = d.substr(1);
  if (order == '>') fail(what, "big-endian dtype '" + d + "' is not supported (expected little-endian)");
  if (order != '<' && order != '|' && order != '=') fail_dtype(what, d);
  if (kind == "f4") return DType::f32;
  if (kind == "f8") return DType::f64;
  if (kind == "i4") return DType::i32;
  if (kind == "i8") return DType::i64;
  if (kind == "u4") return DType::u32;
  if (kind == "u1" || kind == "b1") return DType::u8;
  fail_dtype(what, d);
}

// Position just after `'key':` in the header dict, or npos.
std::size_t find_value(std::string_view h, std::string_view key) {
  for (const char q : {'\'', '"'}) {
    std::string quoted;
    quoted.reserve(key.size() + 2);
    quoted.push_back(q);
    quoted.append(key);
    quoted.push_back(q);
    std::size_t p = h.find(quoted);
    if (p == std::string_view::npos) continue;
    p += quoted.size();
    while (p < h.size() && (h[p] == ' ')) ++p;
    if (p >= h.size() || h[p] != ':') return std::string_view::npos;
    ++p;
    while (p < h.size() && h[p] == ' ') ++p;
    return p;
  }
  return std::string_view::npos;
}

struct Header {
  DType dtype;
  bool fortran;
  std::vector<std::int64_t> shape;
};

Header parse_header(std::string_view h, const std::string& what) {
  Header out{};
  std::size_t p = find_value(h, "descr");
  if (p == std::string_view::npos || p >= h.size() || (h[p] != '\'' && h[p] != '"'))
    fail(what, "bad npy header: no 'descr'");
  const char q = h[p];
  const std::size_t e = h.find(q, p + 1);
  if (e == std::string_view::npos) fail(what, "bad npy header: unterminated 'descr'");
  out.dtype = parse_descr(std::string(h.substr(p + 1, e - p - 1)), what);

  p = find_value(h, "fortran_order");
  if (p == std::string_view::npos) fail(what, "bad npy header: no 'fortran_order'");
  if (h.substr(p, 4) == "True")
    out.fortran = true;
  else if (h.substr(p, 5) == "False")
    out.fortran = false;
  else
    fail(what, "bad npy header: 'fortran_order' is neither True nor False");

  p = find_value(h, "shape");
  if (p == std::string_view::npos || p >= h.size() || h[p] != '(') fail(what, "bad npy header: no 'shape' tuple");
  const std::size_t close = h.find(')', p);
  if (close == std::string_view::npos) fail(what, "bad npy header: unterminated 'shape'");
  std::string_view dims = h.substr(p + 1, close - p - 1);
  std::int64_t total = 1;
  std::size_t i = 0;
  while (i < dims.size()) {
    while (i < dims.size() && (dims[i] == ' ' || dims[i] == ',')) ++i;
    if (i >= dims.size()) break;
    if (dims[i] < '0' || dims[i] > '9') fail(what, "bad npy header: non-integer in 'shape'");
    std::int64_t v = 0;
    while (i < dims.size() && dims[i] >= '0' && dims[i] <= '9') {
      if (v > (std::numeric_limits<std::int64_t>::max() - 9) / 10) fail(what, "bad npy header: dimension too large");
      v = v * 10 + (dims[i] - '0');
      ++i;
    }
    if (i < dims.size() && dims[i] == 'L') ++i;  // Python 2 longs
    if (out.shape.size() >= kMaxArrayRank)
      fail(what, "bad npy header: more than " + std::to_string(kMaxArrayRank) + " dimensions");
    if (v != 0 && total > std::numeric_limits<std::int64_t>::max() / v / 8)
      fail(what, "bad npy header: array too large");
    total *= v;
    out.shape.push_back(v);
  }
  return out;
}

// For each element in C order, its element offset in Fortran order.
std::vector<std::int64_t> fortran_offsets(const std::vector<std::int64_t>& shape) {
  const std::size_t nd = shape.size();
  std::int64_t n = 1;
  for (auto s : shape) n *= s;
  std::vector<std::int64_t> out(static_cast<std::size_t>(n));
  std::vector<std::int64_t> idx(nd, 0), fstride(nd, 1);
  for (std::size_t d = 1; d < nd; ++d) fstride[d] = fstride[d - 1] * shape[d - 1];
  for (std::int64_t c = 0; c < n; ++c) {
    std::int64_t f = 0;
    for (std::size_t d = 0; d < nd; ++d) f += idx[d] * fstride[d];
    out[c] = f;
    for (std::size_t d = nd; d-- > 0;) {
      if (++idx[d] < shape[d]) break;
      idx[d] = 0;
    }
  }
  return out;
}

// Reorders element bytes between C and Fortran order; `to_c` picks the direction.
std::vector<std::uint8_t> reorder(const std::vector<std::uint8_t>& src, const std::vector<std::int64_t>& shape,
                                  std::size_t esize, bool to_c) {
  std::vector<std::uint8_t> dst(src.size());
  const std::vector<std::int64_t> f = fortran_offsets(shape);
  for (std::size_t c = 0; c < f.size(); ++c) {
    if (to_c)
      std::memcpy(&dst[c * esize], &src[f[c] * esize], esize);
    else
      std::memcpy(&dst[f[c] * esize], &src[c * esize], esize);
  }
  return dst;
}

template <typename T>
NpyArray make(DType t, std::span<const T> v, std::vector<std::int64_t> shape) {
  NpyArray a;
  a.dtype = t;
  a.shape = std::move(shape);
  if (static_cast<std::int64_t>(v.size()) != a.size())
    throw std::invalid_argument("NpyArray: value count does not match shape");
  a.bytes.resize(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(a.bytes.data(), v.data(), a.bytes.size());
  return a;
}

template <typename Out>
std::vector<Out> convert(const NpyArray& a) {
  const std::size_t n = static_cast<std::size_t>(a.size());
  std::vector<Out> out(n);
  const std::uint8_t* b = a.bytes.data();
  auto load = [&](auto tag, std::size_t i) {
    using T = decltype(tag);
    T v;
    std::memcpy(&v, b + i * sizeof(T), sizeof(T));
    return static_cast<Out>(v);
  };
  for (std::size_t i = 0; i < n; ++i) {
    switch (a.dtype) {
      case DType::f32:
        out[i] = load(float{}, i);
        break;
      case DType::f64:
        out[i] = load(double{}, i);
        break;
      case DType::i32:
        out[i] = load(std::int32_t{}, i);
        break;
      case DType::i64:
        out[i] = load(std::int64_t{}, i);
        break;
      case DType::u32:
        out[i] = load(std::uint32_t{}, i);
        break;
      case DType::u8:
        out[i] = load(std::uint8_t{}, i);
        break;
    }
  }
  return out;
}

}  // namespace

std::size_t dtype_size(DType t) {
  switch (t) {
    case DType::f32:
    case DType::i32:
    case DType::u32:
      return 4;
    case DType::f64:
    case DType::i64:
      return 8;
    case DType::u8:
      return 1;
  }
  return 0;
}

std::string dtype_descr(DType t) {
  switch (t) {
    case DType::f32:
      return "<f4";
    case DType::f64:
      return "<f8";
    case DType::i32:
      return "<i4";
    case DType::i64:
      return "<i8";
    case DType::u32:
      return "<u4";
    case DType::u8:
      return "|u1";
  }
  return "";
}

std::int64_t NpyArray::size() const {
  std::int64_t n = 1;
  for (auto s : shape) n *= s;
  return n;
}

std::vector<double> NpyArray::to_doubles() const {
  return convert<double>(*this);
}

std::vector<std::int64_t> NpyArray::to_int64() const {
  if (dtype == DType::f32 || dtype == DType::f64) {
    std::vector<double> d = to_doubles();
    std::vector<std::int64_t> out(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!(d[i] >= -9.2e18 && d[i] <= 9.2e18) || d[i] != static_cast<double>(static_cast<std::int64_t>(d[i])))
        throw InputError("array holds a non-integer value where integers were expected");
      out[i] = static_cast<std::int64_t>(d[i]);
    }
    return out;
  }
  return convert<std::int64_t>(*this);
}

NpyArray NpyArray::from_doubles(std::span<const double> v, std::vector<std::int64_t> s) {
  return make(DType::f64, v, std::move(s));
}
NpyArray NpyArray::from_floats(std::span<const float> v, std::vector<std::int64_t> s) {
  return make(DType::f32, v, std::move(s));
}
NpyArray NpyArray::from_int32(std::span<const std::int32_t> v, std::vector<std::int64_t> s) {
  return make(DType::i32, v, std::move(s));
}
NpyArray NpyArray::from_int64(std::span<const std::int64_t> v, std::vector<std::int64_t> s) {
  return make(DType::i64, v, std::move(s));
}
NpyArray NpyArray::from_uint32(std::span<const std::uint32_t> v, std::vector<std::int64_t> s) {
  return make(DType::u32, v, std::move(s));
}
NpyArray NpyArray::from_bytes(std::span<const std::uint8_t> v, std::vector<std::int64_t> s) {
  return make(DType::u8, v, std::move(s));
}

namespace {

// The magic, version, header length and header of an .npy file: where its data starts and what it holds.
struct Preamble {
  Header header;
  std::size_t data_at = 0, data_bytes = 0;
};

// Where the header dict lies: bytes [offset, offset + length). Checks the magic and version only.
struct HeaderExtent {
  std::size_t offset = 0, length = 0;
};

HeaderExtent header_extent(std::span<const std::uint8_t> f, const std::string& what) {
  if (f.size() < kMagicLen + 4 || std::memcmp(f.data(), kMagic, kMagicLen) != 0)
    fail(what, "not an npy array (bad magic)");
  const int major = f[6];
  if (major == 1) return {10, f[8] | (std::size_t(f[9]) << 8)};
  if (major != 2 && major != 3)
    fail(what, "unsupported npy format version " + std::to_string(major) + " (expected 1, 2 or 3)");
  if (f.size() < 12) fail(what, "truncated npy header");
  return {12, f[8] | (std::size_t(f[9]) << 8) | (std::size_t(f[10]) << 16) | (std::size_t(f[11]) << 24)};
}

Preamble parse_preamble(std::span<const std::uint8_t> f, const std::string& what) {
  const HeaderExtent e = header_extent(f, what);
  if (e.length > f.size() - e.offset) fail(what, "truncated npy header");
  const std::string_view header(reinterpret_cast<const char*>(f.data() + e.offset), e.length);
  Preamble p;
  p.header = parse_header(header, what);
  std::int64_t n = 1;
  for (const std::int64_t d : p.header.shape) n *= d;  // bounded by parse_header
  p.data_bytes = static_cast<std::size_t>(n) * dtype_size(p.header.dtype);
  p.data_at = e.offset + e.length;
  return p;
}

}  // namespace

std::optional<std::uint64_t> npy_file_size(std::span<const std::uint8_t> prefix, const std::string& what) {
  if (prefix.size() < 12) return std::nullopt;
  const HeaderExtent e = header_extent(prefix, what);
  if (e.length > prefix.size() - e.offset) return std::nullopt;  // the header goes on past the prefix
  const Preamble p = parse_preamble(prefix, what);
  return static_cast<std::uint64_t>(p.data_at) + p.data_bytes;
}

NpyArray parse_npy(std::span<const std::uint8_t> f, const std::string& what) {
  const Preamble p = parse_preamble(f, what);
  NpyArray a;
  a.dtype = p.header.dtype;
  a.shape = p.header.shape;
  const std::size_t esize = dtype_size(a.dtype);
  if (f.size() - p.data_at != p.data_bytes)
    fail(what, std::string(f.size() - p.data_at < p.data_bytes ? "truncated npy data ("
                                                               : "npy data longer than its header says (") +
                   std::to_string(f.size() - p.data_at) + " bytes, expected " + std::to_string(p.data_bytes) + ")");
  a.bytes.assign(f.begin() + p.data_at, f.begin() + p.data_at + p.data_bytes);
  if (p.header.fortran && a.shape.size() > 1) a.bytes = reorder(a.bytes, a.shape, esize, true);
  return a;
}

std::vector<std::uint8_t> serialize_npy(const NpyArray& a, bool fortran_order) {
  std::string dict = "{'descr': '" + dtype_descr(a.dtype) +
                     "', 'fortran_order': " + (fortran_order ? "True" : "False") + ", 'shape': (";
  for (std::size_t i = 0; i < a.shape.size(); ++i) {
    dict += std::to_string(a.shape[i]);
    if (a.shape.size() == 1 || i + 1 < a.shape.size()) dict += ",";
    if (i + 1 < a.shape.size()) dict += " ";
  }
  dict += "), }";
  const bool v2 = dict.size() + 1 + 10 > 65535;
  const std::size_t prefix = v2 ? 12 : 10;
  std::size_t total = prefix + dict.size() + 1;
  const std::size_t pad = (64 - total % 64) % 64;
  dict.append(pad, ' ');
  dict += '\n';
  std::vector<std::uint8_t> out(kMagic, kMagic + kMagicLen);
  out.push_back(v2 ? 2 : 1);
  out.push_back(0);
  const std::size_t hl = dict.size();
  out.push_back(hl & 0xff);
  out.push_back((hl >> 8) & 0xff);
  if (v2) {
    out.push_back((hl >> 16) & 0xff);
    out.push_back((hl >> 24) & 0xff);
  }
  out.insert(out.end(), dict.begin(), dict.end());
  if (fortran_order && a.shape.size() > 1) {
    const std::vector<std::uint8_t> body = reorder(a.bytes, a.shape, dtype_size(a.dtype), false);
    out.insert(out.end(), body.begin(), body.end());
  } else {
    out.insert(out.end(), a.bytes.begin(), a.bytes.end());
  }
  return out;
}

}  // namespace imuposer
