// Registration of the `imuposer` subcommands; each lives in its own file.
#pragma once
#include <CLI/CLI.hpp>

namespace imuposer::cli {

void add_body_info(CLI::App& body);
void add_body_generate(CLI::App& body);
void add_body_proportions(CLI::App& body);
void add_body_convert(CLI::App& body);
void add_body_export(CLI::App& body);
void add_snapshot(CLI::App& app);
void add_imgdiff(CLI::App& app);
void add_combos(CLI::App& app);
void add_motion_info(CLI::App& motion);
void add_motion_import(CLI::App& motion);
void add_dataset_import(CLI::App& dataset);
void add_synth(CLI::App& app);
void add_train(CLI::App& app);
void add_predict(CLI::App& app);
void add_eval(CLI::App& app);
void add_model_convert(CLI::App& model);
void add_render(CLI::App& app);
void add_report(CLI::App& app);
void add_figure(CLI::App& app);
void add_demo(CLI::App& app);
CLI::App* add_live(CLI::App& app);
void add_live_replay(CLI::App& live);
void add_live_study(CLI::App& live);
void add_live_placement(CLI::App& live);

}  // namespace imuposer::cli
