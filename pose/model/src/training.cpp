#include "imuposer/model/training.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>

#include "data_parallel.h"
#include "imuposer/body/forward_kinematics.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/imu/placement.h"
#include "imuposer/imu/tempo.h"
#include "imuposer/scoring/root_motion.h"
#include "pose_network.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
constexpr int J = kSmplJointCount;

// One split's frames, all locations present, and its windows.
struct Split {
  std::vector<float> input;                      // frames × 60
  std::vector<float> sixd;                       // frames × 144
  std::vector<float> joints;                     // frames × 24 × 3, root-relative FK positions (metres)
  std::vector<float> root;                       // frames × 5 root-motion labels (root_motion.h; with_root only)
  std::vector<std::pair<long, long>> sequences;  // [first, end) frames of each sequence
  std::vector<std::pair<long, int>> windows;     // (first frame, length), tiled by training_windows
  long frames() const { return static_cast<long>(input.size() / kModelInputWidth); }
};

void load_split(const fs::path& dir, const nlohmann::json& names, const BodyModel& body, double acc_scale,
                bool with_root, Split& split) {
  const Vertices rest = body.rest_joints();
  GlobalPose g;
  for (const auto& name : names) {
    const std::string path = (dir / name.get<std::string>()).string();
    const NpzArchive a = read_npz(path);
    const std::vector<double> acc = npz_get(a, "acc", path).to_doubles(), ori = npz_get(a, "ori", path).to_doubles(),
                              pose = npz_get(a, "pose", path).to_doubles();
    const std::vector<std::int64_t> starts = npz_get(a, "starts", path).to_int64();
    const long n = static_cast<long>(pose.size() / 72);
    const std::vector<double> trans = with_root ? npz_get(a, "trans", path).to_doubles() : std::vector<double>{};
    if (with_root && static_cast<long>(trans.size()) != n * 3)
      throw InputError(path + ": trans does not have one row per pose frame");
    std::vector<Pose> world;  // with_root: the shard's poses with their translation
    if (static_cast<long>(acc.size()) != n * 15 || static_cast<long>(ori.size()) != n * 45 || starts.empty() ||
        starts.front() != 0 || starts.back() != n || !std::is_sorted(starts.begin(), starts.end()))
      throw InputError(path + ": acc/ori/pose/starts do not agree (not an `imuposer synth` shard?)");
    const long base = split.frames();
    for (long f = 0; f < n; ++f) {
      for (int k = 0; k < 15; ++k) split.input.push_back(static_cast<float>(acc[f * 15 + k] / acc_scale));
      for (int k = 0; k < 45; ++k) split.input.push_back(static_cast<float>(ori[f * 45 + k]));
      Pose p;
      p.rotations.resize(J);
      for (int j = 0; j < J; ++j)
        p.rotations[j] = axis_angle_to_matrix(
            Eigen::Vector3d(pose[f * 72 + 3 * j], pose[f * 72 + 3 * j + 1], pose[f * 72 + 3 * j + 2]));
      for (int j = 0; j < J; ++j) {
        const auto s = matrix_to_6d(p.rotations[j]);
        for (int k = 0; k < 6; ++k) split.sixd.push_back(static_cast<float>(s[k]));
      }
      forward_kinematics(body.parents, rest, p, g);
      for (int j = 0; j < J; ++j)
        for (int c = 0; c < 3; ++c) split.joints.push_back(static_cast<float>(g.joints(j, c) - g.joints(0, c)));
      if (with_root) {
        p.translation = Eigen::Vector3d(trans[f * 3], trans[f * 3 + 1], trans[f * 3 + 2]);
        world.push_back(std::move(p));
      }
    }
    for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
      split.sequences.emplace_back(base + starts[s], base + starts[s + 1]);
      if (!with_root) continue;
      const std::vector<Pose> seq(world.begin() + starts[s], world.begin() + starts[s + 1]);
      const ModelMatrix labels = root_motion_labels(body, seq, kModelFps);
      split.root.insert(split.root.end(), labels.data(), labels.data() + labels.size());
    }
  }
  split.windows = training_windows(split.sequences, nullptr);
}

// 6D (… × 6) → rotation matrices (… × 3 × 3), columns from Gram–Schmidt (rotation.h's convention).
torch::Tensor sixd_to_rotation(const torch::Tensor& x) {
  const torch::Tensor a = x.narrow(-1, 0, 3), b = x.narrow(-1, 3, 3);
  const torch::Tensor c0 =
      torch::nn::functional::normalize(a, torch::nn::functional::NormalizeFuncOptions().dim(-1).eps(1e-8));
  const torch::Tensor c1 = torch::nn::functional::normalize(
      b - (c0 * b).sum(-1, true) * c0, torch::nn::functional::NormalizeFuncOptions().dim(-1).eps(1e-8));
  const torch::Tensor c2 = torch::cross(c0, c1, -1);
  return torch::stack({c0, c1, c2}, -1);
}

// Forward kinematics of local rotations (… × 24 × 3 × 3) on rest offsets: root-relative joint
// positions (… × 24 × 3) and the global rotations of the device sites' bones (… × 5 × 3 × 3, in the
// location order lw rw lp rp h: kSiteOrientationJoints).
struct TorchPose {
  torch::Tensor joints, site_rotations;
};
TorchPose forward_kinematics_torch(const torch::Tensor& local, const torch::Tensor& offsets /*24 × 3*/) {
  std::vector<torch::Tensor> global(J), pos(J);
  global[0] = local.select(-3, 0);
  pos[0] = torch::zeros_like(offsets[0]).expand_as(global[0].select(-1, 0));
  for (int j = 1; j < J; ++j) {
    const int p = kSmplParents[j];
    global[j] = torch::matmul(global[p], local.select(-3, j));
    pos[j] = pos[p] + torch::matmul(global[p], offsets[j].unsqueeze(-1)).squeeze(-1);
  }
  std::vector<torch::Tensor> sites;
  for (int l = 0; l < kLocationCount; ++l) sites.push_back(global[kSiteOrientationJoints[l]]);
  return {torch::stack(pos, -2), torch::stack(sites, -3)};
}

// Pose targets of a window played at another tempo: each joint's rotation slerped between the two source
// frames `at` names (through its 6D form), root-relative joint positions interpolated linearly.
void tempo_targets(const Split& s, long start, const std::vector<TempoSample>& at, std::vector<float>& sixd,
                   std::vector<float>& joints) {
  for (std::size_t i = 0; i < at.size(); ++i) {
    const long a = start + at[i].frame, b = at[i].u > 0 ? a + 1 : a;
    const double u = at[i].u;
    for (int j = 0; j < J; ++j) {
      Eigen::Matrix<double, 6, 1> x, y;
      for (int c = 0; c < 6; ++c) {
        x[c] = s.sixd[static_cast<std::size_t>(a * kModelOutputWidth + 6 * j + c)];
        y[c] = s.sixd[static_cast<std::size_t>(b * kModelOutputWidth + 6 * j + c)];
      }
      const Eigen::Matrix<double, 6, 1> r =
          u > 0 ? matrix_to_6d(slerp(sixd_to_matrix(x), sixd_to_matrix(y), u)) : x;
      for (int c = 0; c < 6; ++c) sixd[i * kModelOutputWidth + 6 * static_cast<std::size_t>(j) + c] = static_cast<float>(r[c]);
      for (int c = 0; c < 3; ++c) {
        const std::size_t o = static_cast<std::size_t>(j) * 3 + static_cast<std::size_t>(c);
        joints[i * J * 3 + o] = static_cast<float>((1 - u) * s.joints[static_cast<std::size_t>(a) * J * 3 + o] +
                                                   u * s.joints[static_cast<std::size_t>(b) * J * 3 + o]);
      }
    }
  }
}

struct Batch {
  torch::Tensor x, sixd, joints, mask;
  torch::Tensor devices;  // windows × 5: 1 where the window's combination has a device at the location
  torch::Tensor root;     // windows × frames × 5 root-motion labels (when the split has them), else undefined
};

// Windows [first, first + count) of `b` (views).
Batch slice_batch(const Batch& b, long first, long count) {
  return {b.x.narrow(0, first, count),       b.sixd.narrow(0, first, count),
          b.joints.narrow(0, first, count),  b.mask.narrow(0, first, count),
          b.devices.narrow(0, first, count), b.root.defined() ? b.root.narrow(0, first, count) : torch::Tensor()};
}

// Root-motion labels of a window played at another tempo: contacts from the nearer source frame, the velocity
// interpolated and scaled by the tempo (the body covers the same ground in 1/tempo of the time).
void tempo_root(const Split& s, long start, const std::vector<TempoSample>& at, double tempo,
                std::vector<float>& root) {
  for (std::size_t i = 0; i < at.size(); ++i) {
    const long a = start + at[i].frame, b = at[i].u > 0 ? a + 1 : a;
    const double u = at[i].u;
    const long near = u < 0.5 ? a : b;
    for (int c = 0; c < 2; ++c)
      root[i * kRootOutputWidth + c] = s.root[static_cast<std::size_t>(near * kRootOutputWidth + c)];
    for (int c = 2; c < kRootOutputWidth; ++c)
      root[i * kRootOutputWidth + c] =
          static_cast<float>(tempo * ((1 - u) * s.root[static_cast<std::size_t>(a * kRootOutputWidth + c)] +
                                      u * s.root[static_cast<std::size_t>(b * kRootOutputWidth + c)]));
  }
}

// What make_batch does to each window use's IMUs, in this order (issue 32 added the first two): tempo, a
// factor drawn in [tempo_low, tempo_high] (training only: validation keeps the recorded tempo); placement,
// the devices where draw_placement puts them; noise. Validation draws placement and noise from a fixed
// per-window seed. All off, a window is the shard's rows as they are.
struct WindowAugmentation {
  const NoiseModel* noise = nullptr;
  const PlacementModel* placement = nullptr;
  double tempo_low = 1, tempo_high = 1;
};

// Pads `imu` to `frames` by holding its last frame: zero acceleration, the same orientations (a body that
// stands still; make_batch's padding).
void hold_last_frame(ImuSequence& imu, int frames) {
  while (imu.frame_count() < frames) {
    imu.acceleration.push_back(imu.acceleration.back());
    for (Eigen::Vector3d& a : imu.acceleration.back()) a.setZero();
    imu.orientation.push_back(imu.orientation.back());
  }
}

// The end of the sequence holding `frame`.
long sequence_end(const Split& s, long frame) {
  const auto it = std::upper_bound(s.sequences.begin(), s.sequences.end(), frame,
                                   [](long f, const std::pair<long, long>& q) { return f < q.second; });
  return it == s.sequences.end() ? s.frames() : it->second;
}

// Windows of kModelWindowFrames frames; a shorter one (a sequence shorter than a window) is padded by
// holding its last frame — zero acceleration, the same orientations and pose, as a body that stands
// still — and its padding is left out of the loss. (Equal lengths avoid packed sequences, which cost
// libtorch's CPU LSTM some 40× here.)
// `rng` draws the combinations and the augmentations; without it (validation) window w gets combination
// w mod 24, no tempo, and placement and noise from seeds of its own.
// `combo_of` (parallel to `order`), when given, names each use's combination instead of drawing it.
Batch make_batch(const Split& s, const std::vector<std::size_t>& order, std::size_t first, std::size_t count,
                 const std::vector<LocationSet>& combos, std::mt19937_64* rng, const WindowAugmentation& aug,
                 double acc_scale, unsigned long long seed, const std::vector<int>* combo_of = nullptr) {
  const NoiseModel* noise = aug.noise;
  const int width = kModelWindowFrames;
  const auto n = static_cast<long>(count);
  Batch b;
  b.x = torch::zeros({n, width, kModelInputWidth});
  b.sixd = torch::zeros({n, width, kModelOutputWidth});
  b.joints = torch::zeros({n, width, J, 3});
  b.mask = torch::zeros({n, width});
  b.devices = torch::zeros({n, kLocationCount});
  const bool with_root = !s.root.empty();
  if (with_root) b.root = torch::zeros({n, width, kRootOutputWidth});
  for (long k = 0; k < n; ++k) {
    const std::size_t w = order[first + static_cast<std::size_t>(k)];
    const auto [start, window_len] = s.windows[w];
    int len = window_len;
    const LocationSet combo = combo_of
                                  ? combos[static_cast<std::size_t>((*combo_of)[first + static_cast<std::size_t>(k)])]
                              : rng ? combos[std::uniform_int_distribution<std::size_t>(0, combos.size() - 1)(*rng)]
                                    : combos[w % combos.size()];
    const double tempo = rng ? draw_tempo(aug.tempo_low, aug.tempo_high, *rng) : 1.0;
    std::vector<TempoSample> at;  // with a tempo ≠ 1: where each frame of the window reads the sequence
    if (tempo != 1.0) {
      at = tempo_samples(sequence_end(s, start) - start, width, tempo);
      len = static_cast<int>(at.size());
    }
    const long src_len = tempo != 1.0 ? at.back().frame + (at.back().u > 0 ? 2 : 1) : len;
    const Eigen::Map<const ModelMatrix> rows(s.input.data() + start * kModelInputWidth, src_len, kModelInputWidth);
    ModelMatrix in(width, kModelInputWidth);
    if (!noise && !aug.placement && tempo == 1.0) {
      in.topRows(len) = rows;
      for (int r = len; r < width; ++r) {
        in.row(r) = in.row(len - 1);
        in.row(r).head(15).setZero();
      }
      mask_model_input(in, combo);
    } else {  // through the IMUs once: tempo, placement, padding, noise, then the combination's input
      std::mt19937_64 fixed(seed * 7919ULL + w), fixed_placement(seed * 7919ULL + w + 0x9e3779b97f4a7c15ULL);
      ImuSequence imu = imu_from_model_input(rows, acc_scale);
      if (tempo != 1.0) imu = change_tempo(imu, tempo, width);
      if (aug.placement) apply_placement(imu, draw_placement(*aug.placement, rng ? *rng : fixed_placement));
      hold_last_frame(imu, width);
      if (noise) {
        std::mt19937_64& r = rng ? *rng : fixed;
        apply_device_noise(imu, draw_arrangement(combo, r), *noise, r);
      }
      in = model_input(imu, combo, acc_scale);
    }
    b.x[k].copy_(torch::from_blob(in.data(), {width, kModelInputWidth}, torch::kFloat32));
    if (tempo != 1.0) {
      std::vector<float> sixd(static_cast<std::size_t>(len) * kModelOutputWidth), joints(static_cast<std::size_t>(len) * J * 3);
      tempo_targets(s, start, at, sixd, joints);
      b.sixd[k].narrow(0, 0, len).copy_(torch::from_blob(sixd.data(), {len, kModelOutputWidth}, torch::kFloat32));
      b.joints[k].narrow(0, 0, len).copy_(torch::from_blob(joints.data(), {len, J, 3}, torch::kFloat32));
    } else {
      b.sixd[k].narrow(0, 0, len).copy_(torch::from_blob(
          const_cast<float*>(s.sixd.data() + start * kModelOutputWidth), {len, kModelOutputWidth}, torch::kFloat32));
      b.joints[k].narrow(0, 0, len).copy_(
          torch::from_blob(const_cast<float*>(s.joints.data() + start * J * 3), {len, J, 3}, torch::kFloat32));
    }
    if (with_root) {
      if (tempo != 1.0) {
        std::vector<float> root(static_cast<std::size_t>(len) * kRootOutputWidth);
        tempo_root(s, start, at, tempo, root);
        b.root[k].narrow(0, 0, len).copy_(torch::from_blob(root.data(), {len, kRootOutputWidth}, torch::kFloat32));
      } else {
        b.root[k].narrow(0, 0, len).copy_(torch::from_blob(const_cast<float*>(s.root.data() + start * kRootOutputWidth),
                                                           {len, kRootOutputWidth}, torch::kFloat32));
      }
      // Padding stands still (masked out of the loss): contacts held, no velocity.
      if (len < width)
        b.root[k]
            .narrow(0, len, width - len)
            .narrow(1, 0, 2)
            .copy_(b.root[k][len - 1].narrow(0, 0, 2).unsqueeze(0).expand({width - len, 2}));
    }
    if (len < width) {
      b.sixd[k]
          .narrow(0, len, width - len)
          .copy_(b.sixd[k][len - 1].unsqueeze(0).expand({width - len, kModelOutputWidth}));
      b.joints[k].narrow(0, len, width - len).copy_(b.joints[k][len - 1].unsqueeze(0).expand({width - len, J, 3}));
    }
    b.mask[k].narrow(0, 0, len).fill_(1.0);
    for (int l = 0; l < kLocationCount; ++l) b.devices[k][l] = combo.has(static_cast<Location>(l)) ? 1.0 : 0.0;
  }
  return b;
}

// Mean over real frames of the 6D MSE plus `joint_weight` × the joint-position MSE, plus
// `device_bone_weight` × the MSE of the global rotation matrices of the bones carrying a device (over
// the devices present).
// `whole` (data-parallel parts): the batch this part was cut from, whose frames and device frames normalize
// each term (so the parts' losses sum to the whole batch's); null: this batch's own.
torch::Tensor batch_loss(PoseNetwork& net, const Batch& b, const torch::Tensor& offsets, double joint_weight,
                         double device_bone_weight, const Batch* whole = nullptr) {
  const torch::Tensor y = net->forward(b.x);
  const torch::Tensor frames = (whole ? whole->mask : b.mask).sum();
  const torch::Tensor m = b.mask.unsqueeze(-1);
  const torch::Tensor rot_loss = ((y - b.sixd).pow(2) * m).sum() / (frames * kModelOutputWidth);
  const auto sizes = y.sizes();
  const TorchPose pred = forward_kinematics_torch(sixd_to_rotation(y.view({sizes[0], sizes[1], J, 6})), offsets);
  const torch::Tensor joint_loss = ((pred.joints - b.joints).pow(2) * m.unsqueeze(-1)).sum() / (frames * J * 3);
  if (device_bone_weight == 0) return rot_loss + joint_weight * joint_loss;
  torch::Tensor truth_sites;
  {
    torch::NoGradGuard no_grad;
    truth_sites =
        forward_kinematics_torch(sixd_to_rotation(b.sixd.view({sizes[0], sizes[1], J, 6})), offsets).site_rotations;
  }
  const torch::Tensor present = b.mask.unsqueeze(-1) * b.devices.unsqueeze(1);  // windows × frames × 5
  const torch::Tensor site_sq = (pred.site_rotations - truth_sites).pow(2).sum({-1, -2});
  const torch::Tensor all_present =
      whole ? whole->mask.unsqueeze(-1) * whole->devices.unsqueeze(1) : present;  // the normalizer's
  const torch::Tensor site_loss = (site_sq * present).sum() / (all_present.sum().clamp_min(1) * 9);
  return rot_loss + joint_weight * joint_loss + device_bone_weight * site_loss;
}

// The root-motion loss (training.h): the contacts' binary cross-entropy on the logits plus, for blocks of 1, 5
// and 25 frames, the MSE (m²/s²) of the block-mean velocity (its drift over 0.2 s and 1 s, not only each
// frame's), over real frames (blocks wholly real). `whole`: as batch_loss.
torch::Tensor root_loss(PoseNetwork& net, const Batch& b, const Batch* whole = nullptr) {
  const torch::Tensor y = net->forward(b.x);
  const torch::Tensor m = b.mask.unsqueeze(-1);
  const torch::Tensor mask_all = whole ? whole->mask : b.mask;
  const torch::Tensor frames = mask_all.sum();
  const torch::Tensor bce =
      torch::binary_cross_entropy_with_logits(y.narrow(-1, 0, 2), b.root.narrow(-1, 0, 2), {}, {}, at::Reduction::None);
  torch::Tensor loss = (bce * m).sum() / (frames * 2);
  const torch::Tensor dv = (y.narrow(-1, 2, 3) - b.root.narrow(-1, 2, 3)).transpose(1, 2);  // windows × 3 × frames
  for (int block : {1, 5, 25}) {
    const torch::Tensor mean_dv = torch::avg_pool1d(dv * b.mask.unsqueeze(1), {block}, {block});
    const torch::Tensor real = (torch::avg_pool1d(b.mask.unsqueeze(1), {block}, {block}) > 0.999).to(torch::kFloat32);
    const torch::Tensor real_all =
        whole ? (torch::avg_pool1d(mask_all.unsqueeze(1), {block}, {block}) > 0.999).to(torch::kFloat32) : real;
    loss = loss + (mean_dv.pow(2) * real).sum() / (real_all.sum().clamp_min(1) * 3);
  }
  return loss;
}

// A weight as the digest writes it: std::to_string's 6 decimals (what checkpoints written so far hold)
// when that is exact, else every digit, so that two weights never share a digest.
std::string digest_number(double w) {
  const std::string six = std::to_string(w);
  if (std::stod(six) == w) return six;
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", w);
  return b;
}

std::string options_digest(const TrainOptions& o) {
  std::ostringstream s;
  s << o.architecture.hidden << "/" << o.architecture.layers << "/" << o.architecture.dropout << "/" << o.batch_size
    << "/" << o.learning_rate << "/" << o.seed << "/" << (o.noise ? "noise/" : "")
    << (o.lr_schedule != LearningRateSchedule::constant  // its length sets every epoch's rate
            ? std::string(schedule_name(o.lr_schedule)) + std::to_string(o.max_epochs) + "/"
            : "")
    << (o.random_offsets ? "offsets/" : "")
    << (o.device_bone_weight != 0 ? "bones" + digest_number(o.device_bone_weight) + "/" : "")
    << (o.joint_position_weight != 1 ? "joints" + digest_number(o.joint_position_weight) + "/" : "")
    << (o.combinations_per_window != 1 ? "combos" + std::to_string(o.combinations_per_window) + "/" : "")
    << (o.placement ? "placement" + o.placement_model.json() + "/" : "")
    << (o.tempo_low != 1 || o.tempo_high != 1
            ? "tempo" + digest_number(o.tempo_low) + "-" + digest_number(o.tempo_high) + "/"
            : "")
    << (o.finetune.empty() ? "" : "finetune " + fs::absolute(o.finetune).lexically_normal().string() + "/")
    << (o.world_size > 1 ? "ranks" + std::to_string(o.world_size) + "/" : "")
    << (o.translation ? "translation" + std::to_string(o.translation_architecture.hidden) + "x" +
                            std::to_string(o.translation_architecture.layers) + "/"
                      : "")
    << fs::absolute(o.shards_dir).lexically_normal().string();
  return s.str();
}

// train_pose_model's state and its steps (see training.h).
class Trainer {
 public:
  Trainer(const BodyModel& body, const TrainOptions& o, const std::function<void(const TrainProgress&)>& progress)
      : body_(body),
        o_(o),
        progress_(progress),
        threads_(set_threads(o.threads)),
        model_(o.finetune.empty() ? PoseModel(o.architecture, o.seed) : PoseModel::load(o.finetune)),
        rng_(o.seed) {
    if (o.translation && !model_.has_translation()) model_.add_translation(o.translation_architecture, o.seed);
  }

  TrainSummary run() {
    check_options();
    if (o_.world_size > 1)  // the group first: a wrong master fails before minutes of loading
      group_ = std::make_unique<DataParallel>(o_.rank, o_.world_size, o_.master, o_.rendezvous_timeout_s,
                                              o_.collective_timeout_s);
    load_data();
    optimizer_ = std::make_unique<torch::optim::Adam>(net()->parameters(), torch::optim::AdamOptions(o_.learning_rate));
    remove_temporaries_of(ckpt().string());  // half-written checkpoints of killed runs
    if (o_.resume) resume();
    if (group_) broadcast_parameters();  // every replica starts from rank 0's weights
    const auto t0 = std::chrono::steady_clock::now();
    elapsed_ = [t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    summary_.epochs = start_epoch_;
    for (int epoch = start_epoch_; epoch < o_.max_epochs; ++epoch) {
      TrainProgress p = train_epoch(epoch);
      if (!std::isfinite(p.train_loss))  // nothing to keep, and nothing later can recover from it
        throw InputError("training diverged in epoch " + std::to_string(p.epoch) +
                         ": the loss is not a number (do the shards hold values too large for float32? check the "
                         "IMUs they were made from); nothing was written to " +
                         o_.out);
      p.val_loss = validation_loss(p.train_loss);
      summary_.epochs = epoch + 1;
      keep_if_best(p);
      p.best_val_loss = summary_.best_val_loss;
      p.epoch_done = true;
      if (progress_ && o_.rank == 0) progress_(p);
      if (o_.rank == 0) write_checkpoint(epoch + 1);
      if (stale_ >= o_.patience) {
        summary_.early_stopped = true;
        break;
      }
      // The whole run's time: a resumed run counts what its checkpoint records (a stage bounded to
      // 2.5 h stays so when interrupted and resumed).
      bool out_of_time = o_.max_seconds > 0 && elapsed_() + resumed_seconds_ > o_.max_seconds;
      if (group_) {  // rank 0's clock decides for the group
        torch::Tensor t = torch::tensor({o_.rank == 0 && out_of_time ? 1.0f : 0.0f});
        group_->sum(t);
        out_of_time = t.item<float>() > 0;
      }
      if (out_of_time) break;
    }
    return summary_;
  }

 private:
  // libtorch's thread count, set before the network is built (its initialization may already use threads).
  static int set_threads(int threads) {
    torch::set_num_threads(std::max(1, threads));
    return std::max(1, threads);
  }
  // The network trained: the pose network, or with `translation` the root-motion network.
  PoseNetwork& net() { return o_.translation ? model_.impl().translation : model_.impl().network; }
  torch::Tensor loss(const Batch& b, const Batch* whole = nullptr) {
    if (o_.translation) return root_loss(net(), b, whole);
    return batch_loss(net(), b, offsets_, o_.joint_position_weight, o_.device_bone_weight, whole);
  }

  // Rank 0's parameters on every rank (a sum in which the others contribute zeros).
  void broadcast_parameters() {
    torch::NoGradGuard no_grad;
    std::vector<torch::Tensor> pieces;
    std::vector<torch::Tensor> params = net()->parameters();
    for (const torch::Tensor& q : params) pieces.push_back(q.detach().reshape({-1}));
    torch::Tensor flat = torch::cat(pieces);
    if (o_.rank != 0) flat.zero_();
    group_->sum(flat);
    long at = 0;
    for (torch::Tensor& q : params) {
      q.copy_(flat.narrow(0, at, q.numel()).view_as(q));
      at += q.numel();
    }
  }

  // Every parameter's gradient and `part_loss` summed over the ranks in one collective; returns the summed
  // loss (the whole batch's). A parameter without a gradient (a rank with no windows) counts as zeros.
  double sum_gradients(const torch::Tensor& part_loss) {
    std::vector<torch::Tensor> pieces;
    std::vector<torch::Tensor> params = net()->parameters();
    for (torch::Tensor& q : params) {
      if (!q.grad().defined()) q.mutable_grad() = torch::zeros_like(q);
      pieces.push_back(q.grad().reshape({-1}));
    }
    pieces.push_back(part_loss.to(torch::kFloat32).reshape({-1}));
    torch::Tensor flat = torch::cat(pieces);
    group_->sum(flat);
    long at = 0;
    for (torch::Tensor& q : params) {
      const long n = q.numel();
      q.mutable_grad().copy_(flat.narrow(0, at, n).view_as(q));
      at += n;
    }
    return flat[at].item<double>();
  }
  fs::path ckpt() const { return o_.out + ".ckpt"; }

  void check_options() const {
    if (o_.out.empty()) throw OptionError("out", "\x1f: a model file name is needed");
    if (o_.batch_size < 1) throw OptionError("batch_size", "\x1f must be positive");
    if (o_.max_epochs < 1) throw OptionError("max_epochs", "\x1f must be positive");
    if (!(o_.learning_rate > 0 && o_.learning_rate < 1e3))
      throw OptionError("lr", "\x1f must be a positive learning rate (e.g. 1e-3)");
    if (body_.joint_count() != J) throw InputError("training needs a 24-joint SMPL-layout body");
    if (!(o_.device_bone_weight >= 0 && o_.device_bone_weight < 1e6))
      throw OptionError("device_bone_weight", "\x1f must be a weight in [0, 1e6)");
    if (!(o_.joint_position_weight >= 0 && o_.joint_position_weight < 1e6))
      throw OptionError("joint_position_weight", "\x1f must be a weight in [0, 1e6)");
    if (o_.combinations_per_window < 1 || o_.combinations_per_window > 24)
      throw OptionError("combinations_per_window", "\x1f must be 1–24");
    if (!valid_tempo_range(o_.tempo_low, o_.tempo_high))
      throw OptionError("tempo", "\x1f must be LOW,HIGH with 0 < LOW ≤ 1 ≤ HIGH ≤ 4 (e.g. 0.8,1.25)");
    if (o_.world_size < 1) throw OptionError("world_size", "\x1f must be positive");
    if (o_.rank < 0 || o_.rank >= o_.world_size)
      throw OptionError("rank", "\x1f " + std::to_string(o_.rank) + ": a rank of " + std::to_string(o_.world_size) +
                                    " processes is 0 … " + std::to_string(o_.world_size - 1));
    if (o_.world_size > 1 && o_.master.empty()) throw OptionError("master", "\x1f HOST:PORT is needed with several ranks");
    if (o_.translation && o_.finetune.empty())
      throw OptionError("translation",
                        "\x1f trains the root motion of a pose model: name it with --finetune MODEL.npz");
  }

  // The manifest's train and val shards, the body's bone offsets, the combinations and noise.
  void load_data() {
    const fs::path dir(o_.shards_dir);
    const fs::path manifest_path = dir / "manifest.json";
    if (!fs::is_regular_file(manifest_path))
      throw InputError(o_.shards_dir + ": no manifest.json (run `imuposer synth` first)");
    nlohmann::json manifest;
    try {
      manifest = nlohmann::json::parse(read_text_file(manifest_path.string(), "synth manifest"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(manifest_path.string() + ": not valid JSON (" + std::string(e.what()) + ")");
    }
    acc_scale_ = model_.acc_scale();
    if (model_.is_torchscript())
      throw OptionError("finetune", "\x1f: a TorchScript module cannot be fine-tuned here (use its .npz)");
    // Calibrated shards make a model that expects calibrated input (motion_estimator.h); random or
    // as-recorded headings one that takes motions as they are.
    const std::string heading = manifest.value(
        "heading",
        heading_mode_name(manifest.value("random_heading", true) ? HeadingMode::random : HeadingMode::as_recorded));
    try {
      shard_heading_ = parse_heading_mode(heading);
    } catch (const OptionError&) {
      throw InputError(manifest_path.string() + ": unknown heading '" + heading + "'");
    }
    heading_ = {{"heading", heading}, {"heading_error_deg", manifest.value("heading_error_deg", 0.0)}};
    try {
      load_split(dir, manifest.at("train").at("shards"), body_, acc_scale_, o_.translation, train_);
      load_split(dir, manifest.at("val").at("shards"), body_, acc_scale_, o_.translation, val_);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(manifest_path.string() + ": expected train.shards and val.shards (" + std::string(e.what()) +
                       ")");
    }
    if (train_.windows.empty()) throw InputError(o_.shards_dir + ": no training frames");
    const Vertices rest = body_.rest_joints();
    offsets_ = torch::zeros({J, 3});
    for (int j = 1; j < J; ++j)
      for (int c = 0; c < 3; ++c) offsets_[j][c] = static_cast<float>(rest(j, c) - rest(kSmplParents[j], c));
    combos_ = supported_combinations();
    augmentation_.noise = o_.noise ? &o_.noise_model : nullptr;
    augmentation_.placement = o_.placement ? &o_.placement_model : nullptr;
    augmentation_.tempo_low = o_.tempo_low;
    augmentation_.tempo_high = o_.tempo_high;
    summary_.train_windows = static_cast<long>(train_.windows.size());
    summary_.val_windows = static_cast<long>(val_.windows.size());
    summary_.best_val_loss = HUGE_VAL;
  }

  void resume() {
    std::error_code swap_error;  // several ranks may repair it at once: one rename wins, the others find it done
    if (!fs::is_directory(ckpt()) && fs::is_directory(o_.out + ".ckpt.old"))
      fs::rename(o_.out + ".ckpt.old", ckpt(), swap_error);  // killed mid-swap
    if (!fs::is_directory(ckpt())) throw InputError(ckpt().string() + ": no checkpoint to resume from");
    nlohmann::json state;
    try {
      state = nlohmann::json::parse(read_text_file((ckpt() / "state.json").string(), "checkpoint state"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError((ckpt() / "state.json").string() + ": unreadable (" + std::string(e.what()) + ")");
    }
    if (state.value("options", "") != options_digest(o_))
      throw InputError(
          ckpt().string() + ": was written with other options (" + state.value("options", "") +
          "); resume with the same ones (a checkpoint from before random window offsets needs --fixed-windows)");
    torch::load(net(), (ckpt() / "network.pt").string());
    torch::load(*optimizer_, (ckpt() / "optimizer.pt").string());
    std::istringstream(state.at("rng").get<std::string>()) >> rng_;
    start_epoch_ = state.at("epoch").get<int>();
    summary_.best_epoch = state.at("best_epoch").get<int>();
    summary_.best_val_loss = state.at("best_val_loss").get<double>();
    stale_ = state.at("stale").get<int>();
    resumed_seconds_ = state.value("seconds", 0.0);
  }

  // One pass over the training windows (tiled from a random offset per sequence when random_offsets),
  // shuffled, in batches with freshly drawn combinations (and noise).
  TrainProgress train_epoch(int epoch) {
    // Dropout: the same on resume; each rank its own masks (rank 0's are one rank's).
    torch::manual_seed(o_.seed * 1000003ULL + static_cast<unsigned long long>(epoch) +
                       static_cast<unsigned long long>(o_.rank) * 7919ULL);
    if (o_.random_offsets) train_.windows = training_windows(train_.sequences, &rng_);
    const double lr = scheduled_learning_rate(o_, epoch);
    for (auto& group : optimizer_->param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    std::vector<std::size_t> order(train_.windows.size());
    std::vector<int> combo_of;  // with several combinations per window: each use's
    if (o_.combinations_per_window <= 1) {
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::shuffle(order.begin(), order.end(), rng_);
    } else {
      order.clear();
      for (const auto& [w, c] :
           epoch_uses(train_.windows.size(), o_.combinations_per_window, static_cast<int>(combos_.size()), rng_)) {
        order.push_back(w);
        combo_of.push_back(c);
      }
    }
    net()->train();
    TrainProgress p;
    p.epoch = epoch + 1;
    const std::size_t global = static_cast<std::size_t>(o_.batch_size) * static_cast<std::size_t>(o_.world_size);
    p.batches = static_cast<int>((order.size() + global - 1) / global);
    p.best_val_loss = summary_.best_val_loss;
    double loss_sum = 0;
    long windows_done = 0;
    const double epoch_start = elapsed_();
    for (std::size_t first = 0; first < order.size(); first += global) {
      const std::size_t count = std::min<std::size_t>(global, order.size() - first);
      // Every rank makes the whole batch (the same draws), then trains on its part of it.
      const Batch b = make_batch(train_, order, first, count, combos_, &rng_, augmentation_, acc_scale_, o_.seed,
                                 combo_of.empty() ? nullptr : &combo_of);
      optimizer_->zero_grad();
      double loss_value = 0;
      if (!group_) {
        const torch::Tensor l = loss(b);
        l.backward();
        loss_value = l.item<double>();
      } else {
        const long mine_first = std::min<long>(static_cast<long>(count), static_cast<long>(o_.rank) * o_.batch_size);
        const long mine = std::min<long>(static_cast<long>(count) - mine_first, o_.batch_size);
        torch::Tensor part_loss = torch::zeros({1});
        if (mine > 0) {
          const torch::Tensor l = loss(slice_batch(b, mine_first, mine), &b);
          l.backward();
          part_loss = l.detach().reshape({1});
        }
        loss_value = sum_gradients(part_loss);
      }
      optimizer_->step();
      loss_sum += loss_value * static_cast<double>(count);
      windows_done += static_cast<long>(count);
      p.batch = static_cast<int>(first / global) + 1;
      p.train_loss = loss_sum / static_cast<double>(windows_done);
      p.windows_per_second = static_cast<double>(windows_done) / std::max(1e-9, elapsed_() - epoch_start);
      if (progress_ && o_.rank == 0) progress_(p);
    }
    return p;
  }

  // Loss over the validation windows, each with a fixed combination (cycling through the 24); the
  // training loss when there is no validation split.
  double validation_loss(double train_loss) {
    net()->eval();
    double val_sum = 0;
    long val_frames = 0;
    torch::NoGradGuard no_grad;
    std::vector<std::size_t> order(val_.windows.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    long batch_index = 0;
    for (std::size_t first = 0; first < order.size(); first += 256, ++batch_index) {
      if (batch_index % o_.world_size != o_.rank) continue;  // the ranks share the batches, then sum
      const std::size_t count = std::min<std::size_t>(256, order.size() - first);
      const Batch b = make_batch(val_, order, first, count, combos_, nullptr, augmentation_, acc_scale_, o_.seed);
      const double frames = b.mask.sum().item<double>();
      val_sum += loss(b).item<double>() * frames;
      val_frames += static_cast<long>(frames);
    }
    if (group_) {
      torch::Tensor t = torch::tensor({val_sum, static_cast<double>(val_frames)}, torch::kFloat64);
      group_->sum(t);
      val_sum = t[0].item<double>();
      val_frames = static_cast<long>(t[1].item<double>());
    }
    return val_frames > 0 ? val_sum / static_cast<double>(val_frames) : train_loss;
  }

  // Writes the model to OUT when its validation loss is the best so far.
  void keep_if_best(const TrainProgress& p) {
    if (!(p.val_loss < summary_.best_val_loss)) {
      ++stale_;
      return;
    }
    summary_.best_val_loss = p.val_loss;
    summary_.best_epoch = p.epoch;
    stale_ = 0;
    if (o_.translation) return keep_root_motion(p);
    nlohmann::ordered_json meta = nlohmann::ordered_json::parse(o_.metadata_json);
    const nlohmann::ordered_json record = training_record(p);
    for (const auto& [k, v] : record.items()) meta["training"][k] = v;
    if (!o_.finetune.empty()) {
      const auto base = nlohmann::ordered_json::parse(model_metadata_at_start_);
      meta["training"]["finetuned_from"] = {{"file", fs::path(o_.finetune).filename().string()},
                                            {"training", base.value("training", nlohmann::ordered_json::object())}};
    }
    meta["input_heading"] = heading_mode_name(shard_heading_ == HeadingMode::calibrated ? HeadingMode::calibrated
                                                                                        : HeadingMode::as_recorded);
    meta["training"]["seconds"] = elapsed_() + resumed_seconds_;
    if (o_.world_size > 1) meta["training"]["ranks"] = o_.world_size;
    if (o_.rank == 0) model_.save(o_.out, meta.dump());
  }

  // The run's record as the model file keeps it (the pose network's under `training`, the root-motion network's
  // under `translation.training`): the best epoch and its losses, windows, optimizer, seed, the pose losses'
  // weights (pose runs only) and the augmentations.
  nlohmann::ordered_json training_record(const TrainProgress& p) const {
    nlohmann::ordered_json t;
    t["epoch"] = summary_.best_epoch;
    t["val_loss"] = summary_.best_val_loss;
    t["train_loss"] = p.train_loss;
    t["train_windows"] = summary_.train_windows;
    t["val_windows"] = summary_.val_windows;
    t["batch_size"] = o_.batch_size;
    t["learning_rate"] = o_.learning_rate;
    t["learning_rate_schedule"] = schedule_name(o_.lr_schedule);
    if (o_.lr_schedule != LearningRateSchedule::constant) t["epochs_scheduled"] = o_.max_epochs;
    t["seed"] = o_.seed;
    t["noise_augmentation"] = o_.noise;
    t["random_window_offsets"] = o_.random_offsets;
    if (!o_.translation) {
      t["device_bone_loss_weight"] = o_.device_bone_weight;
      t["joint_position_loss_weight"] = o_.joint_position_weight;
      t["combinations_per_window"] = o_.combinations_per_window;
    }
    if (o_.placement) t["placement_augmentation"] = nlohmann::ordered_json::parse(o_.placement_model.json());
    if (o_.tempo_low != 1 || o_.tempo_high != 1)
      t["tempo_augmentation"] = {{"low", o_.tempo_low}, {"high", o_.tempo_high}, {"draw", "log-uniform"}};
    t["headings"] = heading_;
    return t;
  }

  // With `translation`: the fine-tuned model's metadata as it was (its pose network is), the extra metadata
  // merged in, and the root-motion network's training record under translation.training.
  void keep_root_motion(const TrainProgress& p) {
    nlohmann::ordered_json meta = nlohmann::ordered_json::parse(model_metadata_at_start_);
    const nlohmann::ordered_json extra = nlohmann::ordered_json::parse(o_.metadata_json);
    for (const auto& [k, v] : extra.items()) meta[k] = v;
    nlohmann::ordered_json t = training_record(p);
    t["loss"] = "contact BCE + block-mean velocity MSE over 1, 5, 25 frames";
    t["seconds"] = elapsed_() + resumed_seconds_;
    meta["translation"]["training"] = t;
    meta["translation"]["labels"] = {{"contact_joints", {"left_foot", "right_foot"}},
                                     {"contact_speed_m_s", kContactSpeed},
                                     {"contact_height_m", kContactHeight},
                                     {"floor", "5th percentile of both balls' heights per sequence"},
                                     {"velocity", "backward difference of trans x fps, pelvis heading frame"}};
    if (o_.rank == 0) model_.save(o_.out, meta.dump());
  }

  // The checkpoint goes into a fresh folder, then is swapped in, so that a kill at any point leaves a
  // whole checkpoint under OUT.ckpt or OUT.ckpt.old and an interrupted run resumes from the last epoch.
  void write_checkpoint(int epochs_done) {
    const fs::path tmp = temporary_path_for(ckpt().string());
    ensure_directory(tmp.string());
    // Serialized in memory, then written by write_text_file: libtorch's file writer throws from a
    // destructor when a write fails (a full disk aborted the process).
    try {
      std::ostringstream network, optimizer;
      torch::save(net(), network);
      torch::save(*optimizer_, optimizer);
      write_text_file((tmp / "network.pt").string(), std::move(network).str());
      write_text_file((tmp / "optimizer.pt").string(), std::move(optimizer).str());
    } catch (const std::exception& e) {
      fs::remove_all(tmp);
      throw InputError(ckpt().string() + ": cannot write the checkpoint (" + e.what() + ")");
    }
    std::ostringstream rng_state;
    rng_state << rng_;
    const nlohmann::json state = {{"epoch", epochs_done},
                                  {"best_epoch", summary_.best_epoch},
                                  {"best_val_loss", summary_.best_val_loss},
                                  {"stale", stale_},
                                  {"rng", rng_state.str()},
                                  {"seconds", elapsed_() + resumed_seconds_},
                                  {"options", options_digest(o_)}};
    try {
      write_text_file((tmp / "state.json").string(), state.dump(2) + "\n");
    } catch (const InputError&) {
      fs::remove_all(tmp);
      throw;
    }
    const fs::path old = o_.out + ".ckpt.old";
    std::error_code ec;
    fs::remove_all(old, ec);
    if (fs::exists(ckpt())) fs::rename(ckpt(), old, ec);
    if (!ec) fs::rename(tmp, ckpt(), ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      throw InputError(ckpt().string() + ": cannot put the checkpoint in place (" + ec.message() + ")");
    }
    fs::remove_all(old, ec);
  }

  const BodyModel& body_;
  const TrainOptions& o_;
  const std::function<void(const TrainProgress&)>& progress_;
  int threads_;
  PoseModel model_;
  std::mt19937_64 rng_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  double acc_scale_ = 1;
  Split train_, val_;
  torch::Tensor offsets_;
  std::vector<LocationSet> combos_;
  WindowAugmentation augmentation_;
  TrainSummary summary_;
  int stale_ = 0, start_epoch_ = 0;
  double resumed_seconds_ = 0;
  std::function<double()> elapsed_;
  std::unique_ptr<DataParallel> group_;  // several ranks only
  std::string model_metadata_at_start_ = model_.metadata_json();  // the fine-tuned model's (finetune only)
  nlohmann::ordered_json heading_;  // the shards' heading mode and calibration error, as recorded in the metadata
  HeadingMode shard_heading_ = HeadingMode::as_recorded;
};

}  // namespace

std::vector<std::pair<long, int>> training_windows(const std::vector<std::pair<long, long>>& sequences,
                                                   std::mt19937_64* rng) {
  constexpr long W = kModelWindowFrames;
  std::vector<std::pair<long, int>> windows;
  for (const auto& [a, b] : sequences) {
    if (b - a < W) {
      if (b > a) windows.emplace_back(a, static_cast<int>(b - a));
      continue;
    }
    const long offset = rng ? std::uniform_int_distribution<long>(0, std::min(W, b - a - W + 1) - 1)(*rng) : 0;
    if (offset > 0) windows.emplace_back(a, static_cast<int>(W));
    long f = a + offset;
    for (; f + W <= b; f += W) windows.emplace_back(f, static_cast<int>(W));
    if (f != b) windows.emplace_back(b - W, static_cast<int>(W));
  }
  return windows;
}

std::vector<std::pair<std::size_t, int>> epoch_uses(std::size_t windows, int per_window, int combinations,
                                                    std::mt19937_64& rng) {
  if (per_window < 1 || per_window > combinations)
    throw InputError("combinations per window must be 1–" + std::to_string(combinations));
  std::vector<std::pair<std::size_t, int>> uses;
  uses.reserve(windows * static_cast<std::size_t>(per_window));
  std::vector<int> pick(static_cast<std::size_t>(combinations));
  for (std::size_t w = 0; w < windows; ++w) {
    for (int c = 0; c < combinations; ++c) pick[static_cast<std::size_t>(c)] = c;
    if (per_window < combinations) std::shuffle(pick.begin(), pick.end(), rng);
    for (int c = 0; c < per_window; ++c) uses.emplace_back(w, pick[static_cast<std::size_t>(c)]);
  }
  std::shuffle(uses.begin(), uses.end(), rng);
  return uses;
}

const char* schedule_name(LearningRateSchedule s) {
  return s == LearningRateSchedule::cosine ? "cosine" : "constant";
}

LearningRateSchedule parse_schedule(const std::string& name) {
  if (name == "constant") return LearningRateSchedule::constant;
  if (name == "cosine") return LearningRateSchedule::cosine;
  throw OptionError("lr_schedule", "\x1f: unknown schedule '" + name + "' (expected constant or cosine)");
}

double scheduled_learning_rate(const TrainOptions& options, int epoch) {
  if (options.lr_schedule == LearningRateSchedule::constant) return options.learning_rate;
  const double t = static_cast<double>(epoch) / static_cast<double>(std::max(1, options.max_epochs));
  return options.learning_rate * 0.5 * (1.0 + std::cos(M_PI * std::clamp(t, 0.0, 1.0)));
}

TrainSummary train_pose_model(const BodyModel& body, const TrainOptions& options,
                              const std::function<void(const TrainProgress&)>& progress) {
  return Trainer(body, options, progress).run();
}

}  // namespace imuposer
