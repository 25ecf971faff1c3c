#include "imuposer/live/placement_classifier.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <span>
#include <stdexcept>

#include "imuposer/body/body_model.h"
#include "imuposer/core/embedded_file.h"
#include "imuposer/core/error.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/motion/motion.h"

#ifdef IMUPOSER_PLACEMENT_MODEL_PATH
IMUPOSER_EMBED_FILE_ASM(imuposer_placement_model, IMUPOSER_PLACEMENT_MODEL_PATH)
#endif

namespace imuposer {

std::optional<PlacementFeatures> placement_features(const std::deque<PlacementSample>& w,
                                                    const Eigen::Vector3d& world_up) {
  if (w.size() < 3 || w.back().time - w.front().time < 1.0) return std::nullopt;
  const Eigen::Vector3d up = world_up.normalized();
  Eigen::Vector3d tilt = Eigen::Vector3d::Zero();
  double rate = 0, rate2 = 0, acc = 0, acc2 = 0, vertical = 0;
  int rates = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Quaterniond q = w[i].orientation.normalized();
    tilt += q.conjugate() * up;
    const double a = w[i].acceleration.norm();
    acc += a;
    acc2 += a * a;
    vertical += std::abs((q * w[i].acceleration).dot(up));
    if (i > 0 && w[i].time > w[i - 1].time) {
      const double r = w[i - 1].orientation.normalized().angularDistance(q) / (w[i].time - w[i - 1].time);
      rate += r;
      rate2 += r * r;
      ++rates;
    }
  }
  const double n = static_cast<double>(w.size());
  tilt /= n;
  PlacementFeatures f;
  for (int k = 0; k < 3; ++k) f[k] = std::abs(tilt[k]);
  f[3] = 1 - tilt.norm();
  const double rm = rates ? rate / rates : 0, am = acc / n;
  f[4] = rm;
  f[5] = rates ? std::sqrt(std::max(0.0, rate2 / rates - rm * rm)) : 0;
  f[6] = am;
  f[7] = std::sqrt(std::max(0.0, acc2 / n - am * am));
  f[8] = vertical / n;
  return f;
}

double PlacementModel::p_hand(const PlacementFeatures& x) const {
  PlacementFeatures z;
  for (int k = 0; k < kPlacementFeatures; ++k) z[k] = (x[k] - mean[k]) / scale[k];
  double out = b2;
  for (int j = 0; j < kPlacementHidden; ++j) {
    double a = b1[j];
    for (int k = 0; k < kPlacementFeatures; ++k) a += w1[j][k] * z[k];
    out += w2[j] * std::tanh(a);
  }
  return 1 / (1 + std::exp(-out));
}

PlacementModel fit_placement_model(const std::vector<PlacementFeatures>& x, const std::vector<int>& hand,
                                   std::uint64_t seed, double l2, int iterations) {
  if (x.size() != hand.size()) throw std::invalid_argument("placement: features and labels differ in number");
  long positives = 0;
  for (const int h : hand) positives += h != 0;
  if (positives == 0 || positives == static_cast<long>(hand.size()))
    throw std::invalid_argument("placement: training needs both pocket and hand windows");
  PlacementModel m;
  const double n = static_cast<double>(x.size());
  for (int k = 0; k < kPlacementFeatures; ++k) {
    double s = 0, s2 = 0;
    for (const PlacementFeatures& f : x) {
      s += f[k];
      s2 += f[k] * f[k];
    }
    m.mean[k] = s / n;
    m.scale[k] = std::max(1e-6, std::sqrt(std::max(0.0, s2 / n - m.mean[k] * m.mean[k])));
  }
  std::vector<PlacementFeatures> z(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int k = 0; k < kPlacementFeatures; ++k) z[i][k] = (x[i][k] - m.mean[k]) / m.scale[k];
  // Parameters as one vector: w1 (H×F), b1 (H), w2 (H), b2.
  constexpr int H = kPlacementHidden, F = kPlacementFeatures, P = H * F + H + H + 1;
  std::vector<double> w(P, 0), g(P), m1(P, 0), m2(P, 0);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0, 1);
  for (int i = 0; i < H * F; ++i) w[i] = gauss(rng) / std::sqrt(static_cast<double>(F));
  for (int j = 0; j < H; ++j) w[H * F + H + j] = gauss(rng) / std::sqrt(static_cast<double>(H));
  constexpr double lr = 0.01, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  std::array<double, H> h;
  for (int it = 1; it <= iterations; ++it) {
    std::fill(g.begin(), g.end(), 0.0);
    for (std::size_t i = 0; i < z.size(); ++i) {
      double out = w[P - 1];
      for (int j = 0; j < H; ++j) {
        double a = w[H * F + j];
        for (int k = 0; k < F; ++k) a += w[j * F + k] * z[i][k];
        h[j] = std::tanh(a);
        out += w[H * F + H + j] * h[j];
      }
      const double e = (1 / (1 + std::exp(-out)) - (hand[i] != 0)) / n;  // d loss / d out
      g[P - 1] += e;
      for (int j = 0; j < H; ++j) {
        g[H * F + H + j] += e * h[j];
        const double da = e * w[H * F + H + j] * (1 - h[j] * h[j]);
        g[H * F + j] += da;
        for (int k = 0; k < F; ++k) g[j * F + k] += da * z[i][k];
      }
    }
    for (int i = 0; i < H * F; ++i) g[i] += l2 * w[i];
    for (int j = 0; j < H; ++j) g[H * F + H + j] += l2 * w[H * F + H + j];
    const double c1 = 1 - std::pow(beta1, it), c2 = 1 - std::pow(beta2, it);
    for (int i = 0; i < P; ++i) {
      m1[i] = beta1 * m1[i] + (1 - beta1) * g[i];
      m2[i] = beta2 * m2[i] + (1 - beta2) * g[i] * g[i];
      w[i] -= lr * (m1[i] / c1) / (std::sqrt(m2[i] / c2) + eps);
    }
  }
  for (int j = 0; j < H; ++j) {
    for (int k = 0; k < F; ++k) m.w1[j][k] = w[j * F + k];
    m.b1[j] = w[H * F + j];
    m.w2[j] = w[H * F + H + j];
  }
  m.b2 = w[P - 1];
  return m;
}

std::string placement_model_to_json(const PlacementModel& m) {
  nlohmann::ordered_json j;
  j["kind"] = "imuposer placement model";
  j["features"] = {"|up_x|",           "|up_y|",     "|up_z|",    "tilt spread",        "angular rate mean",
                   "angular rate std", "|acc| mean", "|acc| std", "|vertical acc| mean"};
  j["mean"] = m.mean;
  j["scale"] = m.scale;
  j["w1"] = m.w1;
  j["b1"] = m.b1;
  j["w2"] = m.w2;
  j["b2"] = m.b2;
  j["data"] = m.data;
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";  // --data: any bytes
}

PlacementModel placement_model_from_json(const std::string& text, const std::string& what) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    PlacementModel m;
    if (j.at("kind") != "imuposer placement model") throw std::runtime_error("not a placement model");
    m.mean = j.at("mean").get<PlacementFeatures>();
    m.scale = j.at("scale").get<PlacementFeatures>();
    m.w1 = j.at("w1").get<std::array<PlacementFeatures, kPlacementHidden>>();
    m.b1 = j.at("b1").get<std::array<double, kPlacementHidden>>();
    m.w2 = j.at("w2").get<std::array<double, kPlacementHidden>>();
    m.b2 = j.at("b2").get<double>();
    m.data = j.value("data", "");
    bool finite = std::isfinite(m.b2);
    for (int k = 0; k < kPlacementFeatures; ++k) finite = finite && m.scale[k] > 0 && std::isfinite(m.mean[k]);
    for (int h = 0; h < kPlacementHidden; ++h) {
      finite = finite && std::isfinite(m.b1[h]) && std::isfinite(m.w2[h]);
      for (int k = 0; k < kPlacementFeatures; ++k) finite = finite && std::isfinite(m.w1[h][k]);
    }
    if (!finite) throw std::runtime_error("a scale ≤ 0 or a value not finite");
    return m;
  } catch (const std::exception& e) {
    throw InputError(what + ": not a placement model (" + e.what() + ")");
  }
}

const PlacementModel& shipped_placement_model() {
#ifdef IMUPOSER_PLACEMENT_MODEL_PATH
  static const PlacementModel m = [] {
    const std::span<const std::uint8_t> b = IMUPOSER_EMBEDDED_SPAN(imuposer_placement_model);
    return placement_model_from_json(std::string(reinterpret_cast<const char*>(b.data()), b.size()),
                                     "the embedded placement model");
  }();
  return m;
#else
  throw std::runtime_error("this build has no placement model (assets/models/placement.json)");
#endif
}

Eigen::Matrix3d os_world_from_model_world() {
  return Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();  // Y → Z
}

PlacementSample virtual_phone_sample(const ImuSequence& imu, int frame, int location, const Eigen::Matrix3d& mount,
                                     double time) {
  const Eigen::Matrix3d bone = imu.orientation[frame][location];
  const Eigen::Matrix3d device = os_world_from_model_world() * bone * mount;  // device → Z-up world
  PlacementSample s;
  s.time = time;
  s.orientation = Eigen::Quaterniond(device).normalized();
  s.acceleration = (bone * mount).transpose() * imu.acceleration[frame][location];
  return s;
}

Eigen::Matrix3d random_phone_mount(bool hand, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  // SMPL's bone frames are the world's in the rest (T) pose: the arms lie along ±X, the thighs along Y.
  if (hand) return Eigen::AngleAxisd((u(rng) * 2 - 1) * M_PI / 6, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  if (u(rng) < 0.5) m = m * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();  // screen in/out
  if (u(rng) < 0.5) m = m * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // upside down
  return m;
}

int placement_windows(const BodyModel& body, const std::vector<std::string>& motion_files, std::uint64_t seed,
                      std::vector<PlacementFeatures>& x, std::vector<int>& hand) {
  constexpr double kRate = 50, kWindow = 2, kHop = 0.5;
  std::mt19937_64 rng(seed);
  int used = 0;
  for (const std::string& file : motion_files) {
    const Motion motion = read_amass_motion(file);
    if (motion.seconds() < kWindow) continue;
    const ImuSequence imu = synthesize_imus(body, motion, kRate);
    ++used;
    const int length = static_cast<int>(kWindow * kRate), hop = static_cast<int>(kHop * kRate);
    for (int start = 0; start + length <= imu.frame_count(); start += hop)
      for (const Location l : {Location::lp, Location::rp, Location::lw, Location::rw}) {
        const bool in_hand = l == Location::lw || l == Location::rw;
        const Eigen::Matrix3d mount = random_phone_mount(in_hand, rng);
        std::deque<PlacementSample> w;
        for (int f = start; f < start + length; ++f)
          w.push_back(virtual_phone_sample(imu, f, static_cast<int>(l), mount, f / kRate));
        if (const auto feat = placement_features(w)) {
          x.push_back(*feat);
          hand.push_back(in_hand);
        }
      }
  }
  return used;
}

PlacementTracker::PlacementTracker(const PlacementModel& model, double window_s, double margin)
    : model_(model), window_s_(window_s), margin_(margin) {}

void PlacementTracker::add(const PlacementSample& s) {
  if (!window_.empty() && s.time <= window_.back().time) return;  // late or repeated: the window stays ordered
  window_.push_back(s);
  // By time, and by count (kMaxWindowSamples: a sender stepping by microseconds never spans window_s_).
  while (window_.size() > 2 &&
         (window_.back().time - window_.front().time > window_s_ || window_.size() > kMaxWindowSamples))
    window_.pop_front();
  if (++since_ < 5 && hand_) return;  // decide every 5 samples
  since_ = 0;
  if (window_.back().time - window_.front().time < window_s_ * 0.95) return;
  const std::optional<PlacementFeatures> f = placement_features(window_, up_);
  if (!f) return;
  const double p = model_.p_hand(*f);
  if (!hand_)
    hand_ = p >= 0.5;
  else if (*hand_ && p < 0.5 - margin_)
    hand_ = false;
  else if (!*hand_ && p > 0.5 + margin_)
    hand_ = true;
}

}  // namespace imuposer
