// NumPy .npy arrays: parse and serialize (format versions 1.0, 2.0, 3.0).
//
// Written by hand because no Debian package provides a C++ npy reader; the format is a short text
// header (a Python dict literal) followed by raw little-endian data, documented in numpy's
// `numpy.lib.format`. Supported dtypes: <f4 <f8 <i4 <i8 <u4 |u1 (and |b1 read as u1); C and Fortran order.
#pragma once
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imuposer {

enum class DType { f32, f64, i32, i64, u32, u8 };

// Size in bytes of one element of `t`.
std::size_t dtype_size(DType t);
// numpy's descr string for `t`, e.g. "<f8".
std::string dtype_descr(DType t);

// An n-dimensional array, always held in C (row-major) order after parsing.
// The most dimensions any reader here accepts (numpy's own limit is 64; SMPL files need 3): a header or
// pickle declaring more is refused before any per-dimension work.
inline constexpr std::size_t kMaxArrayRank = 32;

struct NpyArray {
  DType dtype = DType::f64;
  std::vector<std::int64_t> shape;  // empty = scalar
  std::vector<std::uint8_t> bytes;  // element data, C order, little-endian
  std::string unsupported;          // non-empty: a placeholder for a member of unsupported dtype (the error text)

  std::int64_t size() const;  // number of elements (product of shape)
  // Element values converted to double / int64 (C order). Integer ↔ float conversion is exact for
  // the ranges body models use.
  std::vector<double> to_doubles() const;
  std::vector<std::int64_t> to_int64() const;

  static NpyArray from_doubles(std::span<const double> values, std::vector<std::int64_t> shape);
  static NpyArray from_floats(std::span<const float> values, std::vector<std::int64_t> shape);
  static NpyArray from_int32(std::span<const std::int32_t> values, std::vector<std::int64_t> shape);
  static NpyArray from_int64(std::span<const std::int64_t> values, std::vector<std::int64_t> shape);
  static NpyArray from_uint32(std::span<const std::uint32_t> values, std::vector<std::int64_t> shape);
  static NpyArray from_bytes(std::span<const std::uint8_t> values, std::vector<std::int64_t> shape);
};

// Parses a complete .npy file held in memory. `what` names the source in errors
// ("body.npz:v_template"). Throws InputError on a bad magic, header, dtype or truncated data.
NpyArray parse_npy(std::span<const std::uint8_t> file, const std::string& what);

// The size of the whole .npy file its header declares (header + shape × dtype size), from a prefix
// of it; nullopt when the prefix is too short to hold the header. Throws as parse_npy does on a bad
// header (UnsupportedDtypeError for an element type the project does not read).
std::optional<std::uint64_t> npy_file_size(std::span<const std::uint8_t> prefix, const std::string& what);

// Serializes `a` as a .npy file (version 1.0 header, or 2.0 when the header needs it; C order).
// `fortran_order` writes the data column-major instead (used by tests of the reader).
std::vector<std::uint8_t> serialize_npy(const NpyArray& a, bool fortran_order = false);

}  // namespace imuposer
