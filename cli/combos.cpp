// `imuposer combos [--json]`: the device arrangements, the 24 location combinations and their 12
// left/right-agnostic groups, derived from the device model.
#include <nlohmann/json.hpp>

#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "imuposer/imu/device_model.h"

namespace imuposer::cli {

void add_combos(CLI::App& app) {
  auto* cmd = add_command(app, "combos");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Machine-readable output");
  cmd->callback([json] {
    nlohmann::ordered_json j;
    j["arrangements"] = nlohmann::ordered_json::array();
    for (const Arrangement& a : valid_arrangements())
      j["arrangements"].push_back({{"devices", a.name()}, {"locations", a.locations().name()}});
    j["combinations"] = nlohmann::ordered_json::array();
    for (const LocationSet& s : supported_combinations()) j["combinations"].push_back(s.name());
    j["groups"] = nlohmann::ordered_json::array();
    for (const CombinationGroup& g : combination_groups()) {
      nlohmann::ordered_json members = nlohmann::ordered_json::array();
      for (const LocationSet& s : g.combinations) members.push_back(s.name());
      j["groups"].push_back({{"name", g.name}, {"combinations", members}});
    }
    if (*json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << valid_arrangements().size() << " arrangements → " << supported_combinations().size()
              << " combinations → " << combination_groups().size() << " groups\n";
    for (const CombinationGroup& g : combination_groups()) {
      std::cout << "  " << g.name << ":";
      for (const LocationSet& s : g.combinations) std::cout << " " << s.name();
      std::cout << "\n";
    }
  });
}

}  // namespace imuposer::cli
