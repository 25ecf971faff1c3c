#include "imuposer/model/training.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "imuposer/body/forward_kinematics.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/core/error.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/npz.h"
#include "imuposer/core/rotation.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/device_model.h"
#include "pose_network.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
constexpr int J = kSmplJointCount;

// One split's frames, all locations present, and its windows.
struct Split {
  std::vector<float> input;                   // frames × 60
  std::vector<float> sixd;                    // frames × 144
  std::vector<float> joints;                  // frames × 24 × 3, root-relative FK positions (metres)
  std::vector<std::pair<long, int>> windows;  // (first frame, length)
  long frames() const { return static_cast<long>(input.size() / kModelInputWidth); }
};

void load_split(const fs::path& dir, const nlohmann::json& names, const BodyModel& body, double acc_scale,
                Split& split) {
  const Vertices rest = body.rest_joints();
  GlobalPose g;
  for (const auto& name : names) {
    const std::string path = (dir / name.get<std::string>()).string();
    const NpzArchive a = read_npz(path);
    const std::vector<double> acc = npz_get(a, "acc", path).to_doubles(), ori = npz_get(a, "ori", path).to_doubles(),
                              pose = npz_get(a, "pose", path).to_doubles();
    const std::vector<std::int64_t> starts = npz_get(a, "starts", path).to_int64();
    const long n = static_cast<long>(pose.size() / 72);
    if (static_cast<long>(acc.size()) != n * 15 || static_cast<long>(ori.size()) != n * 45 || starts.empty() ||
        starts.back() != n)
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
    }
    // Full windows tile each sequence; the last one overlaps its predecessor instead of being short.
    for (std::size_t s = 0; s + 1 < starts.size(); ++s) {
      const std::int64_t a = starts[s], b = starts[s + 1];
      if (b - a < kModelWindowFrames) {
        if (b > a) split.windows.emplace_back(base + a, static_cast<int>(b - a));
        continue;
      }
      for (std::int64_t f = a; f + kModelWindowFrames <= b; f += kModelWindowFrames)
        split.windows.emplace_back(base + f, kModelWindowFrames);
      if ((b - a) % kModelWindowFrames != 0)
        split.windows.emplace_back(base + b - kModelWindowFrames, kModelWindowFrames);
    }
  }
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

// Root-relative joint positions (… × 24 × 3) of local rotations (… × 24 × 3 × 3) on rest offsets.
torch::Tensor forward_kinematics_torch(const torch::Tensor& local, const torch::Tensor& offsets /*24 × 3*/) {
  std::vector<torch::Tensor> global(J), pos(J);
  global[0] = local.select(-3, 0);
  pos[0] = torch::zeros_like(offsets[0]).expand_as(global[0].select(-1, 0));
  for (int j = 1; j < J; ++j) {
    const int p = kSmplParents[j];
    global[j] = torch::matmul(global[p], local.select(-3, j));
    pos[j] = pos[p] + torch::matmul(global[p], offsets[j].unsqueeze(-1)).squeeze(-1);
  }
  return torch::stack(pos, -2);
}

struct Batch {
  torch::Tensor x, sixd, joints, mask;
};

// Windows of kModelWindowFrames frames; a shorter one (a sequence shorter than a window) is padded by
// holding its last frame — zero acceleration, the same orientations and pose, as a body that stands
// still — and its padding is left out of the loss. (Equal lengths avoid packed sequences, which cost
// libtorch's CPU LSTM some 40× here.)
// `rng` draws the combinations (and the noise); without it (validation) window w gets combination
// w mod 24 and noise from a seed of its own.
Batch make_batch(const Split& s, const std::vector<std::size_t>& order, std::size_t first, std::size_t count,
                 const std::vector<LocationSet>& combos, std::mt19937_64* rng, const NoiseModel* noise,
                 double acc_scale, unsigned long long seed) {
  const int width = kModelWindowFrames;
  const auto n = static_cast<long>(count);
  Batch b;
  b.x = torch::zeros({n, width, kModelInputWidth});
  b.sixd = torch::zeros({n, width, kModelOutputWidth});
  b.joints = torch::zeros({n, width, J, 3});
  b.mask = torch::zeros({n, width});
  for (long k = 0; k < n; ++k) {
    const std::size_t w = order[first + static_cast<std::size_t>(k)];
    const auto [start, len] = s.windows[w];
    const LocationSet combo = rng ? combos[std::uniform_int_distribution<std::size_t>(0, combos.size() - 1)(*rng)]
                                  : combos[w % combos.size()];
    ModelMatrix in(width, kModelInputWidth);
    in.topRows(len) = Eigen::Map<const ModelMatrix>(s.input.data() + start * kModelInputWidth, len, kModelInputWidth);
    for (int r = len; r < width; ++r) {
      in.row(r) = in.row(len - 1);
      in.row(r).head(15).setZero();
    }
    if (noise) {
      std::mt19937_64 fixed(seed * 7919ULL + w);
      std::mt19937_64& r = rng ? *rng : fixed;
      ImuSequence imu = imu_from_model_input(in, acc_scale);
      apply_device_noise(imu, draw_arrangement(combo, r), *noise, r);
      in = model_input(imu, combo, acc_scale);
    } else {
      mask_model_input(in, combo);
    }
    b.x[k].copy_(torch::from_blob(in.data(), {width, kModelInputWidth}, torch::kFloat32));
    b.sixd[k].narrow(0, 0, len).copy_(torch::from_blob(const_cast<float*>(s.sixd.data() + start * kModelOutputWidth),
                                                       {len, kModelOutputWidth}, torch::kFloat32));
    b.joints[k].narrow(0, 0, len).copy_(
        torch::from_blob(const_cast<float*>(s.joints.data() + start * J * 3), {len, J, 3}, torch::kFloat32));
    if (len < width) {
      b.sixd[k]
          .narrow(0, len, width - len)
          .copy_(b.sixd[k][len - 1].unsqueeze(0).expand({width - len, kModelOutputWidth}));
      b.joints[k].narrow(0, len, width - len).copy_(b.joints[k][len - 1].unsqueeze(0).expand({width - len, J, 3}));
    }
    b.mask[k].narrow(0, 0, len).fill_(1.0);
  }
  return b;
}

// Mean over real frames of the 6D MSE plus the joint-position MSE.
torch::Tensor batch_loss(PoseNetwork& net, const Batch& b, const torch::Tensor& offsets) {
  const torch::Tensor y = net->forward(b.x);
  const torch::Tensor frames = b.mask.sum();
  const torch::Tensor m = b.mask.unsqueeze(-1);
  const torch::Tensor rot_loss = ((y - b.sixd).pow(2) * m).sum() / (frames * kModelOutputWidth);
  const auto sizes = y.sizes();
  const torch::Tensor local = sixd_to_rotation(y.view({sizes[0], sizes[1], J, 6}));
  const torch::Tensor joints = forward_kinematics_torch(local, offsets);
  const torch::Tensor joint_loss = ((joints - b.joints).pow(2) * m.unsqueeze(-1)).sum() / (frames * J * 3);
  return rot_loss + joint_loss;
}

std::string options_digest(const TrainOptions& o) {
  std::ostringstream s;
  s << o.architecture.hidden << "/" << o.architecture.layers << "/" << o.architecture.dropout << "/" << o.batch_size
    << "/" << o.learning_rate << "/" << o.seed << "/" << (o.noise ? "noise/" : "")
    << fs::absolute(o.shards_dir).lexically_normal().string();
  return s.str();
}

}  // namespace

TrainSummary train_pose_model(const BodyModel& body, const TrainOptions& o,
                              const std::function<void(const TrainProgress&)>& progress) {
  const fs::path dir(o.shards_dir);
  const fs::path manifest_path = dir / "manifest.json";
  if (!fs::is_regular_file(manifest_path))
    throw InputError(o.shards_dir + ": no manifest.json (run `imuposer synth` first)");
  if (o.out.empty()) throw OptionError("out", "{}: a model file name is needed");
  if (o.batch_size < 1) throw OptionError("batch_size", "{} must be positive");
  if (o.max_epochs < 1) throw OptionError("max_epochs", "{} must be positive");
  if (!(o.learning_rate > 0 && o.learning_rate < 1e3))
    throw OptionError("lr", "{} must be a positive learning rate (e.g. 1e-3)");
  if (body.joint_count() != J) throw InputError("training needs a 24-joint SMPL-layout body");
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(read_text_file(manifest_path.string(), "synth manifest"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifest_path.string() + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  torch::set_num_threads(std::max(1, o.threads));
  PoseModel model(o.architecture, o.seed);
  const double acc_scale = model.acc_scale();
  Split train, val;
  try {
    load_split(dir, manifest.at("train").at("shards"), body, acc_scale, train);
    load_split(dir, manifest.at("val").at("shards"), body, acc_scale, val);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(manifest_path.string() + ": expected train.shards and val.shards (" + std::string(e.what()) + ")");
  }
  if (train.windows.empty()) throw InputError(o.shards_dir + ": no training frames");

  const Vertices rest = body.rest_joints();
  torch::Tensor offsets = torch::zeros({J, 3});
  for (int j = 1; j < J; ++j)
    for (int c = 0; c < 3; ++c) offsets[j][c] = static_cast<float>(rest(j, c) - rest(kSmplParents[j], c));
  const std::vector<LocationSet> combos = supported_combinations();
  const NoiseModel* noise = o.noise ? &o.noise_model : nullptr;

  PoseNetwork& net = model.impl().network;
  torch::optim::Adam optimizer(net->parameters(), torch::optim::AdamOptions(o.learning_rate));
  std::mt19937_64 rng(o.seed);
  TrainSummary summary;
  summary.train_windows = static_cast<long>(train.windows.size());
  summary.val_windows = static_cast<long>(val.windows.size());
  summary.best_val_loss = HUGE_VAL;
  int stale = 0, start_epoch = 0;

  const fs::path ckpt = o.out + ".ckpt";
  remove_temporaries_of(ckpt.string());  // half-written checkpoints of killed runs
  if (o.resume) {
    if (!fs::is_directory(ckpt) && fs::is_directory(o.out + ".ckpt.old"))
      fs::rename(o.out + ".ckpt.old", ckpt);  // killed mid-swap
    if (!fs::is_directory(ckpt)) throw InputError(ckpt.string() + ": no checkpoint to resume from");
    nlohmann::json state;
    try {
      state = nlohmann::json::parse(read_text_file((ckpt / "state.json").string(), "checkpoint state"));
    } catch (const nlohmann::json::exception& e) {
      throw InputError((ckpt / "state.json").string() + ": unreadable (" + std::string(e.what()) + ")");
    }
    if (state.value("options", "") != options_digest(o))
      throw InputError(ckpt.string() + ": was written with other options (" + state.value("options", "") +
                       "); resume with the same ones");
    torch::load(net, (ckpt / "network.pt").string());
    torch::load(optimizer, (ckpt / "optimizer.pt").string());
    std::istringstream(state.at("rng").get<std::string>()) >> rng;
    start_epoch = state.at("epoch").get<int>();
    summary.best_epoch = state.at("best_epoch").get<int>();
    summary.best_val_loss = state.at("best_val_loss").get<double>();
    stale = state.at("stale").get<int>();
  }

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  summary.epochs = start_epoch;
  for (int epoch = start_epoch; epoch < o.max_epochs; ++epoch) {
    torch::manual_seed(o.seed * 1000003ULL +
                       static_cast<unsigned long long>(epoch));  // dropout: same per epoch on resume
    std::vector<std::size_t> order(train.windows.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    net->train();
    TrainProgress p;
    p.epoch = epoch + 1;
    p.batches = static_cast<int>((order.size() + o.batch_size - 1) / o.batch_size);
    p.best_val_loss = summary.best_val_loss;
    double loss_sum = 0;
    long windows_done = 0;
    const double epoch_start = elapsed();
    for (std::size_t first = 0; first < order.size(); first += static_cast<std::size_t>(o.batch_size)) {
      const std::size_t count = std::min<std::size_t>(o.batch_size, order.size() - first);
      const Batch b = make_batch(train, order, first, count, combos, &rng, noise, acc_scale, o.seed);
      optimizer.zero_grad();
      const torch::Tensor loss = batch_loss(net, b, offsets);
      loss.backward();
      optimizer.step();
      loss_sum += loss.item<double>() * static_cast<double>(count);
      windows_done += static_cast<long>(count);
      p.batch = static_cast<int>(first / o.batch_size) + 1;
      p.train_loss = loss_sum / static_cast<double>(windows_done);
      p.windows_per_second = static_cast<double>(windows_done) / std::max(1e-9, elapsed() - epoch_start);
      if (progress) progress(p);
    }
    // Validation: each window with a fixed combination (cycling through the 24).
    net->eval();
    double val_sum = 0;
    long val_frames = 0;
    {
      torch::NoGradGuard no_grad;
      std::vector<std::size_t> vorder(val.windows.size());
      for (std::size_t i = 0; i < vorder.size(); ++i) vorder[i] = i;
      for (std::size_t first = 0; first < vorder.size(); first += 256) {
        const std::size_t count = std::min<std::size_t>(256, vorder.size() - first);
        const Batch b = make_batch(val, vorder, first, count, combos, nullptr, noise, acc_scale, o.seed);
        const double frames = b.mask.sum().item<double>();
        val_sum += batch_loss(net, b, offsets).item<double>() * frames;
        val_frames += static_cast<long>(frames);
      }
    }
    p.val_loss = val_frames > 0 ? val_sum / static_cast<double>(val_frames) : p.train_loss;
    summary.epochs = epoch + 1;
    if (p.val_loss < summary.best_val_loss) {
      summary.best_val_loss = p.val_loss;
      summary.best_epoch = epoch + 1;
      stale = 0;
      nlohmann::ordered_json meta = nlohmann::ordered_json::parse(o.metadata_json);
      meta["training"]["epoch"] = summary.best_epoch;
      meta["training"]["val_loss"] = summary.best_val_loss;
      meta["training"]["train_loss"] = p.train_loss;
      meta["training"]["train_windows"] = summary.train_windows;
      meta["training"]["val_windows"] = summary.val_windows;
      meta["training"]["batch_size"] = o.batch_size;
      meta["training"]["learning_rate"] = o.learning_rate;
      meta["training"]["seed"] = o.seed;
      meta["training"]["noise_augmentation"] = o.noise;
      model.save(o.out, meta.dump());
    } else {
      ++stale;
    }
    p.best_val_loss = summary.best_val_loss;
    p.epoch_done = true;
    if (progress) progress(p);

    // Checkpoint (into a fresh folder, then swapped in), so an interrupted run resumes from the last epoch.
    const fs::path tmp = temporary_path_for(ckpt.string());
    ensure_directory(tmp.string());
    try {
      torch::save(net, (tmp / "network.pt").string());
      torch::save(optimizer, (tmp / "optimizer.pt").string());
    } catch (const c10::Error&) {
      fs::remove_all(tmp);
      throw InputError(ckpt.string() + ": cannot write the checkpoint (disk full or not writable?)");
    }
    std::ostringstream rng_state;
    rng_state << rng;
    const nlohmann::json state = {
        {"epoch", epoch + 1}, {"best_epoch", summary.best_epoch}, {"best_val_loss", summary.best_val_loss},
        {"stale", stale},     {"rng", rng_state.str()},           {"options", options_digest(o)}};
    try {
      write_text_file((tmp / "state.json").string(), state.dump(2) + "\n");
    } catch (const InputError&) {
      fs::remove_all(tmp);
      throw;
    }
    // Swapped in so that a kill at any point leaves a whole checkpoint under ckpt or ckpt.old.
    const fs::path old = o.out + ".ckpt.old";
    std::error_code ec;
    fs::remove_all(old, ec);
    if (fs::exists(ckpt)) fs::rename(ckpt, old, ec);
    if (!ec) fs::rename(tmp, ckpt, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      throw InputError(ckpt.string() + ": cannot put the checkpoint in place (" + ec.message() + ")");
    }
    fs::remove_all(old, ec);

    if (stale >= o.patience) {
      summary.early_stopped = true;
      break;
    }
    if (o.max_seconds > 0 && elapsed() > o.max_seconds) break;
  }
  return summary;
}

}  // namespace imuposer
