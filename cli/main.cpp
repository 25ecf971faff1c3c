// `imuposer`: the command-line program. Exit codes: 0 success; 1 bad input or failed processing (one
// line on stderr naming the input); CLI11's own codes (≥ 100) for usage errors.
#include <iostream>

#include "commands.h"
#include "imuposer/pose/error.h"

int main(int argc, char** argv) {
  CLI::App app{"imuposer: full-body pose from the IMUs in phones, watches and earbuds (IMUPoser, CHI 2023)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("imuposer 0.1.0"));
  CLI::App* body = app.add_subcommand("body", "Body models: inspect, generate, convert, export");
  body->require_subcommand(1);
  imuposer::cli::add_body_info(*body);
  imuposer::cli::add_body_generate(*body);
  imuposer::cli::add_body_convert(*body);
  imuposer::cli::add_body_export(*body);
  imuposer::cli::add_snapshot(app);
  imuposer::cli::add_imgdiff(app);
  imuposer::cli::add_combos(app);
  CLI::App* motion = app.add_subcommand("motion", "Motions: import, inspect");
  motion->require_subcommand(1);
  imuposer::cli::add_motion_info(*motion);
  imuposer::cli::add_motion_import(*motion);
  imuposer::cli::add_synth(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const imuposer::InputError& e) {
    std::cerr << "imuposer: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "imuposer: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
