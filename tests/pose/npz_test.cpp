#include "imuposer/pose/npz.h"

#include <gtest/gtest.h>

#include <fstream>

#include "imuposer/pose/error.h"
#include "test_support.h"

namespace imuposer {
namespace {

std::vector<std::uint8_t> read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

NpzArchive sample_archive() {
  NpzArchive a;
  a["x"] = NpyArray::from_doubles(std::vector<double>{1, 2, 3, 4}, {2, 2});
  a["ids"] = NpyArray::from_int32(std::vector<std::int32_t>{5, 6, 7}, {3});
  return a;
}

TEST(Npz, RoundTripsStoredAndDeflated) {
  const auto dir = test::scratch_dir();
  for (bool compress : {false, true}) {
    const auto path = (dir / (compress ? "c.npz" : "s.npz")).string();
    write_npz(path, sample_archive(), compress);
    const NpzArchive b = read_npz(path);
    ASSERT_EQ(b.size(), 2u);
    EXPECT_EQ(b.at("x").to_doubles(), (std::vector<double>{1, 2, 3, 4}));
    EXPECT_EQ(b.at("x").shape, (std::vector<std::int64_t>{2, 2}));
    EXPECT_EQ(b.at("ids").to_int64(), (std::vector<std::int64_t>{5, 6, 7}));
  }
}

TEST(Npz, EqualInputGivesEqualBytes) {
  const auto dir = test::scratch_dir();
  write_npz((dir / "a.npz").string(), sample_archive());
  write_npz((dir / "b.npz").string(), sample_archive());
  EXPECT_EQ(read_all(dir / "a.npz"), read_all(dir / "b.npz"));
}

TEST(Npz, BadArchivesGiveErrorsNamingTheFile) {
  const auto dir = test::scratch_dir();
  const auto good = (dir / "good.npz").string();
  write_npz(good, sample_archive());
  const auto bytes = read_all(good);

  const auto missing = (dir / "missing.npz").string();
  EXPECT_NE(test::error_of([&] { read_npz(missing); }).find(missing + ": no such file"), std::string::npos);

  const auto text = dir / "text.npz";
  std::ofstream(text) << "this is not a zip archive";
  const std::string e1 = test::error_of([&] { read_npz(text.string()); });
  EXPECT_NE(e1.find(text.string()), std::string::npos) << e1;
  EXPECT_NE(e1.find("not a valid .npz"), std::string::npos) << e1;

  for (std::size_t cut : {bytes.size() / 2, bytes.size() - 10, std::size_t{30}}) {
    std::vector<std::uint8_t> truncated(bytes.begin(), bytes.begin() + static_cast<long>(cut));
    const std::string e = test::error_of([&] { read_npz_bytes(truncated, "cut.npz"); });
    EXPECT_NE(e.find("cut.npz"), std::string::npos) << "cut at " << cut << ": " << e;
  }

  EXPECT_NE(test::error_of([&] { npz_get(sample_archive(), "v_template", "body.npz"); }).find("body.npz: missing key 'v_template'"),
            std::string::npos);
}

TEST(Npz, CorruptDeflatedMemberIsReported) {
  const auto dir = test::scratch_dir();
  const auto path = dir / "c.npz";
  NpzArchive a;
  std::vector<double> big(4096);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i % 97);
  a["big"] = NpyArray::from_doubles(big, {4096});
  write_npz(path.string(), a, true);
  auto bytes = read_all(path);
  for (std::size_t i = 60; i < 200; ++i) bytes[i] ^= 0x5a;  // inside the compressed stream
  const std::string e = test::error_of([&] { read_npz_bytes(bytes, "corrupt.npz"); });
  EXPECT_NE(e.find("corrupt.npz"), std::string::npos) << e;
}

TEST(Npz, FailedWriteLeavesNothingBehind) {
  const auto dir = test::scratch_dir();
  const auto path = (dir / "nofolder" / "x.npz").string();
  EXPECT_NE(test::error_of([&] { write_npz(path, sample_archive()); }).find("folder does not exist"), std::string::npos);
  // A successful write replaces the file whole and leaves no temporary beside it.
  write_npz((dir / "x.npz").string(), sample_archive());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace imuposer
