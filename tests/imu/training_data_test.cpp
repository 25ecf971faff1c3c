#include "imuposer/imu/training_data.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "imuposer/body/body_model_io.h"
#include "imuposer/body/skinning.h"
#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/motion/heading.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;

Motion walkish(int frames, double fps, double phase) {
  return test::walking_motion(frames, fps, phase);
}

// Three subjects, four clips, in AMASS's DATASET/SUBJECT/clip.npz layout.
fs::path make_motions(const fs::path& dir) {
  const fs::path root = dir / "motions";
  int k = 0;
  for (const char* s : {"s1", "s2", "s3"}) {
    fs::create_directories(root / "ds" / s);
    write_amass_motion(walkish(120, 60, k), (root / "ds" / s / "a.npz").string());
    ++k;
  }
  write_amass_motion(walkish(50, 100, 9), (root / "ds" / "s1" / "b.npz").string());
  return root;
}

TEST(TrainingData, ShardsSplitBySubjectWithMirrorsAndManifest) {
  const auto dir = test::scratch_dir();
  SynthOptions o;
  o.motions_dir = make_motions(dir).string();
  o.out_dir = (dir / "out").string();
  o.val_fraction = 0.34;  // one of three subjects
  o.shard_frames = 60;    // several shards
  const BodyModel body = load_default_body();
  const SynthSummary s = synthesize_dataset(body, o);
  EXPECT_EQ(s.clips, 4);
  EXPECT_EQ(s.sequences, 8);  // each clip and its mirror
  EXPECT_EQ(s.val_subjects.size(), 1u);
  EXPECT_EQ(s.train_subjects.size(), 2u);
  for (const auto& v : s.val_subjects) EXPECT_EQ(std::count(s.train_subjects.begin(), s.train_subjects.end(), v), 0);
  std::ifstream in(dir / "out" / "manifest.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  long frames = 0;
  int shards = 0;
  for (const char* split : {"train", "val"})
    for (const auto& name : m[split]["shards"]) {
      ++shards;
      const NpzArchive a = read_npz((dir / "out" / name.get<std::string>()).string());
      const auto starts = a.at("starts").to_int64();
      const long n = static_cast<long>(starts.back());
      frames += n;
      EXPECT_EQ(a.at("acc").shape, (std::vector<std::int64_t>{n, 5, 3}));
      EXPECT_EQ(a.at("ori").shape, (std::vector<std::int64_t>{n, 5, 9}));
      EXPECT_EQ(a.at("pose").shape, (std::vector<std::int64_t>{n, 72}));
      const auto meta_bytes = a.at("meta").to_int64();
      const nlohmann::json meta = nlohmann::json::parse(std::string(meta_bytes.begin(), meta_bytes.end()));
      for (const auto& seq : meta["sequences"]) {
        const std::string subject = seq["subject"];
        const bool in_val = std::find(s.val_subjects.begin(), s.val_subjects.end(), subject) != s.val_subjects.end();
        EXPECT_EQ(in_val, std::string(split) == "val") << subject;
      }
    }
  EXPECT_EQ(shards, s.shards);
  EXPECT_EQ(frames, s.frames);
  // 120 frames at 60 Hz → 2 s → 50 frames at 25 Hz; 50 at 100 Hz → 0.49 s → 13 frames; × 2 mirrors.
  EXPECT_EQ(s.frames, 2 * (3 * 50 + 13));
}

TEST(TrainingData, SameSeedSameBytes) {
  const auto dir = test::scratch_dir();
  const fs::path motions = make_motions(dir);
  const BodyModel body = load_default_body();
  for (const char* out : {"a", "b"}) {
    SynthOptions o;
    o.motions_dir = motions.string();
    o.out_dir = (dir / out).string();
    o.seed = 42;
    synthesize_dataset(body, o);
  }
  for (const auto& e : fs::directory_iterator(dir / "a")) {
    std::ifstream x(e.path(), std::ios::binary), y(dir / "b" / e.path().filename(), std::ios::binary);
    const std::string a((std::istreambuf_iterator<char>(x)), {}), b((std::istreambuf_iterator<char>(y)), {});
    EXPECT_EQ(a, b) << e.path().filename();
  }
}

// --bodies proportions: each sequence on its own drawn body, recorded per sequence and in the manifest;
// the same seed gives the same bytes; orientations and pose targets are the fixed body's, accelerations
// not; --bodies shapes on a body without betas is refused before anything is written.
TEST(TrainingData, DrawnBodiesChangeOnlyTheAccelerationsAndRepeatPerSeed) {
  const auto dir = test::scratch_dir();
  const fs::path motions = make_motions(dir);
  const BodyModel body = load_default_body();
  auto run = [&](const char* out, BodyFamily family) {
    SynthOptions o;
    o.motions_dir = motions.string();
    o.out_dir = (dir / out).string();
    o.seed = 5;
    o.bodies = family;
    synthesize_dataset(body, o);
    return o;
  };
  run("fixed", BodyFamily::fixed);
  run("a", BodyFamily::proportions);
  run("b", BodyFamily::proportions);
  const nlohmann::json manifest = nlohmann::json::parse(read_text_file((dir / "a" / "manifest.json").string(), "m"));
  EXPECT_EQ(manifest["bodies"]["family"], "proportions");
  EXPECT_EQ(manifest["bodies"]["seed"], 5);
  for (const auto& e : fs::directory_iterator(dir / "a")) {
    if (e.path().extension() != ".npz") continue;
    std::ifstream x(e.path(), std::ios::binary), y(dir / "b" / e.path().filename(), std::ios::binary);
    const std::string a((std::istreambuf_iterator<char>(x)), {}), b((std::istreambuf_iterator<char>(y)), {});
    EXPECT_EQ(a, b) << e.path().filename();
    const NpzArchive drawn = read_npz(e.path().string()), fixed = read_npz((dir / "fixed" / e.path().filename()).string());
    EXPECT_EQ(drawn.at("ori").to_doubles(), fixed.at("ori").to_doubles());
    EXPECT_EQ(drawn.at("pose").to_doubles(), fixed.at("pose").to_doubles());
    const std::vector<double> da = drawn.at("acc").to_doubles(), fa = fixed.at("acc").to_doubles();
    double diff = 0, norm = 0;
    for (std::size_t i = 0; i < da.size(); ++i) diff += (da[i] - fa[i]) * (da[i] - fa[i]), norm += fa[i] * fa[i];
    EXPECT_GT(std::sqrt(diff / norm), 0.005) << "the drawn bodies' lever arms change the accelerations";
    EXPECT_LT(std::sqrt(diff / norm), 0.5);
    const auto meta_bytes = drawn.at("meta").to_int64();
    const std::string text(meta_bytes.begin(), meta_bytes.end());
    const nlohmann::json meta = nlohmann::json::parse(text);  // kept: a range-for over a temporary's member dangles
    for (const auto& q : meta["sequences"]) {
      const double stature = q["body"]["stature"].get<double>(), girth = q["body"]["girth"].get<double>();
      EXPECT_GE(stature, 0.9);
      EXPECT_LE(stature, 1.1);
      EXPECT_GE(girth, 0.88);
      EXPECT_LE(girth, 1.21);
    }
  }
  SynthOptions shapes;
  shapes.motions_dir = motions.string();
  shapes.out_dir = (dir / "shapes").string();
  shapes.bodies = BodyFamily::shapes;
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, shapes); }).find("has no shape blend shapes"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "shapes" / "manifest.json"));
}

TEST(TrainingData, MirrorAndHeadingAreRigidAndReversible) {
  const BodyModel body = load_default_body();
  const Motion m = walkish(10, 30, 0.3);
  const Motion back = mirror_motion(mirror_motion(m));
  for (int f = 0; f < 10; ++f)
    for (int j = 0; j < 24; ++j) EXPECT_TRUE(back.frames[f].rotations[j].isApprox(m.frames[f].rotations[j], 1e-12));
  // The mirrored left wrist moves like the original right wrist reflected in x (the body is near-symmetric).
  const Skinner sk(body);
  const Vertices v = sk.skin(m.frames[5]), vm = sk.skin(mirror_motion(m).frames[5]);
  const Vertices J = body.rest_joints();
  EXPECT_NEAR(v(body.sites.at("lw"), 0), -vm(body.sites.at("rw"), 0), 0.02);
  EXPECT_NEAR(v(body.sites.at("lw"), 1), vm(body.sites.at("rw"), 1), 0.02);
  // Heading: distances between sites are unchanged.
  const Vertices vr = sk.skin(rotate_heading(m, 1.1).frames[5]);
  EXPECT_NEAR((v.row(body.sites.at("lw")) - v.row(body.sites.at("rp"))).norm(),
              (vr.row(body.sites.at("lw")) - vr.row(body.sites.at("rp"))).norm(), 1e-9);
}

// Calibrated headings: every sequence (mirrors too) starts facing +Z within the calibration error,
// recorded per sequence and in the manifest; without error exactly +Z.
TEST(TrainingData, CalibratedHeadingsFaceForwardAtTheStartWithinTheError) {
  const auto dir = test::scratch_dir();
  const fs::path motions = dir / "motions" / "s";
  fs::create_directories(motions);
  for (int k = 0; k < 4; ++k)
    write_amass_motion(rotate_heading(walkish(40, 25, k), 0.7 + 1.3 * k),
                       (motions / ("c" + std::to_string(k) + ".npz")).string());
  const BodyModel body = load_default_body();
  for (double error : {0.0, 20.0}) {
    SynthOptions o;
    o.motions_dir = (dir / "motions").string();
    o.out_dir = (dir / ("out" + std::to_string(static_cast<int>(error)))).string();
    o.val_fraction = 0;
    o.heading_error_deg = error;
    synthesize_dataset(body, o);
    const nlohmann::json m = nlohmann::json::parse(std::ifstream(fs::path(o.out_dir) / "manifest.json"));
    EXPECT_EQ(m["heading"], "calibrated");
    EXPECT_EQ(m["heading_error_deg"].get<double>(), error);
    const NpzArchive a = read_npz((fs::path(o.out_dir) / m["train"]["shards"][0].get<std::string>()).string());
    const auto starts = a.at("starts").to_int64();
    const auto pose = a.at("pose").to_doubles();
    ASSERT_EQ(starts.size(), 9u);  // 4 clips and their mirrors
    double largest = 0;
    for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
      Motion first;
      Pose p;
      p.rotations.assign(24, Eigen::Matrix3d::Identity());
      const long f = starts[s];
      p.rotations[0] = axis_angle_to_matrix(Eigen::Vector3d(pose[f * 72], pose[f * 72 + 1], pose[f * 72 + 2]));
      first.frames.push_back(p);
      const double deg = std::abs(facing_angle(first) * 180 / M_PI);
      largest = std::max(largest, deg);
      EXPECT_LE(deg, error + 1e-6) << s;
    }
    if (error > 0) {
      EXPECT_GT(largest, 1.0);  // the error is drawn, not zero
    }
  }
  SynthOptions bad;
  bad.motions_dir = (dir / "motions").string();
  bad.out_dir = (dir / "bad").string();
  bad.heading_error_deg = -1;
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, bad); }).find("must be in [0, 180]"), std::string::npos);
}

// Recorded IMUs (fine-tuning on real devices): taken instead of synthesized, turned with their motion
// to the calibrated heading, never mirrored. Recorded IMUs that are the virtual ones of the recorded
// (unturned) motion must give the shards synthesis gives for the turned motion.
TEST(TrainingData, RecordedImusAreTurnedWithTheirMotionAndNotMirrored) {
  const auto dir = test::scratch_dir();
  const BodyModel body = load_default_body();
  fs::create_directories(dir / "motions" / "s1");
  fs::create_directories(dir / "imu" / "s1");
  for (int k = 0; k < 2; ++k) {
    const Motion m = rotate_heading(walkish(60, 25, k), 0.9 + 1.7 * k);
    const std::string name = "c" + std::to_string(k) + ".npz";
    write_amass_motion(m, (dir / "motions" / "s1" / name).string());
    write_imu_file(synthesize_imus(body, m, 25), (dir / "imu" / "s1" / name).string());
  }
  SynthOptions o;
  o.motions_dir = (dir / "motions").string();
  o.val_fraction = 0;
  o.heading_error_deg = 0;
  o.out_dir = (dir / "virtual").string();
  o.mirror = false;
  synthesize_dataset(body, o);
  o.out_dir = (dir / "recorded").string();
  o.imu_dir = (dir / "imu").string();
  o.mirror = true;  // ignored with recorded IMUs
  const SynthSummary s = synthesize_dataset(body, o);
  EXPECT_EQ(s.sequences, 2);
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(dir / "recorded" / "manifest.json"));
  EXPECT_EQ(m["imus"], "recorded");
  EXPECT_EQ(m["mirror"], false);
  const NpzArchive v = read_npz((dir / "virtual" / "train_0000.npz").string());
  const NpzArchive r = read_npz((dir / "recorded" / "train_0000.npz").string());
  for (const char* key : {"acc", "ori", "pose", "trans"}) {
    const auto a = v.at(key).to_doubles(), b = r.at(key).to_doubles();
    ASSERT_EQ(a.size(), b.size()) << key;
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    EXPECT_LT(worst, 1e-9) << key;
  }
  // Without the turn the recorded orientations would be off by the clips' headings.
  const auto ori = r.at("ori").to_doubles();
  const ImuSequence raw = read_imu_file((dir / "imu" / "s1" / "c0.npz").string());
  double off = 0;
  for (int c = 0; c < 9; ++c) off = std::max(off, std::abs(ori[c] - raw.orientation[0][0](c / 3, c % 3)));
  EXPECT_GT(off, 0.1);
  // A clip without its IMU file, and one of another length, are named.
  write_amass_motion(walkish(30, 25, 5), (dir / "motions" / "s1" / "c2.npz").string());
  o.out_dir = (dir / "bad").string();
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, o); }).find("c2.npz: no recorded IMUs for"),
            std::string::npos);
  write_imu_file(synthesize_imus(body, walkish(40, 25, 5), 25), (dir / "imu" / "s1" / "c2.npz").string());
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, o); }).find("c2.npz: 40 frames at 25 Hz, its motion 30"),
            std::string::npos);
  o.imu_dir = (dir / "nowhere").string();
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, o); }).find("nowhere: no such folder"), std::string::npos);
}

TEST(TrainingData, BadInputIsNamed) {
  const auto dir = test::scratch_dir();
  const BodyModel body = load_default_body();
  SynthOptions o;
  o.motions_dir = (dir / "none").string();
  o.out_dir = (dir / "out").string();
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, o); }).find("none: no such folder"), std::string::npos);
  fs::create_directories(dir / "empty");
  o.motions_dir = (dir / "empty").string();
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, o); }).find("no .npz motions found"), std::string::npos);
  fs::create_directories(dir / "m" / "s");
  std::ofstream(dir / "m" / "s" / "broken.npz") << "garbage";
  o.motions_dir = (dir / "m").string();
  EXPECT_NE(test::error_of([&] { synthesize_dataset(body, o); }).find("broken.npz"), std::string::npos);
  Motion one = walkish(1, 30, 0);
  fs::remove(dir / "m" / "s" / "broken.npz");
  write_amass_motion(one, (dir / "m" / "s" / "one.npz").string());
  // A clip too short for a second difference is skipped and listed, not fatal.
  write_amass_motion(walkish(40, 60, 1), (dir / "m" / "s" / "two.npz").string());
  const SynthSummary s = synthesize_dataset(body, o);
  EXPECT_EQ(s.clips, 1);
  ASSERT_EQ(s.skipped.size(), 1u);
  EXPECT_EQ(s.skipped[0], "s/one.npz");
  std::ifstream manifest(dir / "out" / "manifest.json");
  const std::string text((std::istreambuf_iterator<char>(manifest)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"skipped_short_clips\": [\n    \"s/one.npz\""), std::string::npos);
}

}  // namespace
}  // namespace imuposer
