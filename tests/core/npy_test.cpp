#include "imuposer/core/npy.h"

#include <gtest/gtest.h>

#include <cstring>

#include "imuposer/core/error.h"

namespace imuposer {
namespace {

std::vector<std::uint8_t> raw_npy(int major, const std::string& dict, const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> out = {0x93, 'N', 'U', 'M', 'P', 'Y', static_cast<std::uint8_t>(major), 0};
  std::string h = dict;
  const std::size_t prefix = major == 1 ? 10 : 12;
  while ((prefix + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  const std::size_t n = h.size();
  out.push_back(n & 0xff);
  out.push_back((n >> 8) & 0xff);
  if (major > 1) {
    out.push_back((n >> 16) & 0xff);
    out.push_back((n >> 24) & 0xff);
  }
  out.insert(out.end(), h.begin(), h.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

template <typename T>
std::vector<std::uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<std::uint8_t> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

TEST(Npy, RoundTripsEveryDtype) {
  const std::vector<double> d = {1.5, -2.25, 3.0, 4.0, 5.0, 6.0};
  const std::vector<float> f = {1.5f, -2.25f, 3.0f, 4.0f, 5.0f, 6.0f};
  const std::vector<std::int32_t> i4 = {1, -2, 3, 4, 5, 6};
  const std::vector<std::int64_t> i8 = {1, -2, 3, 4, 5, 6000000000LL};
  const std::vector<std::uint32_t> u4 = {1, 2, 3, 4, 5, 4294967295u};
  const std::vector<std::uint8_t> u1 = {1, 2, 3, 4, 5, 255};
  for (const NpyArray& a :
       {NpyArray::from_doubles(d, {2, 3}), NpyArray::from_floats(f, {2, 3}), NpyArray::from_int32(i4, {2, 3}),
        NpyArray::from_int64(i8, {3, 2}), NpyArray::from_uint32(u4, {6}), NpyArray::from_bytes(u1, {1, 2, 3})}) {
    const NpyArray b = parse_npy(serialize_npy(a), "t");
    EXPECT_EQ(b.dtype, a.dtype);
    EXPECT_EQ(b.shape, a.shape);
    EXPECT_EQ(b.bytes, a.bytes);
  }
  EXPECT_EQ(parse_npy(serialize_npy(NpyArray::from_int64(i8, {6})), "t").to_int64()[5], 6000000000LL);
  EXPECT_DOUBLE_EQ(parse_npy(serialize_npy(NpyArray::from_uint32(u4, {6})), "t").to_doubles()[5], 4294967295.0);
}

TEST(Npy, HeaderIsPaddedToSixtyFourBytes) {
  const auto bytes = serialize_npy(NpyArray::from_doubles(std::vector<double>{1, 2}, {2}));
  const std::size_t header = bytes[8] | (bytes[9] << 8);
  EXPECT_EQ((10 + header) % 64, 0u);
  EXPECT_EQ(bytes[10 + header - 1], '\n');
}

TEST(Npy, ReadsFortranOrderAsCOrder) {
  // 2 × 3 matrix [[1 2 3] [4 5 6]] stored column-major: 1 4 2 5 3 6.
  const auto file =
      raw_npy(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", bytes_of<double>({1, 4, 2, 5, 3, 6}));
  const NpyArray a = parse_npy(file, "t");
  EXPECT_EQ(a.to_doubles(), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  // The writer's Fortran mode round-trips through the reader, including 3-D.
  std::vector<double> v(24);
  for (int i = 0; i < 24; ++i) v[i] = i;
  const NpyArray c = NpyArray::from_doubles(v, {2, 3, 4});
  EXPECT_EQ(parse_npy(serialize_npy(c, true), "t").to_doubles(), v);
}

TEST(Npy, ReadsVersionTwoAndThreeHeaders) {
  for (int major : {2, 3}) {
    const auto file =
        raw_npy(major, "{'descr': '<i4', 'fortran_order': False, 'shape': (3,), }", bytes_of<std::int32_t>({7, 8, 9}));
    EXPECT_EQ(parse_npy(file, "t").to_int64(), (std::vector<std::int64_t>{7, 8, 9})) << "version " << major;
  }
}

TEST(Npy, ReadsScalarsAndEmptyArrays) {
  const auto scalar = raw_npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (), }", bytes_of<double>({2.5}));
  EXPECT_EQ(parse_npy(scalar, "t").to_doubles(), std::vector<double>{2.5});
  const auto empty = raw_npy(1, "{'descr': '<f4', 'fortran_order': False, 'shape': (0, 3), }", {});
  EXPECT_EQ(parse_npy(empty, "t").size(), 0);
}

void expect_error(const std::vector<std::uint8_t>& file, const std::string& fragment) {
  try {
    parse_npy(file, "model.npz:v_template");
    FAIL() << "expected InputError containing '" << fragment << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("model.npz:v_template"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(Npy, RejectsBadInputWithMessagesNamingTheSource) {
  expect_error({'n', 'o', 't', ' ', 'n', 'p', 'y', 0, 0, 0, 0}, "bad magic");
  expect_error(raw_npy(4, "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", bytes_of<double>({1})),
               "version 4");
  expect_error(raw_npy(1, "{'descr': '<c16', 'fortran_order': False, 'shape': (1,), }", std::vector<std::uint8_t>(16)),
               "unsupported dtype");
  expect_error(raw_npy(1, "{'descr': '>f8', 'fortran_order': False, 'shape': (1,), }", bytes_of<double>({1})),
               "big-endian");
  expect_error(raw_npy(1, "{'descr': '<f8', 'shape': (1,), }", bytes_of<double>({1})), "fortran_order");
  expect_error(raw_npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (x,), }", bytes_of<double>({1})), "shape");
  expect_error(raw_npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (4,), }", bytes_of<double>({1, 2})),
               "truncated npy data");
  expect_error(raw_npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999, 99999999999), }", {}),
               "too large");
  // Issue 28: a Fortran-order array of rank 10^6 (ones) ran past 60 s; rank is capped at 32.
  std::string ones;
  for (int i = 0; i < 1000000; ++i) ones += "1,";
  expect_error(raw_npy(2, "{'descr': '<f8', 'fortran_order': True, 'shape': (" + ones + "), }", bytes_of<double>({1})),
               "more than 32 dimensions");
  std::string rank32;
  for (int i = 0; i < 32; ++i) rank32 += "1,";
  EXPECT_EQ(parse_npy(raw_npy(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (" + rank32 + "), }",
                              bytes_of<double>({1})),
                      "rank32")
                .shape.size(),
            32u);
  auto file = raw_npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", bytes_of<double>({1}));
  file.resize(20);
  expect_error(file, "truncated npy header");
}

}  // namespace
}  // namespace imuposer
