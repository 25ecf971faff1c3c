// `imuposer body info [--body FILE] [--json]`
#include <nlohmann/json.hpp>

#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/body/body_model_io.h"

namespace imuposer::cli {

void add_body_info(CLI::App& body) {
  auto* cmd = add_command(body, "body info");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  add_body_option(*cmd, *path);
  cmd->add_flag("--json", *json, "Machine-readable output");
  cmd->callback([path, json] {
    const BodyModel b = load_body_or_default(*path);
    nlohmann::ordered_json j;
    j["name"] = b.name;
    j["vertices"] = b.vertex_count();
    j["faces"] = b.faces.rows();
    j["joints"] = b.joint_count();
    j["joint_names"] = b.joint_names;
    j["height_m"] = std::round(b.height() * 1e4) / 1e4;
    j["shapes"] = b.shape_count();
    j["pose_blend_shapes"] = b.has_pose_dirs();
    j["sites"] = nlohmann::ordered_json::object();
    for (const auto& [k, v] : b.sites) j["sites"][k] = v;
    j["licence"] = b.licence;
    if (*json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "body      " << b.name << "\n"
              << "vertices  " << b.vertex_count() << "\nfaces     " << b.faces.rows() << "\njoints    "
              << b.joint_count() << "\nheight    " << j["height_m"].get<double>() << " m\nshapes    " << b.shape_count()
              << "\npose blend shapes " << (b.has_pose_dirs() ? "yes" : "no") << "\nsites    ";
    for (const auto& [k, v] : b.sites) std::cout << " " << k << "=" << v;
    std::cout << "\nlicence   " << b.licence << "\n";
  });
}

}  // namespace imuposer::cli
