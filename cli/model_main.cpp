// `imuposer-model`: the pose-model commands (train, predict, eval, model …, render, report, figure, demo), linked with libtorch. Users call
// them as `imuposer train|predict|eval …`, which execs this program with the same arguments.
#include "commands.h"
#include "run_app.h"

int main(int argc, char** argv) {
  CLI::App app{"imuposer: pose-model commands"};
  app.name("imuposer");
  app.require_subcommand(1);
  imuposer::cli::add_train(app);
  imuposer::cli::add_predict(app);
  imuposer::cli::add_eval(app);
  imuposer::cli::add_render(app);
  imuposer::cli::add_report(app);
  imuposer::cli::add_figure(app);
  imuposer::cli::add_demo(app);
  CLI::App* model = app.add_subcommand("model", "Pose-model files: convert");
  model->require_subcommand(1);
  imuposer::cli::add_model_convert(*model);
  return imuposer::cli::run_app(app, argc, argv);
}
