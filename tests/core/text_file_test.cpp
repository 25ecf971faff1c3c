// Whole-file reading and atomic writing (issue 11): only regular files are read (FIFOs, devices and
// folders refused at once, never blocking), temporaries are unique per process and call and fit
// the file-name limit, and a write that fails leaves neither a partial target nor a temporary.
#include "imuposer/core/text_file.h"
#include "imuposer/core/file_extension.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sys/mount.h>
#include <sys/stat.h>

#include "imuposer/body/pose_file.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/core/npz.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

TEST(TextFile, RefusesFifosDevicesAndFoldersWithoutBlocking) {
  const fs::path dir = test::scratch_dir();
  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(
      error_of([&] { read_text_file(fifo, "BVH file"); }).find("pipe: a FIFO, not a regular file; expected BVH file"),
      std::string::npos);
  EXPECT_NE(error_of([&] { read_npz(fifo); }).find("pipe: a FIFO, not a regular file"), std::string::npos);
  EXPECT_NE(error_of([&] { read_npz(dir.string()); }).find("a folder, not a regular file"), std::string::npos);
  EXPECT_NE(error_of([&] {
              read_text_file("/dev/zero", "pose file");
            }).find("/dev/zero: a character device, not a regular file"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_text_file((dir / "none").string(), "x"); }).find("none: no such file"),
            std::string::npos);
  std::ofstream(dir / "big") << std::string(100, 'x');
  EXPECT_NE(error_of([&] { read_text_file((dir / "big").string(), "spec", 10); }).find("larger than the 10 bytes"),
            std::string::npos);
  EXPECT_EQ(read_text_file((dir / "big").string(), "spec").size(), 100u);
}

// Outputs through a symlink replace the file it names and leave the link a link (relative, chained,
// dangling); a FIFO or character device takes a text output as it comes and stays what it is; a file
// output (npz) to one is refused naming it, leaving it in place.
TEST(TextFile, WritesFollowSymlinksAndNeverReplaceAFifoOrDevice) {
  const fs::path dir = test::scratch_dir();
  fs::create_directories(dir / "real");
  write_text_file((dir / "real" / "a.json").string(), "old");
  fs::create_symlink("real/a.json", dir / "link.json");
  fs::create_symlink("link.json", dir / "chain.json");
  write_text_file((dir / "chain.json").string(), "new");
  EXPECT_TRUE(fs::is_symlink(dir / "link.json"));
  EXPECT_TRUE(fs::is_symlink(dir / "chain.json"));
  EXPECT_EQ(read_text_file((dir / "real" / "a.json").string(), "x"), "new");
  fs::create_symlink("real/b.npz", dir / "dangling.npz");
  NpzArchive archive;
  const std::vector<float> values = {1.0f, 2.0f};
  archive["x"] = NpyArray::from_floats(values, {2});
  write_npz((dir / "dangling.npz").string(), archive);
  EXPECT_TRUE(fs::is_symlink(dir / "dangling.npz"));
  EXPECT_TRUE(fs::is_regular_file(dir / "real" / "b.npz"));
  EXPECT_EQ(read_npz((dir / "dangling.npz").string()).count("x"), 1u);
  // A link to a folder: its temporary stays beside the link (on the link's file system).
  fs::create_directories(dir / "store");
  fs::create_symlink("store", dir / "ckpt");
  EXPECT_EQ(fs::path(temporary_path_for((dir / "ckpt").string())).parent_path(), dir);
  std::size_t others = 0;  // no temporary left anywhere
  for (const auto& e : fs::recursive_directory_iterator(dir)) others += e.path().extension() == ".tmp";
  EXPECT_EQ(others, 0u);

  const std::string fifo = (dir / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // a reader waiting (as `cat PIPE &`)
  ASSERT_GE(reader, 0);
  write_text_file(fifo, "through the pipe\n");
  char got[64] = {};
  EXPECT_EQ(::read(reader, got, sizeof got - 1), 17);
  ::close(reader);
  EXPECT_STREQ(got, "through the pipe\n");
  EXPECT_NE(error_of([&] { write_npz(fifo, archive); }).find("pipe: a FIFO, not a regular file"), std::string::npos);
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  // Without a reader: refused at once, not waited on.
  EXPECT_NE(error_of([&] { write_text_file(fifo, "x"); }).find("pipe: a FIFO with no reader"), std::string::npos);
  write_text_file("/dev/null", "nothing");
  EXPECT_NE(error_of([&] { write_npz("/dev/null", archive); }).find("/dev/null: a character device"),
            std::string::npos);
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

// The standard output: written through its own descriptor (into a pipe it is read as written; into a
// file opened for appending it appends, the file kept), never replaced; a file output there is refused.
TEST(TextFile, TheStandardOutputIsWrittenThroughItsDescriptor) {
  const fs::path dir = test::scratch_dir();
  const int saved = ::dup(1);
  ASSERT_GE(saved, 0);
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  std::cout.flush();
  ::dup2(p[1], 1);
  write_text_file("/dev/stdout", "into the pipe");
  ::dup2(saved, 1);
  ::close(p[1]);
  char got[64] = {};
  EXPECT_EQ(::read(p[0], got, sizeof got - 1), 13);
  EXPECT_STREQ(got, "into the pipe");
  ::close(p[0]);
  const std::string log = (dir / "log.txt").string();
  write_text_file(log, "line 1\n");
  struct stat before {
  }, after{};
  ASSERT_EQ(::stat(log.c_str(), &before), 0);
  const int f = ::open(log.c_str(), O_WRONLY | O_APPEND);
  ASSERT_GE(f, 0);
  std::cout.flush();
  ::dup2(f, 1);
  write_text_file("/proc/self/fd/1", "line 2\n");
  ::dup2(saved, 1);
  ::close(f);
  ::close(saved);
  ASSERT_EQ(::stat(log.c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_EQ(read_text_file(log, "log"), "line 1\nline 2\n");
  NpzArchive archive;
  EXPECT_NE(error_of([&] { write_npz("/dev/stdout", archive); }).find("/dev/stdout: a standard stream"),
            std::string::npos);
  EXPECT_EQ(own_descriptor("/dev/fd/7"), 7);
  EXPECT_EQ(own_descriptor("/dev/fd/x"), -1);
  EXPECT_EQ(own_descriptor("out.json"), -1);
}

TEST(TextFile, TemporariesAreUniqueAndFitTheNameLimit) {
  const fs::path dir = test::scratch_dir();
  const std::string target = (dir / "out.json").string();
  EXPECT_NE(temporary_path_for(target), temporary_path_for(target));
  const std::string long_name(245, 'n');  // legal; its temporary must be too
  EXPECT_LE(fs::path(temporary_path_for((dir / long_name).string())).filename().string().size(), 255u);
  write_text_file((dir / long_name).string(), "ok\n");
  EXPECT_EQ(read_text_file((dir / long_name).string(), "x"), "ok\n");
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  // Shortened at a character boundary: a name of 2-byte characters keeps whole characters.
  std::string umlauts;
  for (int i = 0; i < 120; ++i) umlauts += "\xc3\xa4";  // ä × 120 = 240 bytes
  const std::string t = fs::path(temporary_path_for((dir / umlauts).string())).filename().string();
  EXPECT_LE(t.size(), 255u);
  const std::string kept = t.substr(1, t.find('.', 1) - 1);  // the (shortened) name between the dots
  EXPECT_LT(kept.size(), umlauts.size());
  EXPECT_EQ(kept.size() % 2, 0u) << "cut inside a character";
}

TEST(FileExtension, IsComparedInLowerCase) {
  EXPECT_EQ(lower_extension("clip.BVH"), ".bvh");
  EXPECT_EQ(lower_extension("a/b.Tar.GZ"), ".gz");
  EXPECT_EQ(lower_extension("a.dir/file"), "");
  EXPECT_EQ(lower_extension("a/.hidden"), "");
}

TEST(TextFile, TemporariesOfAKilledRunAreSweptAndNoOthers) {
  const fs::path dir = test::scratch_dir();
  const std::string target = (dir / "clip.mp4").string();
  std::ofstream(temporary_path_for(target)) << "half";
  fs::create_directories(temporary_path_for(target));  // a half-written checkpoint folder
  std::ofstream(temporary_path_for((dir / "other.mp4").string())) << "someone else's";
  std::ofstream(dir / ".clip.mp4.notes") << "not a temporary";
  remove_temporaries_of(target);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  ASSERT_EQ(left.size(), 2u);
  EXPECT_EQ(left[0], ".clip.mp4.notes");
  EXPECT_EQ(left[1].rfind(".other.mp4.", 0), 0u);
}

TEST(TextFile, AFullDiskLeavesNoPartialFileAndNoTemporary) {
  const fs::path dir = test::scratch_dir() / "full";
  fs::create_directories(dir);
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0) GTEST_SKIP() << "mounting a tmpfs needs root";
  write_text_file((dir / "keep.txt").string(), "kept\n");
  const std::string big(1 << 20, 'x');
  EXPECT_NE(error_of([&] { write_text_file((dir / "big.txt").string(), big); }).find("big.txt: cannot write"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              write_file_atomically((dir / "s.txt").string(), [&](std::ostream& o) { o << big; });
            }).find("s.txt: cannot write"),
            std::string::npos);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"keep.txt"});
  EXPECT_EQ(read_text_file((dir / "keep.txt").string(), "x"), "kept\n");
  ::umount(dir.c_str());
}

TEST(FileLock, OneHolderAtATime) {
  const std::string path = (test::scratch_dir() / "x.lock").string();
  std::optional<FileLock> a = FileLock::try_acquire(path);
  ASSERT_TRUE(a.has_value());
  EXPECT_FALSE(FileLock::try_acquire(path).has_value());
  a.reset();
  EXPECT_TRUE(FileLock::try_acquire(path).has_value());
}

}  // namespace
}  // namespace imuposer
