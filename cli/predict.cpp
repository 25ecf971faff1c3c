// `imuposer predict (--imu IMU.npz | --motion M.npz) --combo lw_rp_h --out P.npz [--model FILE]
//                   [--online] [--batch N] [--refine] [--body FILE]`
// IMU.npz (imu/imu_file.h): `acc` (N, 5, 3) m/s² and `ori` (N, 5, 9) or (N, 5, 3, 3) sensor → world,
// locations lw rw lp rp h, at `fps` (25 when absent; other rates resampled to 25 Hz); or a motion whose
// virtual IMUs are synthesized first.
// Output: an AMASS-schema motion at 25 Hz (root translation zero: the model estimates pose only).
#include <cmath>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/npz.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/scoring/model_input.h"

namespace imuposer::cli {

void add_predict(CLI::App& app) {
  auto* cmd = add_command(app, "predict");
  auto imu_path = std::make_shared<std::string>(), motion_path = std::make_shared<std::string>(),
       combo = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>(), model_path = std::make_shared<std::string>(),
       body_path = std::make_shared<std::string>();
  auto online = std::make_shared<bool>(false), refine = std::make_shared<bool>(false);
  auto batch = std::make_shared<int>(64);
  auto* imu_opt = cmd->add_option(
      "--imu", *imu_path, "IMU .npz: acc (N,5,3), ori (N,5,9), fps (default 25; other rates are resampled to 25 Hz)");
  cmd->add_option("--motion", *motion_path, "Or a motion .npz: its virtual IMUs are synthesized")->excludes(imu_opt);
  cmd->add_option("--combo", *combo, "Locations that carry a device, e.g. lw_rp_h (others are masked)")
      ->required()
      ->check(combination_check());
  cmd->add_option("--out", *out, "Predicted motion .npz (AMASS schema, 25 Hz)")->required();
  add_model_option(*cmd, *model_path);
  cmd->add_flag("--online", *online,
                "Rolling 125-frame window: each frame from its window's last frame (default: offline)");
  cmd->add_option("--batch", *batch, "Online windows per forward pass")->default_val(64)->check(CLI::Range(1, 65536));
  cmd->add_flag("--refine", *refine,
                "Joint-rotation refinement: turn the chains above the devices to match their orientations");
  add_body_option(*cmd, *body_path);
  cmd->callback([=] {
    check_output_file(*out, "--out", /*streams_ok=*/false);
    if (imu_path->empty() && motion_path->empty())
      throw CLI::ValidationError("--imu", "give --imu IMU.npz or --motion M.npz");
    const LocationSet present = parse_location_set(*combo);
    const PoseModel model = PoseModel::load_or_default(*model_path);
    const BodyModel body = load_body_or_default(*body_path);
    EstimateOptions estimate_options;
    estimate_options.online = *online;
    estimate_options.refine = *refine;
    estimate_options.batch = *batch;
    estimate_options.root_body = &body;  // a model with root motion writes the tracked root as `trans`
    const MotionEstimator estimator(model, estimate_options);
    ImuSequence imu;
    if (!imu_path->empty()) {
      imu = imus_at_rate(read_imu_file(*imu_path), kModelFps);
    } else {  // the motion framed as the model expects (calibrated heading), as eval and report do
      const Motion motion = estimator.frame_motion(read_amass_motion(*motion_path));
      try {
        imu = synthesize_imus(body, motion, kModelFps);
      } catch (const InputError& e) {  // "needs at least 3 frames": which file
        throw InputError(*motion_path + ": " + e.what());
      }
    }
    const Motion m = estimator.estimate(imu, present, imu_path->empty() ? *motion_path : *imu_path);
    write_amass_motion(m, *out);
    std::cout << "wrote " << *out << ": " << m.frame_count() << " frames at 25 fps (" << present.name() << ", "
              << (*online ? "online" : "offline") << ")\n";
  });
}

}  // namespace imuposer::cli
