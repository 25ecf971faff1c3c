#include "imuposer/live_pose/live_poser.h"

#include "imuposer/model/eigen_pose_network.h"
#include "imuposer/model/eigen_root_network.h"
#include "imuposer/scoring/model_input.h"
#include "imuposer/scoring/root_motion.h"

namespace imuposer {
namespace {
const DeviceCalibration kUncalibrated;  // identity: the device's frames taken as the model's
}  // namespace

LivePoser::LivePoser(const PoseModel& model, LivePoseOptions options)
    : model_(model),
      o_(options),
      net_(std::make_unique<EigenPoseNetwork>(
          model, "", options.threads,
          options.fp16_recurrent ? EigenPoseNetwork::Recurrent::fp16 : EigenPoseNetwork::Recurrent::fp32)),
      net_cache_(std::make_unique<SlidingWindowCache>()),
      tracker_(options.tracking),
      refiner_(options.refinement) {
  if (options.root_body && model.has_translation()) {
    root_net_ = std::make_unique<EigenRootNetwork>(model);
    root_tracker_ = std::make_unique<RootTracker>(*options.root_body, kModelFps);
  }
}

LivePoser::~LivePoser() = default;

PacketError LivePoser::on_datagram(std::string_view datagram, double now) {
  ++counters_.datagrams;
  const ParseResult r = parse_packet(datagram);
  if (!r.packet) {
    ++counters_.errors[static_cast<int>(r.error)];
    return r.error;
  }
  switch (r.packet->kind) {
    case Packet::Kind::imu: {
      ImuPacket p = r.packet->imu;
      if (++samples_this_tick_[key({p.device, p.side})] > o_.max_samples_per_tick) {
        ++counters_.errors[static_cast<int>(PacketError::too_frequent)];
        return PacketError::too_frequent;
      }
      if (p.device == DeviceKind::earbuds) earbuds_to_phone_axes(p);
      ++counters_.imu;
      tracker_.on_imu(p, now);
      auto [it, fresh] = streams_.try_emplace(key({p.device, p.side}), o_.stream);
      it->second.add({p.sensor_time, p.orientation, p.acceleration}, now);
      break;
    }
    case Packet::Kind::status:
      ++counters_.status;
      tracker_.on_status(r.packet->status, now);
      break;
    case Packet::Kind::stop:
      ++counters_.stops;
      break;
  }
  return PacketError::none;
}

std::map<int, std::vector<Eigen::Quaterniond>> LivePoser::still_samples(double now, double* spread_deg) {
  std::map<int, std::vector<Eigen::Quaterniond>> out;
  double worst = 0;
  for (auto& [k, stream] : streams_) {
    std::vector<Eigen::Quaterniond> still;
    for (double t = now - o_.calibration_s; t <= now + 1e-9; t += 0.02)
      if (const auto s = stream.at(t - o_.delay_s)) still.push_back(s->orientation);
    if (still.size() < 3) continue;
    double spread = 0;
    mean_orientation(still, &spread);
    worst = std::max(worst, spread);
    out[k] = std::move(still);
  }
  if (spread_deg) *spread_deg = worst;
  return out;
}

void LivePoser::keep_calibration(int k, const DeviceCalibration& c) {
  calibrations_[k] = c;
  if (k == key({DeviceKind::phone, Side::left}) || k == key({DeviceKind::phone, Side::right}))
    tracker_.set_phone_world_up(c.world.transpose() * Eigen::Vector3d::UnitY());  // for the IMU-only fallback
}

int LivePoser::calibrate(double now, double* spread_deg) {
  const auto still = still_samples(now, spread_deg);
  for (const auto& [k, q] : still) keep_calibration(k, calibrate_reference(q));
  return static_cast<int>(still.size());
}

Eigen::Matrix3d LivePoser::lying_flat_orientation() {
  Eigen::Matrix3d d;
  d.col(0) = -Eigen::Vector3d::UnitX();
  d.col(1) = Eigen::Vector3d::UnitZ();
  d.col(2) = Eigen::Vector3d::UnitY();
  return d;
}

int LivePoser::calibrate_lying(double now, double* spread_deg) {
  auto still = still_samples(now, spread_deg);
  for (auto& [k, q] : still) lying_[k] = std::move(q);
  return static_cast<int>(still.size());
}

int LivePoser::calibrate_worn(double now, double* spread_deg) {
  const auto still = still_samples(now, spread_deg);
  int n = 0;
  for (const auto& [k, q] : still) {
    const auto lying = lying_.find(k);
    if (lying == lying_.end()) continue;  // no step one for this device
    keep_calibration(k, calibrate_two_step(lying->second, lying_flat_orientation(), q));
    ++n;
  }
  return n;
}

void LivePoser::set_calibration(DeviceSlot slot, const DeviceCalibration& c) {
  calibrations_[key(slot)] = c;
}

LiveFrame LivePoser::tick(double now) {
  LiveFrame f;
  f.tick = counters_.ticks++;
  f.time = now;
  samples_this_tick_.clear();
  const TrackingResult where = tracker_.locate(now);
  Row row;
  for (int l = 0; l < kLocationCount; ++l) {
    f.acceleration[l].setZero();
    f.orientation[l].setZero();
    if (!where.locations.has(static_cast<Location>(l)) || !where.feeds[l]) continue;
    const int k = key(*where.feeds[l]);
    const auto stream = streams_.find(k);
    const auto s = stream != streams_.end() ? stream->second.at(now - o_.delay_s) : std::nullopt;
    if (!s) continue;  // tracked but no sample at this time (a dropout): as absent for this tick
    const auto c = calibrations_.find(k);
    const DeviceCalibration& cal = c == calibrations_.end() ? kUncalibrated : c->second;
    f.acceleration[l] = cal.acceleration(s->orientation, s->acceleration);
    f.orientation[l] = cal.bone_orientation(s->orientation);
    if (!f.acceleration[l].allFinite() || !f.orientation[l].allFinite()) {  // never from bounded packets
      f.acceleration[l].setZero();
      f.orientation[l].setZero();
      continue;
    }
    f.locations.bits |= static_cast<std::uint8_t>(1u << l);
    f.feeds[l] = where.feeds[l];
    row.at[l] = std::make_pair(f.acceleration[l], f.orientation[l]);
  }
  window_.push_back(row);
  while (window_.size() > static_cast<std::size_t>(kModelWindowFrames)) window_.pop_front();
  if (f.locations.bits == 0) {
    ++counters_.ticks_without_devices;
    f.pose.rotations.assign(24, Eigen::Matrix3d::Identity());
    f.pose.translation = root_;
    root_locations_ = LocationSet{};  // the next tick with devices starts the root motion afresh
    return f;
  }
  // The window masked to this tick's locations (model_input's layout: zeros where no data).
  ImuSequence imu;
  imu.fps = kModelFps;
  imu.acceleration.resize(window_.size());
  imu.orientation.resize(window_.size());
  for (std::size_t t = 0; t < window_.size(); ++t)
    for (int l = 0; l < kLocationCount; ++l) {
      const auto& v = window_[t].at[l];
      const bool use = v && f.locations.has(static_cast<Location>(l));
      imu.acceleration[t][l] = use ? v->first : Eigen::Vector3d::Zero();
      imu.orientation[t][l] = use ? v->second : Eigen::Matrix3d::Zero();
    }
  const ModelMatrix in = model_input(imu, f.locations, model_.acc_scale());
  ModelMatrix out(1, kModelOutputWidth);
  out.row(0) = net_->last_frame(in, net_cache_.get()).transpose();
  f.pose = poses_from_model_output(out).front();
  if (o_.refine) refiner_.refine(f.pose, f.orientation, f.locations);
  if (root_net_) {
    if (f.locations != root_locations_) {  // a new combination, or devices back after a gap
      root_net_->reset();
      root_tracker_->restart();
    }
    root_locations_ = f.locations;
    const std::array<float, kRootOutputWidth> r = root_net_->step(in.row(in.rows() - 1).data());
    root_ = root_tracker_->step(f.pose, r.data());
    f.pose.translation = root_;
  }
  return f;
}

}  // namespace imuposer
