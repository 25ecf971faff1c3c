#include "method_sources.h"

#include <cctype>
#include <filesystem>
#include <optional>

#include "digest.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/model/model_digest.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/motion/heading.h"
#include "imuposer/motion/resample_grid.h"
#include "imuposer/scoring/mean_pose.h"
#include "imuposer/scoring/model_input.h"
#include "imuposer/scoring/prediction_folder.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {


}  // namespace

std::vector<ReportMethod> report_methods(const ReportOptions& o) {
  if (!o.methods.empty()) return o.methods;
  ReportMethod m;
  m.name = o.label;  // a folder name (predictions/NAME/): the label's other characters as '_'
  for (char& c : m.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-')) c = '_';
  if (m.name.empty() || m.name == "." || m.name == "..") m.name = "report";
  m.path = o.model;
  return {m};
}

struct MethodSources::Impl {
  const BodyModel& body;
  const ReportOptions& o;
  std::vector<ReportMethod> methods;
  std::vector<std::unique_ptr<PoseModel>> models;          // per method (model methods only)
  std::vector<std::unique_ptr<MotionEstimator>> estimators;
  std::vector<std::optional<Pose>> mean_poses;             // per method (mean-pose methods only)
  std::vector<HeadingMode> framing;                        // per method: how its truth (and IMUs) are framed
  std::string digest;
  struct Prepared {
    Motion framed;                    // at its own rate
    Motion truth;                     // 25 Hz
    std::optional<ImuSequence> imu;   // 25 Hz, made when a model method needs it
  };
  std::map<std::pair<const ReportSequence*, HeadingMode>, Prepared> prepared;

  Impl(const BodyModel& b, const ReportOptions& options) : body(b), o(options), methods(report_methods(options)) {}

  Prepared& prepare(const ReportSequence& s, HeadingMode mode, bool imu) {
    // Items come sequence-major: a sequence's data are dropped when the next one starts (memory stays one
    // sequence's, however many a report has).
    for (auto it = prepared.begin(); it != prepared.end();)
      it = it->first.first != &s ? prepared.erase(it) : std::next(it);
    Prepared& p = prepared[{&s, mode}];
    if (p.truth.frame_count() == 0) {
      p.framed = framed_as(s.motion, mode);
      p.truth = resample(p.framed, kModelFps);
    }
    if (imu && !p.imu) {
      if (!s.imu) {
        p.imu = synthesize_imus(body, p.framed, kModelFps);
      } else {  // recorded: at 25 Hz, turned as the motion was
        ImuSequence r = imus_at_rate(*s.imu, kModelFps);
        turn_imus(r, facing_angle(p.framed, 0) - facing_angle(s.motion, 0));
        p.imu = std::move(r);
      }
    }
    return p;
  }
};

MethodSources::MethodSources(const BodyModel& body, const ReportOptions& o) : impl_(std::make_unique<Impl>(body, o)) {
  Impl& m = *impl_;
  EstimateOptions eo;
  eo.refine = o.refine;
  eo.online = o.online;
  eo.root_body = &m.body;  // models with root motion: the frames carry the tracked root (world mode)
  Digest d;
  for (const ReportMethod& method : m.methods) {
    d.text(method.name);
    d.text(report_method_kind_name(method.kind));
    m.models.emplace_back();
    m.estimators.emplace_back();
    m.mean_poses.emplace_back();
    switch (method.kind) {
      case ReportMethod::Kind::model: {
        m.models.back() = std::make_unique<PoseModel>(PoseModel::load_or_default(method.path));
        m.estimators.back() = std::make_unique<MotionEstimator>(*m.models.back(), eo);
        m.framing.push_back(m.models.back()->input_heading());
        d.text(model_digest(*m.models.back(), method.path));
        d.text(std::string(o.refine ? "refine" : "raw") + (o.online ? "/online" : ""));
        break;
      }
      case ReportMethod::Kind::mean_pose: {
        std::error_code ec;
        if (!fs::is_directory(method.path, ec))
          throw InputError("method '" + method.name + "': " + method.path + ": no such folder (mean-pose takes the "
                           "training motions' folder)");
        m.mean_poses.back() = mean_pose(list_motions(method.path), HeadingMode::calibrated);
        m.framing.push_back(HeadingMode::calibrated);
        for (const Eigen::Matrix3d& r : m.mean_poses.back()->rotations) d.bytes(r.data(), sizeof(double) * 9);
        break;
      }
      case ReportMethod::Kind::predictions: {
        std::error_code ec;
        if (!fs::is_directory(method.path, ec))
          throw InputError("method '" + method.name + "': " + method.path + ": no such folder");
        m.framing.push_back(method.prediction_heading);
        d.number(method.prediction_fps);
        d.text(heading_mode_name(method.prediction_heading));
        // Every item's file, before any work: a report with a hole in it would stop halfway.
        long missing = 0;
        std::string first;
        for (const ReportSequence& s : o.sequences)
          for (const LocationSet& c : o.combinations)
            if (prediction_path(method.path, s.key.empty() ? s.name : s.key, c.name()).empty()) {
              if (missing++ == 0) first = (fs::path(method.path) / (s.key.empty() ? s.name : s.key) / c.name()).string();
            }
        if (missing > 0)
          throw InputError("method '" + method.name + "': no prediction " + first + ".npz|npy|pt" +
                           (missing > 1 ? " (and " + std::to_string(missing - 1) + " more of the report's items)" : ""));
        // Each file read once now too (layout, frame count, plausible values): a bad one stops the report
        // before any item is rendered, naming it.
        for (const ReportSequence& s : o.sequences)
          for (const LocationSet& c : o.combinations)
            read_prediction_at_model_rate(prediction_path(method.path, s.key.empty() ? s.name : s.key, c.name()),
                                          method.prediction_fps,
                                          resampled_count(s.motion.frame_count(), s.motion.fps, kModelFps));
        break;
      }
    }
  }
  m.digest = d.hex();
}

MethodSources::~MethodSources() = default;

const BodyModel& MethodSources::body() const {
  return impl_->body;
}

const std::vector<ReportMethod>& MethodSources::methods() const { return impl_->methods; }

std::string MethodSources::digest() const { return impl_->digest; }

std::string MethodSources::prediction_file(std::size_t method, const ReportSequence& s, const LocationSet& c) const {
  return prediction_path(impl_->methods.at(method).path, s.key.empty() ? s.name : s.key, c.name());
}

std::string MethodSources::item_digest(const ReportSequence& s, const LocationSet& c) const {
  Digest d;
  bool any = false;
  for (std::size_t i = 0; i < impl_->methods.size(); ++i) {
    if (impl_->methods[i].kind != ReportMethod::Kind::predictions) continue;
    const std::string file = prediction_file(i, s, c);
    const std::vector<std::uint8_t> bytes = read_binary_file(file, "prediction");
    d.text(fs::path(file).extension().string());
    d.bytes(bytes.data(), bytes.size());
    any = true;
  }
  return any ? d.hex() : "";
}

const Motion& MethodSources::truth(const ReportSequence& s) {
  return impl_->prepare(s, impl_->framing.front(), false).truth;
}

std::vector<Motion> MethodSources::predict(const ReportSequence& s, const LocationSet& c) {
  Impl& m = *impl_;
  const Impl::Prepared& report = m.prepare(s, m.framing.front(), false);
  const long frames = report.truth.frame_count();
  std::vector<Motion> out;
  for (std::size_t i = 0; i < m.methods.size(); ++i) {
    const ReportMethod& method = m.methods[i];
    const bool model = method.kind == ReportMethod::Kind::model;
    const Impl::Prepared& own = m.prepare(s, m.framing[i], model);
    Motion p;
    if (model) {
      p = m.estimators[i]->estimate(*own.imu, c, "sequence '" + s.name + "'");
    } else if (method.kind == ReportMethod::Kind::mean_pose) {
      p.fps = kModelFps;
      p.frames.assign(static_cast<std::size_t>(frames), *m.mean_poses[i]);
    } else {
      p = read_prediction_at_model_rate(prediction_file(i, s, c), method.prediction_fps, frames);
    }
    if (m.framing[i] != m.framing.front())  // into the report's frame
      p = rotate_heading(p, facing_angle(report.framed, 0) - facing_angle(own.framed, 0));
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace imuposer
