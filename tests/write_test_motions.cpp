// Writes the hand-written test motions (motion_test_files.h) into the folder argv[1]: cmu_tpose.bvh
// (CLI tests, BVH fuzz seed), cmu_slow.bvh (an implausible frame rate), bandai_style.bvh (whole local
// positions in every joint's position channels; a BVH fuzz seed) and small.asf_amc (an ASF, a NUL byte, an AMC:
// the ASF/AMC fuzz seed).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "motion_test_files.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_test_motions DIR\n";
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "cmu_tpose.bvh", std::ios::binary) << imuposer::test::cmu_tpose_bvh();
  // A frame rate outside 1–1000 Hz (Frame Time 1e6 s): refused by name (issue 11; a BVH fuzz seed).
  std::ofstream(dir / "cmu_slow.bvh", std::ios::binary)
      << imuposer::test::cmu_bvh(2, imuposer::test::frame_rows(2), 1e6);
  std::ofstream(dir / "bandai_style.bvh", std::ios::binary)
      << imuposer::test::bandai_style_bvh({imuposer::test::bandai_standing(), imuposer::test::bandai_standing(90, 10)});
  std::ofstream asf_amc(dir / "small.asf_amc", std::ios::binary);
  asf_amc << imuposer::test::small_asf() << '\0' << imuposer::test::small_amc(2);
  return asf_amc ? 0 : 1;
}
