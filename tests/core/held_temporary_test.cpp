// HeldTemporary and remove_abandoned_temporaries_of: what a killed run left goes, what a live
// writer holds (or has just touched) stays.
#include "imuposer/core/held_temporary.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "imuposer/core/text_file.h"
#include "test_support.h"

namespace imuposer {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

void age(const std::string& path, std::chrono::minutes by) {
  fs::last_write_time(path, fs::file_time_type::clock::now() - by);
}

TEST(HeldTemporary, CreatesAFileOrFolderBesideTheTarget) {
  const fs::path dir = test::scratch_dir();
  const HeldTemporary f((dir / "clip.mp4").string(), HeldTemporary::Kind::file);
  const HeldTemporary d((dir / "frames").string(), HeldTemporary::Kind::folder);
  EXPECT_TRUE(fs::is_regular_file(f.path()));
  EXPECT_TRUE(fs::is_directory(d.path()));
  EXPECT_EQ(fs::path(f.path()).parent_path(), dir);
  EXPECT_EQ(temporaries_of((dir / "clip.mp4").string()), std::vector<std::string>{f.path()});
  EXPECT_THROW(HeldTemporary((dir / "no/such/folder/x").string(), HeldTemporary::Kind::file), InputError);
}

TEST(HeldTemporary, AnAbandonedTemporaryIsRemovedAHeldOrRecentOneKept) {
  const fs::path dir = test::scratch_dir();
  const std::string target = (dir / "clip.mp4").string();
  const std::string abandoned = temporary_path_for(target);  // as a killed run leaves it: no hold
  std::ofstream(abandoned) << "half an MP4";
  const std::string abandoned_folder = temporary_path_for(target);
  fs::create_directories(fs::path(abandoned_folder) / "inner");
  const std::string recent = temporary_path_for(target);
  std::ofstream(recent) << "just created, not yet held";
  const HeldTemporary held(target, HeldTemporary::Kind::file);
  const std::string other = temporary_path_for((dir / "other.mp4").string());
  std::ofstream(other) << "another output's";
  for (const std::string& p : {abandoned, abandoned_folder, held.path(), other}) age(p, 20min);
  age(recent, 5min);

  remove_abandoned_temporaries_of(target);
  EXPECT_FALSE(fs::exists(abandoned));
  EXPECT_FALSE(fs::exists(abandoned_folder));
  EXPECT_TRUE(fs::exists(recent)) << "younger than 10 minutes";
  EXPECT_TRUE(fs::exists(held.path())) << "held by a live writer";
  EXPECT_TRUE(fs::exists(other)) << "another output's temporary";

  remove_abandoned_temporaries_of(target, 1min);
  EXPECT_FALSE(fs::exists(recent));
  EXPECT_TRUE(fs::exists(held.path()));
}

TEST(HeldTemporary, TheHoldEndsWithTheProcess) {
  const fs::path dir = test::scratch_dir();
  const std::string target = (dir / "clip.mp4").string();
  int ready[2], stop[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(stop), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // a writer that holds its temporary until told to die
    const HeldTemporary t(target, HeldTemporary::Kind::file);
    std::ofstream(dir / "child_temporary") << t.path();
    char c = 1;
    (void)!::write(ready[1], &c, 1);
    (void)!::read(stop[0], &c, 1);
    ::_exit(0);  // without unwinding: the temporary stays, as after kill -9
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  std::string path;
  std::ifstream(dir / "child_temporary") >> path;
  age(path, 20min);
  remove_abandoned_temporaries_of(target);
  EXPECT_TRUE(fs::exists(path)) << "held by a live process";
  (void)!::write(stop[1], &c, 1);
  int status = 0;
  ::waitpid(child, &status, 0);
  remove_abandoned_temporaries_of(target);
  EXPECT_FALSE(fs::exists(path)) << "its writer is gone";
  for (int fd : {ready[0], ready[1], stop[0], stop[1]}) ::close(fd);
}

}  // namespace
}  // namespace imuposer
