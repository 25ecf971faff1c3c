// Writes seed archives for npz_fuzz into the folder given as argv[1]: a tiny body in SMPL's layout
// (stored and deflated), a few single-array archives of each dtype and order, and damaged archives.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "zip_patch.h"

int main(int argc, char** argv) {
  using namespace imuposer;
  if (argc != 2) {
    std::cerr << "usage: npz_fuzz_seeds DIR\n";
    return 2;
  }
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);
  BodyModel b;
  b.v_template.resize(4, 3);
  b.v_template << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  b.faces.resize(4, 3);
  b.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  b.parents = {-1, 0};
  b.joint_names = {"root", "tip"};
  std::vector<Eigen::Triplet<double>> r = {{0, 0, 1.0}, {1, 1, 0.5}, {1, 2, 0.5}};
  b.joint_regressor.resize(2, 4);
  b.joint_regressor.setFromTriplets(r.begin(), r.end());
  std::vector<Eigen::Triplet<double>> w = {{0, 0, 1.0}, {1, 1, 1.0}, {2, 0, 0.5}, {2, 1, 0.5}, {3, 0, 1.0}};
  b.skinning_weights.resize(4, 2);
  b.skinning_weights.setFromTriplets(w.begin(), w.end());
  b.shape_dirs = Eigen::MatrixXd::Constant(12, 1, 0.01);
  b.pose_dirs = Eigen::MatrixXd::Constant(12, 9, 0.001);
  b.sites["h"] = 3;
  const NpzArchive body = body_model_to_npz(b);
  write_npz((dir / "body_deflated.npz").string(), body, true);
  write_npz((dir / "body_stored.npz").string(), body, false);
  NpzArchive arrays;
  arrays["f4"] = NpyArray::from_floats(std::vector<float>{1, 2, 3, 4, 5, 6}, {2, 3});
  arrays["i8"] = NpyArray::from_int64(std::vector<std::int64_t>{-1, 2}, {2});
  arrays["u4"] = NpyArray::from_uint32(std::vector<std::uint32_t>{4294967295u}, {1});
  write_npz((dir / "arrays.npz").string(), arrays, false);
  // Damaged on purpose (issue 11): a flipped data byte (CRC), a member declaring 4 GB from a few
  // hundred compressed bytes, one declaring a size its npy header contradicts, an empty file.
  NpzArchive zeros;
  zeros["z"] = NpyArray::from_doubles(std::vector<double>(8192, 0.0), {8192});
  const auto bytes_of = [&](const std::string& name) {
    std::ifstream in(dir / name, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const auto write_bytes = [&](const std::string& name, const std::vector<std::uint8_t>& b) {
    std::ofstream(dir / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
  };
  write_npz((dir / "zeros_stored.npz").string(), zeros, false);
  write_npz((dir / "zeros_deflated.npz").string(), zeros, true);
  write_bytes("crc_flipped.npz", test::with_flipped_data_byte(bytes_of("zeros_stored.npz")));
  write_bytes("declared_4gb.npz", test::with_declared_size(bytes_of("zeros_deflated.npz"), 0xfffffff0u));
  write_bytes("declared_wrong.npz", test::with_declared_size(bytes_of("zeros_deflated.npz"), 65672));
  write_bytes("empty.npz", {});
  std::cout << "wrote seeds to " << dir.string() << "\n";
  return 0;
}
