// `imuposer motion info M.npz [--json]` → {"frames", "fps", "seconds", "joints"}
#include <nlohmann/json.hpp>

#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "imuposer/body/smpl_skeleton.h"
#include "imuposer/motion/motion.h"

namespace imuposer::cli {

void add_motion_info(CLI::App& motion) {
  auto* cmd = add_command(motion, "motion info");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("MOTION", *path, "Motion .npz (AMASS schema)")->required();
  cmd->add_flag("--json", *json, "Machine-readable output");
  cmd->callback([path, json] {
    const Motion m = read_amass_motion(*path);
    nlohmann::ordered_json j;
    j["frames"] = m.frame_count();
    j["fps"] = m.fps;
    j["seconds"] = m.seconds();
    j["joints"] = kSmplJointCount;
    if (*json)
      std::cout << j.dump(2) << "\n";
    else
      std::cout << m.frame_count() << " frames at " << m.fps << " fps (" << m.seconds() << " s), " << kSmplJointCount
                << " joints\n";
  });
}

}  // namespace imuposer::cli
