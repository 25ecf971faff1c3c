// `imuposer-model`: the commands that run the network (train, predict, eval, model …, report, demo),
// linked with libtorch (command_table.h says which). Users call them as `imuposer train|predict|eval …`,
// which execs this program with the same arguments.
#include "command_table.h"
#include "commands.h"
#include "run_app.h"

int main(int argc, char** argv) {
  CLI::App app{"imuposer: pose-model commands"};
  app.name("imuposer");
  app.require_subcommand(1);
  imuposer::cli::add_train(app);
  imuposer::cli::add_predict(app);
  imuposer::cli::add_eval(app);
  imuposer::cli::add_report(app);
  imuposer::cli::add_demo(app);
  CLI::App* live = imuposer::cli::add_live(app);
  imuposer::cli::add_live_replay(*live);
  imuposer::cli::add_live_study(*live);
  imuposer::cli::add_live_placement(*live);
  CLI::App* model = imuposer::cli::add_command(app, "model");
  model->require_subcommand(1);
  imuposer::cli::add_model_convert(*model);
  return imuposer::cli::run_app(app, argc, argv);
}
