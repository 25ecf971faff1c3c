// `imuposer demo [--out DIR] [--size WxH]`: the main job on the embedded defaults — the procedural
// body, the real motion-capture clips of samples/mocap (HDM05 and CMU people never trained on:
// samples/README.md) and the shipped model: synthesize IMUs, predict every combination, refine,
// score, and write the full report (renderer/report/include/imuposer/report/report.h) to DIR (default
// out/demo). Resumable like `report`.
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "image_size.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/motion/sample_clips.h"
#include "imuposer/report/report.h"
#include "progress.h"

namespace imuposer::cli {

void print_report_summary(const ReportSummary& s, const std::string& out);

void add_demo(CLI::App& app) {
  auto* cmd = add_command(app, "demo");
  auto out = std::make_shared<std::string>("out/demo");
  auto size = std::make_shared<std::string>("640x360");
  cmd->add_option("--out", *out, "Output folder")->default_val("out/demo");
  add_size_option(*cmd, *size, "640x360");
  auto aa = std::make_shared<std::string>("fxaa");
  add_aa_option(*cmd, *aa);
  auto space = std::make_shared<std::string>();
  add_space_option(*cmd, *space);
  cmd->callback([out, size, aa, space] {
    const BodyModel body = load_default_body();
    ReportOptions o;
    o.title = "imuposer demo: motion capture × 24 device-location combinations (shipped model, refined)";
    o.label = "sample clips";
    for (auto& [name, motion] : sample_clips()) o.sequences.push_back({name, std::move(motion), std::nullopt, ""});
    if (o.sequences.empty()) throw InputError("this build has no sample clips (samples/mocap/*.npz)");
    parse_size(*size, o.video.width, o.video.height);
    o.video.anti_aliasing = parse_anti_aliasing(*aa);
    check_size_for(o.video.width, o.video.height, o.video.anti_aliasing);
    o.out_dir = *out;
    o.space = *space;
    const Progress progress("demo", "items");
    const ReportSummary s =
        run_report(body, o, [&](int done, int total, long frames) { progress(done, total, frames); });
    print_report_summary(s, o.out_dir);
  });
}

}  // namespace imuposer::cli
