// `imuposer report SPEC.json [--out DIR] [--shard K/N]`, or flags for the common case:
// `imuposer report --motions DIR|FILE... [--imu DIR] --out DIR [--combos all|lw,...] [--model FILE] [--no-refine]
// [--online] [--method NAME=model[:FILE]|predictions:DIR|mean-pose:DIR]... [--difference A,B]
//                  [--size WxH] [--crf N] [--preset P] [--second-row VIEW] [--shard K/N]`
// See imuposer/report/report.h for the outputs, resuming and sharding.
#include "imuposer/report/report.h"
#include "imuposer/report/regression_images.h"

#include <filesystem>
#include <map>
#include <optional>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "flag_names.h"
#include "image_size.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/scoring/regression_gate.h"
#include "imuposer/scoring/results.h"
#include "progress.h"

namespace imuposer::cli {

namespace fs = std::filesystem;

void print_report_summary(const ReportSummary& s, const std::string& out) {
  std::cout << "report " << out << ": " << s.items << " items in this run, " << s.rendered << " rendered, " << s.skipped
            << " already done"
            << (s.busy ? ", " + std::to_string(s.busy) + " being rendered by another run" : std::string()) << "; "
            << (s.complete ? "complete — open " + (fs::path(out) / "index.html").string()
                           : std::string(s.busy ? "the other run writes the summary when it finishes"
                                                : "other shards still to finish"))
            << "\n";
}

void add_report(CLI::App& app) {
  auto* cmd = add_command(app, "report");
  struct Args {
    std::string spec, out, model, combos = "all", size = "1280x720", preset = "veryfast", aa = "fxaa", second_row,
                                  space, shard = "1/1", body, imu, baseline, max_regression = "5%", difference,
                                  pred_heading = "calibrated";
    std::vector<std::string> motions, methods;
    double pred_fps = 25;
    int crf = 20;
    bool no_refine = false, online = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("spec", a->spec, "Report spec (JSON; report/report.h)");
  cmd->add_option("--motions", a->motions, "Ground-truth motions (.npz files or folders of them), instead of a spec");
  cmd->add_option(
      "--imu", a->imu,
      "Recorded IMUs (`dataset import` output: the layout of the --motions folder) instead of virtual ones");
  cmd->add_option("--out", a->out, "Output folder (overrides the spec's)");
  cmd->add_option("--combos", a->combos, "all | lw,lw_rp_h,… (given with a spec: overrides its \"combinations\")")->default_val("all");
  add_model_option(*cmd, a->model, /*torchscript=*/true);
  cmd->add_flag("--no-refine", a->no_refine, "Skip joint-rotation refinement (overrides a spec's \"refine\")");
  cmd->add_flag("--online", a->online,
                "Each frame from its 125-frame window's end, as the live system (overrides a spec's \"online\"; default offline)");
  add_size_option(*cmd, a->size, "1280x720", "given with a spec: overrides its \"size\"");
  add_crf_option(*cmd, a->crf, "given with a spec: overrides its \"crf\"");
  add_preset_option(*cmd, a->preset, "given with a spec: overrides its \"preset\"");
  add_aa_option(*cmd, a->aa);
  add_space_option(*cmd, a->space);
  cmd->add_option("--second-row", a->second_row, "A second row from another view (overrides a spec's \"second_row\")")
      ->check(view_check());
  add_shard_option(*cmd, a->shard, "this run's share of the items (cluster job arrays)")->default_val("1/1");
  add_body_option(*cmd, a->body);
  auto* method_opt =
      cmd->add_option("--method", a->methods,
                      "A method to show and score, up to 4 side by side (repeat the flag): NAME=model[:FILE] (the "
                      "shipped model, or a model file / TorchScript module), NAME=predictions:DIR (another tool's "
                      "DIR/SEQ/COMBO.npz|npy|pt), NAME=mean-pose:TRAIN_DIR (the mean-pose baseline); overrides a "
                      "spec's \"methods\"; default: the --model")
          ->check(parsed_by([](const std::string& v) { parse_report_method(v); }, "NAME=KIND[:PATH]"));
  cmd->add_option("--difference", a->difference,
                  "A,B: a difference panel in every video, B's per-vertex error minus A's (blue where B is better)");
  cmd->add_option("--pred-fps", a->pred_fps, "Frame rate of the --method predictions' .npy/.pt files")
      ->default_val(25)
      ->check(finite_range(1, 1000))
      ->needs(method_opt);
  cmd->add_option("--pred-heading", a->pred_heading,
                  "How the truth was framed for the --method predictions: calibrated (facing +Z at frame 0, as "
                  "`predict --motion` outputs) or as-recorded")
      ->default_val("calibrated")
      ->check(CLI::IsMember({"calibrated", "as-recorded"}))
      ->needs(method_opt);
  auto* baseline_opt = cmd->add_option(
      "--baseline", a->baseline,
      "A regression gate for CI: compare this report's results with BASELINE_REPORT_DIR/results.json per "
      "combination, write regressions.md/.json, exit 3 when a metric got worse past --max-regression");
  cmd->add_option("--max-regression", a->max_regression,
                  "With --baseline: the rise that counts as a regression, N% (any metric) or Ncm (MPJVE, MPJPE)")
      ->default_val("5%")
      ->check(parsed_by([](const std::string& v) { parse_regression_threshold(v); }, "N%|Ncm"))
      ->needs(baseline_opt);
  cmd->callback([a, cmd] {
    std::optional<EvalResults> baseline;  // read before any work: a wrong folder fails at once
    if (!a->baseline.empty()) {
      const std::string file = (fs::path(a->baseline) / "results.json").string();
      baseline = parse_results_json(read_text_file(file, "baseline results"), file);
    }
    const BodyModel body = load_body_or_default(a->body);
    ReportOptions o;
    if (!a->spec.empty()) {
      if (!a->motions.empty()) throw CLI::ValidationError("--motions", "give a spec or --motions, not both");
      if (!a->imu.empty()) throw CLI::ValidationError("--imu", "goes with --motions (a spec names its IMUs itself)");
      o = read_report_spec(a->spec, body);
    } else {
      if (a->motions.empty()) throw CLI::ValidationError("SPEC", "give a report spec (SPEC.json) or --motions");
      for (const std::string& m : a->motions) {
        if (fs::is_directory(m)) {
          for (ReportSequence& s : sequences_from_folder(m, a->imu)) o.sequences.push_back(std::move(s));
        } else if (fs::is_regular_file(m)) {
          if (!a->imu.empty())
            throw CLI::ValidationError("--imu", "DIR goes with --motions DIR (folders of the same layout)");
          o.sequences.push_back({fs::path(m).stem().string(), read_amass_motion(m), std::nullopt, "", ""});
        } else {
          throw InputError("--motions " + m + ": no such file or folder");
        }
      }
    }
    // With --motions the flags (or their defaults) set these; with a spec, a flag given overrides the
    // spec's key, as --out and --model do.
    const bool all_flags = a->spec.empty();
    const auto given = [&](const char* flag) { return all_flags || cmd->count(flag) > 0; };
    if (given("--combos")) {
      if (a->combos == "all") {
        o.combinations = supported_combinations();
      } else {
        std::vector<std::string> names;
        std::stringstream list(a->combos);
        for (std::string c; std::getline(list, c, ',');) names.push_back(c);
        check_combination_names(names, "--combos");
        o.combinations = parse_combination_list(names, "--combos");
      }
    }
    if (given("--no-refine")) o.refine = !a->no_refine;
    if (given("--online")) o.online = a->online;
    if (given("--size")) parse_size(a->size, o.video.width, o.video.height);
    if (given("--crf")) o.video.video.crf = a->crf;
    if (given("--preset")) o.video.video.preset = a->preset;
    if (given("--aa")) o.video.anti_aliasing = parse_anti_aliasing(a->aa);
    if (!a->second_row.empty()) o.video.second_row = parse_view(a->second_row);
    o.space = a->space;
    check_size_for(o.video.width, o.video.height, o.video.anti_aliasing);
    if (!a->out.empty()) o.out_dir = a->out;
    if (o.out_dir.empty()) throw CLI::RequiredError("--out (the spec names no \"out\")");
    if (!a->model.empty() && !o.methods.empty() && a->methods.empty())
      throw CLI::ValidationError("--model", "the spec names its \"methods\" (give methods with --method NAME=model:FILE)");
    if (!a->model.empty()) o.model = a->model;
    if (!a->methods.empty()) {
      if (!a->model.empty()) throw CLI::ValidationError("--model", "give --model or --method NAME=model:FILE, not both");
      o.methods.clear();
      for (const std::string& text : a->methods) {
        ReportMethod m = parse_report_method(text);
        m.prediction_fps = a->pred_fps;
        m.prediction_heading = parse_heading_mode(a->pred_heading);
        o.methods.push_back(std::move(m));
      }
    }
    if (!a->difference.empty()) {
      const std::size_t comma = a->difference.find(',');
      if (comma == std::string::npos || a->difference.find(',', comma + 1) != std::string::npos)
        throw CLI::ValidationError("--difference", "'" + a->difference + "': expected A,B (two method names)");
      o.difference = std::make_pair(a->difference.substr(0, comma), a->difference.substr(comma + 1));
    }
    try {  // from flags: a usage error (exit 2); from a spec: bad input naming it (exit 1)
      check_report_methods(o);
    } catch (const OptionError& e) {
      const bool from_flags = e.option() == "method" ? !a->methods.empty() : !a->difference.empty();
      const std::string flag = flag_for(e.option()), text = e.message_with(flag);
      if (from_flags)
        throw CLI::ValidationError(flag, text.rfind(flag + ": ", 0) == 0 ? text.substr(flag.size() + 2) : text);
      throw InputError(a->spec + ": " + e.message_with(e.option() == "method" ? "methods" : "difference"));
    }
    parse_shard(a->shard, o.shard, o.shards);
    const Progress progress("report", "items");
    const ReportSummary s =
        run_report(body, o, [&](int done, int total, long frames) { progress(done, total, frames); });
    print_report_summary(s, o.out_dir);
    if (baseline && s.complete) {
      const std::string file = (fs::path(o.out_dir) / "results.json").string();
      const RegressionReport g = compare_results(
          *baseline, parse_results_json(read_text_file(file, "results"), file), parse_regression_threshold(a->max_regression));
      write_regression_report(g, a->baseline, o.out_dir);  // first: the images below are best-effort
      try {
        const std::map<std::string, std::string> images = write_regression_images(body, o, g, a->baseline);
        if (!images.empty()) write_regression_report(g, a->baseline, o.out_dir, images);
      } catch (const InputError& e) {
        std::cerr << "imuposer: warning: regressions: no worst-frame images (" << e.what() << ")\n";
      }
      std::cout << "regressions against " << a->baseline << ": " << g.regressed << " of " << g.combinations.size()
                << " combinations past " << threshold_name(g.threshold) << " (" << (fs::path(o.out_dir) / "regressions.md").string()
                << ")\n";
      if (g.regressed > 0) throw CLI::RuntimeError(3);
    } else if (baseline) {
      std::cout << "regressions: checked by the run that completes the report\n";
    }
  });
}

}  // namespace imuposer::cli
