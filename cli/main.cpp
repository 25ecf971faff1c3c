// `imuposer`: the command-line program (exit codes: run_app.h). The pose-model commands (train,
// predict, eval, model) live in the sibling program `imuposer-model`, which links libtorch; `imuposer` hands
// them over with exec, so the other commands do not pay libtorch's start-up (~0.5 s, ~300 libraries).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "commands.h"
#include "run_app.h"

namespace {

bool is_model_command(std::string_view s) { return s == "train" || s == "predict" || s == "eval" || s == "model" || s == "render" || s == "report" || s == "figure" || s == "demo"; }

int exec_model_program(char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path program = (ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) / "imuposer-model";
  ::execv(program.c_str(), argv);
  std::cerr << "imuposer: error: cannot run " << program.string() << " (" << std::strerror(errno) << "); build it with scripts/setup.sh\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && is_model_command(argv[1])) return exec_model_program(argv);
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
  // Listed for --help; handled by imuposer-model before parsing.
  app.add_subcommand("train", "Train the pose model (BiLSTM) on `imuposer synth` shards");
  app.add_subcommand("predict", "Estimate full-body pose from IMUs at some of the 5 locations");
  app.add_subcommand("eval", "Score a pose model per location combination → results.json");
  app.add_subcommand("model", "Pose-model files: convert between .npz and TorchScript");
  app.add_subcommand("render", "Comparison video: ground truth beside the prediction coloured by per-vertex error");
  app.add_subcommand("report", "Videos for sequences × combinations, results.json, figures and index.html (resumable, shardable)");
  app.add_subcommand("figure", "The paper's figures and table from results.json files");
  app.add_subcommand("demo", "The full pipeline on the embedded defaults → a report (index.html)");
  return imuposer::cli::run_app(app, argc, argv);
}
