#include "imuposer/core/npz.h"

#include <gtest/gtest.h>

#include <fstream>

#include "imuposer/core/error.h"
#include "test_support.h"
#include "zip_patch.h"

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

  EXPECT_NE(test::error_of([&] {
              npz_get(sample_archive(), "v_template", "body.npz");
            }).find("body.npz: missing key 'v_template'"),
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
  EXPECT_NE(test::error_of([&] { write_npz(path, sample_archive()); }).find("folder does not exist"),
            std::string::npos);
  // A successful write replaces the file whole and leaves no temporary beside it.
  write_npz((dir / "x.npz").string(), sample_archive());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

NpzArchive one_member(std::size_t n) {
  NpzArchive a;
  a["z"] = NpyArray::from_doubles(std::vector<double>(n, 0.0), {static_cast<std::int64_t>(n)});
  return a;
}

TEST(Npz, AFlippedDataByteFailsTheCrc) {
  const auto path = test::scratch_dir() / "s.npz";
  write_npz(path.string(), one_member(64), false);  // stored: the bytes are the data
  const auto bytes = test::with_flipped_data_byte(read_all(path));
  EXPECT_NE(test::error_of([&] { read_npz_bytes(bytes, "flipped.npz"); }).find("flipped.npz:z.npy: CRC mismatch"),
            std::string::npos);
}

TEST(Npz, DeclaredSizesAreBoundedBeforeAllocating) {
  const auto dir = test::scratch_dir();
  write_npz((dir / "c.npz").string(), one_member(8192), true);  // 64 KiB of zeros, deflated to a few hundred bytes
  const auto good = read_all(dir / "c.npz");
  // The entry claims 4 GB: more than its compressed bytes can expand to.
  const auto bomb = test::with_declared_size(good, 0xfffffff0u);
  EXPECT_NE(
      test::error_of([&] { read_npz_bytes(bomb, "bomb.npz"); }).find("bomb.npz:z.npy: declares 4294967280 bytes from"),
      std::string::npos);
  EXPECT_NE(test::error_of([&] { read_npz_bytes(bomb, "bomb.npz"); }).find("more than compression can give"),
            std::string::npos);
  // A size the compressed bytes could give, but not the one the npy header describes.
  const auto wrong = test::with_declared_size(good, 65664 + 8);
  EXPECT_NE(test::error_of([&] {
              read_npz_bytes(wrong, "wrong.npz");
            }).find("declares 65672 bytes but its npy header describes 65664"),
            std::string::npos);
  // An empty file is named as such, not as a missing key.
  std::ofstream(dir / "empty.npz").close();
  EXPECT_NE(test::error_of([&] {
              read_npz((dir / "empty.npz").string());
            }).find("empty.npz: empty file, not an .npz archive"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer
