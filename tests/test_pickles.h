// The pickles tests/core/write_test_pickles.py writes (Debian's python3-numpy and python3-scipy),
// once per test process, in a temp folder of its own (ctest runs tests as parallel processes), removed
// when the process ends; an empty path when Python or its modules are missing.
#pragma once
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace imuposer::test {

inline const std::filesystem::path& python_pickle_dir() {
  struct Folder {
    std::filesystem::path path, made;
    Folder() {
      made = std::filesystem::temp_directory_path() / ("imuposer-test-pickles-" + std::to_string(::getpid()));
      std::filesystem::remove_all(made);
      const std::string src = IMUPOSER_SOURCE_DIR;
      const std::string cmd = "/usr/bin/python3 " + src + "/tests/core/write_test_pickles.py " + src +
                              "/assets/bodies/default_body.npz " + made.string() + " >/dev/null 2>&1";
      if (std::system(cmd.c_str()) == 0) path = made;
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(made, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

inline constexpr const char* kNeedPythonPickles =
    "writing the test pickles needs Debian's python3-numpy and python3-scipy (bash scripts/setup.sh installs them)";

}  // namespace imuposer::test
