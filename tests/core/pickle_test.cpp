// The pickle reader on files Python writes in the published layouts (tests/core/write_test_pickles.py,
// Debian's python3-numpy and python3-scipy): values read back exactly, the official SMPL .pkl (Python 2
// and 3) loads into the body it was made from, and bad input is one InputError naming file and cause.
#include "imuposer/core/pickle.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/text_file.h"
#include "test_pickles.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

NpyArray npy(const std::string& name) {
  return parse_npy(read_binary_file((test::python_pickle_dir() / name).string(), "npy"), name);
}

void expect_same_array(const NpyArray& got, const NpyArray& want, const std::string& key) {
  EXPECT_EQ(got.shape, want.shape) << key;
  ASSERT_EQ(got.size(), want.size()) << key;
  if (want.dtype == DType::i64 || want.dtype == DType::u8) {
    EXPECT_EQ(got.to_int64(), want.to_int64()) << key;
  } else {
    EXPECT_EQ(got.dtype, want.dtype) << key;
    EXPECT_EQ(got.to_doubles(), want.to_doubles()) << key;  // exact: the same bits
  }
}

const char* const kValueKeys[] = {"f4",
                                  "f8",
                                  "i1",
                                  "i2",
                                  "i4",
                                  "i8",
                                  "u1",
                                  "u2",
                                  "u4",
                                  "u8",
                                  "b1",
                                  "big_endian_f8",
                                  "big_endian_i4",
                                  "fortran",
                                  "fortran_3d",
                                  "zero_d",
                                  "empty",
                                  "scalar_f8",
                                  "scalar_i8",
                                  "python_int",
                                  "python_float",
                                  "list_of_numbers"};

TEST(Pickle, EveryDtypeOrderAndProtocolReadsBackExactly) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  for (const char* file : {"values.pkl", "values_py2.pkl", "values_p2.pkl"}) {
    const Pickle p = read_pickle_file((test::python_pickle_dir() / file).string());
    for (const char* key : kValueKeys) {
      const PickleValue* v = p.find(p.root(), key);
      ASSERT_NE(v, nullptr) << file << ":" << key;
      expect_same_array(p.to_array(*v, key), npy(std::string("values.") + key + ".npy"), std::string(file) + ":" + key);
    }
    if (std::string(file) == "values_p2.pkl") continue;  // the others also hold non-array values
    const PickleValue* nested = p.find(p.root(), "nested");
    ASSERT_NE(nested, nullptr);
    EXPECT_EQ(p.text_of(*p.find(*nested, "text")), "ünïcode") << file;  // Python 2: Latin-1 bytes → UTF-8
    const PickleValue* inner = p.find(*nested, "inner");
    ASSERT_EQ(inner->items.size(), 2u);
    EXPECT_EQ(p.at(inner->items[0]).integer, 1);
    EXPECT_EQ(p.at(inner->items[1]).kind, PickleValue::Kind::tuple);
    EXPECT_EQ(p.find(p.root(), "none")->kind, PickleValue::Kind::none);
  }
}

// Torch tensors pickled with pickle.dump (each storage a legacy torch.save blob), as the IMUPoser
// dataset is: values, strides and offsets read back exactly.
TEST(Pickle, TorchTensorsInAPlainPickleReadBackExactly) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  if (!fs::exists(test::python_pickle_dir() / "tensors_p2.pkl"))
    GTEST_SKIP() << "writing torch tensors needs Debian's python3-torch (bash scripts/setup.sh installs it)";
  for (const char* file : {"tensors_p2.pkl", "tensors_p4.pkl"}) {
    const NpzArchive a = read_pickle_file((test::python_pickle_dir() / file).string()).arrays();
    for (const char* key : {"imu", "pose", "view", "transposed", "flags"}) {
      ASSERT_TRUE(a.count(key)) << file << ":" << key;
      expect_same_array(a.at(key), npy(std::string("tensors.") + key + ".npy"), std::string(file) + ":" + key);
    }
  }
}

// torch.save files (zip: archive/data.pkl over archive/data/KEY), as the official preprocessing writes
// pose.pt, vacc.pt, … and its 25 fps dicts: a dict, a list and a bare tensor at the root read back exactly.
TEST(Pickle, TorchSaveFilesReadBackExactly) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  if (!fs::exists(test::python_pickle_dir() / "tensors.pt"))
    GTEST_SKIP() << "writing torch.save files needs Debian's python3-torch (bash scripts/setup.sh installs it)";
  const NpzArchive a = read_pickle_file((test::python_pickle_dir() / "tensors.pt").string()).arrays();
  for (const char* key : {"imu", "pose", "view", "transposed", "flags"}) {
    ASSERT_TRUE(a.count(key)) << key;
    expect_same_array(a.at(key), npy(std::string("tensors.") + key + ".npy"), std::string("tensors.pt:") + key);
  }
  const Pickle list = read_pickle_file((test::python_pickle_dir() / "tensor_list.pt").string());
  ASSERT_EQ(list.root().kind, PickleValue::Kind::list);
  ASSERT_EQ(list.root().items.size(), 2u);
  expect_same_array(list.to_array(list.at(list.root().items[0]), "0"), npy("tensors.imu.npy"), "tensor_list.pt:0");
  expect_same_array(list.to_array(list.at(list.root().items[1]), "1"), npy("tensors.view.npy"), "tensor_list.pt:1");
  const Pickle bare = read_pickle_file((test::python_pickle_dir() / "tensor.pt").string());
  expect_same_array(bare.to_array(bare.root(), "root"), npy("tensors.pose.npy"), "tensor.pt");
  const std::string legacy = (test::python_pickle_dir() / "tensors_legacy.pt").string();
  EXPECT_NE(error_of([&] { read_pickle_file(legacy); }).find(legacy + ": a legacy torch.save file"), std::string::npos)
      << error_of([&] { read_pickle_file(legacy); });
  // Hostile torch.save zips: one line each, before the memory they declare is taken.
  const std::pair<const char*, const char*> hostile[] = {
      {"pt_count_overflow.pt", "torch storage '0' holds 0 bytes, not 2305843009213693952 elements"},
      {"pt_wide_stride.pt", "a tensor stride is an integer wider than 64 bits"},
      {"pt_same_tensor.pt", "a tensor of 14400000 elements over a storage of 72 (a stride-0 broadcast beyond 16 MiB)"},
      // Issue 28: rank without bound spun for hours; stride 0 widened one byte into 900,000 frames.
      {"pt_high_rank.pt", "an array of more than 32 dimensions"},
      {"pt_rank40.pt", "an array of more than 32 dimensions"},
      {"pt_stride0.pt", "a stride-0 broadcast beyond 16 MiB"},
      {"pt_big_datapkl.pt", "archive/data.pkl declares 83886083 bytes, more than the file allows"}};
  for (const auto& [file, want] : hostile) {
    const std::string e = error_of([&] {
      const Pickle p = read_pickle_file((test::python_pickle_dir() / file).string());
      for (const std::uint32_t id : p.root().items) p.to_array(p.at(id), "item");
    });
    EXPECT_NE(e.find(want), std::string::npos) << file << ": " << e;
  }
  // An .npz is a zip without data.pkl; a storage member cut short is named.
  const fs::path dir = test::scratch_dir();
  write_npz((dir / "a.npz").string(), {{"x", NpyArray::from_doubles(std::vector<double>{1, 2}, {2})}});
  EXPECT_NE(error_of([&] { read_pickle_file((dir / "a.npz").string()); }).find("without data.pkl"), std::string::npos);
}

TEST(Pickle, OfficialSmplPklInPython2And3LoadsIntoTheBodyItWasMadeFrom) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  const BodyModel ref = load_default_body();
  const NpyArray shapedirs = npy("smpl.shapedirs.npy"), posedirs = npy("smpl.posedirs.npy");
  for (const char* file : {"smpl_py2.pkl", "smpl_py3.pkl"}) {
    const BodyModel b = load_body_model((test::python_pickle_dir() / file).string());
    EXPECT_EQ(b.v_template, ref.v_template) << file;
    EXPECT_EQ(b.faces, ref.faces) << file;
    EXPECT_EQ(b.parents, ref.parents) << file;
    EXPECT_EQ((Eigen::MatrixXd(b.skinning_weights) - Eigen::MatrixXd(ref.skinning_weights)).cwiseAbs().maxCoeff(), 0.0)
        << file;
    EXPECT_EQ((Eigen::MatrixXd(b.joint_regressor) - Eigen::MatrixXd(ref.joint_regressor)).cwiseAbs().maxCoeff(), 0.0)
        << file;                             // from scipy CSC (Python 2) and CSR (Python 3)
    ASSERT_EQ(b.shape_count(), 10) << file;  // the chumpy Ch's array
    const std::vector<double> sd = shapedirs.to_doubles(), pd = posedirs.to_doubles();
    // shapedirs (V, 3, B) → shape_dirs (3V, B): row 3v + k, column b.
    EXPECT_EQ(b.shape_dirs(3 * 5 + 1, 7), sd[(5 * 3 + 1) * 10 + 7]) << file;
    EXPECT_EQ(b.pose_dirs(3 * 9 + 2, 200), pd[(9 * 3 + 2) * 207 + 200]) << file;
    EXPECT_EQ(b.joint_names[1], "left_hip") << file;
  }
}

TEST(Pickle, RefusesGlobalsObjectArraysAndBrokenFilesWithOneLine) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  const std::string sys = (test::python_pickle_dir() / "os_system.pkl").string();
  EXPECT_NE(error_of([&] { read_pickle_file(sys); }).find(sys + ": pickle: global 'posix.system' is not allowed"),
            std::string::npos)
      << error_of([&] { read_pickle_file(sys); });
  const std::string obj = (test::python_pickle_dir() / "object_array.pkl").string();
  EXPECT_NE(error_of([&] { read_pickle_file(obj); }).find("object array"), std::string::npos)
      << error_of([&] { read_pickle_file(obj); });
  // Every truncation of a real file is an InputError naming it (never a crash or a partial read).
  const std::vector<std::uint8_t> full =
      read_binary_file((test::python_pickle_dir() / "values.pkl").string(), "pickle");
  for (std::size_t n = 0; n < full.size(); n += 7) {
    const std::string e = error_of([&] { Pickle(std::span(full.data(), n), "cut.pkl"); });
    EXPECT_EQ(e.rfind("cut.pkl: ", 0), 0u) << n << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  const auto run = [](std::vector<std::uint8_t> b) { return error_of([&] { Pickle(b, "x.pkl"); }); };
  EXPECT_NE(run({0x80, 0x02, 0xff}).find("unknown opcode 0xff"), std::string::npos);
  EXPECT_NE(run({0x80, 0x09, '.'}).find("protocol 9"), std::string::npos);
  // A declared size far beyond the file is refused before allocating.
  EXPECT_NE(run({0x80, 0x04, 0x8e, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f}).find("truncated pickle"),
            std::string::npos);
  EXPECT_NE(run({0x80, 0x02, 'h', 0x05, '.'}).find("memo entry 5 was never stored"), std::string::npos);
  EXPECT_NE(run({0x80, 0x02, 'a', '.'}).find("stack underflow"), std::string::npos);
  // A nesting bomb: a million nested lists cost a million values, no recursion.
  std::vector<std::uint8_t> bomb = {0x80, 0x02};
  for (int i = 0; i < 1000000; ++i) bomb.push_back(']');
  for (int i = 0; i < 999999; ++i) bomb.push_back('a');
  bomb.push_back('.');
  EXPECT_EQ(run(bomb), "");
  // A dict BUILT from itself doubles each time: refused at the item cap, not after gigabytes.
  std::vector<std::uint8_t> doubling = {0x80, 0x02, '}', 'K', 1, 'K', 2, 's'};
  for (int i = 0; i < 40; ++i) doubling.insert(doubling.end(), {'2', 'b'});
  doubling.push_back('.');
  EXPECT_NE(run(doubling).find("container items"), std::string::npos) << run(doubling);
  // A chumpy object holding itself: an error, not a stack overflow.
  const Pickle cycle(read_binary_file((test::python_pickle_dir() / "chumpy_cycle.pkl").string(), "pickle"), "c.pkl");
  EXPECT_NE(error_of([&] { cycle.arrays(); }).find("c.pkl:shapedirs: arrays nested too deeply"), std::string::npos);
  // One huge empty sparse matrix under 40 keys: the dense copies stop at the file's budget.
  const Pickle keys(read_binary_file((test::python_pickle_dir() / "sparse_keys.pkl").string(), "pickle"), "k.pkl");
  EXPECT_NE(error_of([&] { keys.arrays(); }).find("more memory than the file allows"), std::string::npos);
  const Pickle indptr(read_binary_file((test::python_pickle_dir() / "sparse_indptr.pkl").string(), "pickle"), "i.pkl");
  EXPECT_NE(error_of([&] { indptr.arrays(); }).find("i.pkl:J_regressor: sparse indptr is not increasing"),
            std::string::npos)
      << error_of([&] { indptr.arrays(); });
  EXPECT_NE(run({'P', 'K', 3, 4, 0, 0}).find("not a valid torch.save (zip) archive"), std::string::npos)
      << run({'P', 'K', 3, 4, 0, 0});
  // A persistent id outside a torch.save file.
  EXPECT_NE(run({0x80, 0x02, 'N', 'Q', '.'}).find("persistent id"), std::string::npos);
  EXPECT_NE(error_of([&] { read_pickle_file("/nonexistent/x.pkl"); }).find("/nonexistent/x.pkl"), std::string::npos);
  // A SMPL pickle without a key the body needs names the key.
  const fs::path dir = test::scratch_dir();
  write_text_file((dir / "empty.pkl").string(), std::string("\x80\x02}.", 4));
  EXPECT_NE(error_of([&] { load_body_model((dir / "empty.pkl").string()); }).find("v_template"), std::string::npos);
}

// Issue 28: storage blobs nested in storage blobs overflowed the stack (6,000 deep: SIGSEGV); a blob or an
// _codecs.encode call replayed 4,000 times from the memo took gigabytes. Each is one InputError now, the
// replays at the file's one memory budget (8× its size + 64 MiB), whatever made the bytes.
TEST(Pickle, NestedBlobsAndMemoReplaysStopAtOneLine) {
  if (test::python_pickle_dir().empty()) GTEST_SKIP() << test::kNeedPythonPickles;
  const std::pair<const char*, const char*> hostile[] = {
      {"nested_blobs.pkl", "pickle: a torch storage blob inside a storage blob"},
      {"nested_blobs_seed.pkl", "pickle: a torch storage blob inside a storage blob"},
      {"memo_replay.pkl", "would take more than 8× the file's size plus 64 MiB"},
      {"memo_encode.pkl", "would take more than 8× the file's size plus 64 MiB"}};
  for (const auto& [file, want] : hostile) {
    const std::string path = (test::python_pickle_dir() / file).string();
    const std::string e = error_of([&] { read_pickle_file(path); });
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << e;
    EXPECT_NE(e.find(want), std::string::npos) << file << ": " << e;
  }
  // The seeds' smaller replays (100 × 16 KiB) are within the budget: read, not refused.
  for (const char* file : {"memo_replay_seed.pkl", "memo_encode_seed.pkl"}) {
    const Pickle p = read_pickle_file((test::python_pickle_dir() / file).string());
    EXPECT_EQ(p.root().items.size(), 100u) << file;
  }
}

// Issue 28: an error quoting a file's bytes escapes control bytes (an ESC drove the terminal, a NUL cut the
// message off); UTF-8 text stays readable.
TEST(Pickle, ErrorsEscapeTheFilesControlBytes) {
  const auto run = [](const std::string& b) {
    const std::vector<std::uint8_t> v(b.begin(), b.end());
    return error_of([&] { Pickle(v, "x.pkl"); });
  };
  static const char kFile[] = "\x80\x02" "cos\x1b[31m\nsys\0tem\xc3\xa9\n.";
  const std::string e = run(std::string(kFile, sizeof kFile - 1));
  EXPECT_NE(e.find("global 'os\\x1b[31m.sys\\x00tem\xc3\xa9' is not allowed"), std::string::npos) << e;
  EXPECT_EQ(e.find('\x1b'), std::string::npos) << e;
  EXPECT_NE(e.find("(at byte"), std::string::npos) << e;  // nothing after the NUL was cut off
}

}  // namespace
}  // namespace imuposer

