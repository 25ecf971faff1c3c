// Options several commands share, declared once so each reads the same in every --help.
#pragma once
#include <CLI/CLI.hpp>

#include <string>

namespace imuposer::cli {

// --body FILE: the body model (SMPL/SMPL-H .npz or one `body convert` wrote); empty = embedded.
inline CLI::Option* add_body_option(CLI::App& cmd, std::string& path) {
  return cmd.add_option("--body", path, "Body model .npz (SMPL, SMPL-H or `body convert` output; default: the embedded procedural body)");
}

}  // namespace imuposer::cli
