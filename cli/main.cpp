// `imuposer`: the command-line program (exit codes: run_app.h). The commands that run the network
// (command_table.h: train, predict, eval, model, report, demo) live in the sibling program
// `imuposer-model`, which links libtorch; `imuposer` hands them over with exec, so the other commands
// (render and figure included) do not pay libtorch's start-up (~0.5 s, ~300 libraries).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "command_table.h"
#include "commands.h"
#include "run_app.h"

namespace {

int exec_model_program(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path program =
      (ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) / "imuposer-model";
  ::execv(program.c_str(), argv);
  std::cerr << "imuposer: error: cannot run " << program.string() << " (" << std::strerror(errno)
            << "); build it with scripts/setup.sh\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && imuposer::cli::runs_in_model_program(argv[1])) return exec_model_program(argv);
  CLI::App app{"imuposer: full-body pose from the IMUs in phones, watches and earbuds (IMUPoser, CHI 2023)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("imuposer 0.1.0"));
  using imuposer::cli::add_command;
  CLI::App* body = add_command(app, "body");
  body->require_subcommand(1);
  imuposer::cli::add_body_info(*body);
  imuposer::cli::add_body_generate(*body);
  imuposer::cli::add_body_convert(*body);
  imuposer::cli::add_body_proportions(*body);
  imuposer::cli::add_body_export(*body);
  imuposer::cli::add_snapshot(app);
  imuposer::cli::add_imgdiff(app);
  imuposer::cli::add_combos(app);
  CLI::App* motion = add_command(app, "motion");
  motion->require_subcommand(1);
  imuposer::cli::add_motion_info(*motion);
  imuposer::cli::add_motion_import(*motion);
  CLI::App* dataset = add_command(app, "dataset");
  dataset->require_subcommand(1);
  imuposer::cli::add_dataset_import(*dataset);
  imuposer::cli::add_synth(app);
  imuposer::cli::add_render(app);
  imuposer::cli::add_figure(app);
  // Listed for --help; handled by imuposer-model before parsing.
  for (const imuposer::cli::Command& c : imuposer::cli::kCommands)
    if (c.program == imuposer::cli::Program::model && c.path.find(' ') == std::string_view::npos)
      add_command(app, c.path);
  return imuposer::cli::run_app(app, argc, argv);
}
