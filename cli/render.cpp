// `imuposer render --truth M.npz --pred P.npz --out OUT.mp4|DIR/ [--body FILE] [--combo NAME]
//                  [--title TEXT] [--size WxH] [--view front|side|top] [--second-row VIEW] [--crf N] [--preset P]
//                  [--colour-map MAP] [--error-max M] [--gl auto|osmesa|egl] [--aa MODE] [--space world|root]
//                  [--pred-heading calibrated|as-recorded]`
// A comparison video: ground truth | prediction coloured by per-vertex error, with the overlay of
// report/compositor.h. The truth (any rate) is resampled to the prediction's rate; then both must have
// the same number of frames. --space world (the default when the prediction carries a root translation, as a
// model with root motion writes it) shows each body at its own root (comparison_video.h).
#include <filesystem>
#include <iostream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "image_size.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/figures/comparison_video.h"
#include "imuposer/gl/camera.h"
#include "imuposer/gl/colour_map.h"
#include "imuposer/imu/device_model.h"
#include "imuposer/motion/heading.h"
#include "imuposer/motion/motion.h"
#include "imuposer/motion/prediction_file.h"
#include "imuposer/scoring/root_motion.h"
#include "progress.h"

namespace imuposer::cli {

void add_render(CLI::App& app) {
  auto* cmd = add_command(app, "render");
  struct Args {
    std::string truth, pred, out, body, combo, title, size = "1280x720", view = "front", second_row,
                                                      colour_map = "white-red", gl = "auto", aa = "fxaa",
                                                      preset = "veryfast", space, pred_heading = "calibrated";
    int crf = 20;
    double error_max = 0.5;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("--truth", a->truth, "Ground-truth motion (AMASS-schema .npz, any rate)")->required();
  cmd->add_option(
         "--pred", a->pred,
         "Predicted motion: `imuposer predict` output, or a .npy / .pt from the official model ((N,72), (N,24,3), "
         "(N,24,3,3), (N,216); 25 Hz)")
      ->required();
  cmd->add_option("--out", a->out, "OUT.mp4 (H.264) or a folder for a PNG sequence")->required();
  add_body_option(*cmd, a->body);
  cmd->add_option("--combo", a->combo, "Combination shown in the overlay, e.g. lw_rp_h")->check(combination_check());
  CLI::Option* title = cmd->add_option("--title", a->title, "The sequence's name in the overlay (default: the --truth file's name; \"\": none)");
  add_size_option(*cmd, a->size, "1280x720");
  add_view_option(*cmd, a->view);
  cmd->add_option("--second-row", a->second_row, "A second row from another view (front | side | top)")
      ->check(view_check());
  add_crf_option(*cmd, a->crf);
  add_preset_option(*cmd, a->preset);
  add_colour_map_option(*cmd, a->colour_map);
  add_error_max_option(*cmd, a->error_max);
  add_gl_option(*cmd, a->gl);
  add_aa_option(*cmd, a->aa);
  add_space_option(*cmd, a->space);
  cmd->add_option("--pred-heading", a->pred_heading,
                  "How the truth is framed to meet the prediction: calibrated (turned to face +Z at frame 0, as "
                  "`predict --motion` outputs) or as-recorded")
      ->default_val("calibrated")
      ->check(CLI::IsMember({"calibrated", "as-recorded"}));
  cmd->callback([a, title] {
    ComparisonOptions o;
    parse_size(a->size, o.width, o.height);
    o.view = parse_view(a->view);
    if (!a->second_row.empty()) o.second_row = parse_view(a->second_row);
    o.colour_map = parse_colour_map(a->colour_map);
    if (!(a->error_max > 0)) throw InputError("--error-max must be positive");
    o.error_max_m = a->error_max;
    o.gl = parse_gl_backend(a->gl);
    o.anti_aliasing = parse_anti_aliasing(a->aa);
    check_size_for(o.width, o.height, o.anti_aliasing);
    o.video.crf = a->crf;
    o.video.preset = a->preset;
    if (!a->combo.empty()) parse_location_set(a->combo);  // a clear error for a typo
    o.combination = a->combo;
    o.title = title->count() > 0 ? a->title : std::filesystem::path(a->truth).stem().string();
    const BodyModel body = load_body_or_default(a->body);
    const Motion pred = read_prediction(a->pred);
    const Motion truth =
        resample(framed_as(read_amass_motion(a->truth), parse_heading_mode(a->pred_heading)), pred.fps);
    if (truth.frame_count() != pred.frame_count())
      throw InputError(a->truth + " has " + std::to_string(truth.frame_count()) + " frames at " +
                       std::to_string(pred.fps) + " fps, " + a->pred + " " + std::to_string(pred.frame_count()) +
                       ": not the same sequence?");
    o.world = a->space.empty() ? has_root_translation(pred) : a->space == "world";
    const Progress progress("render", "frames");
    const PoseErrors e =
        write_comparison_video(body, truth, pred, o, a->out, [&](int done, int total) { progress(done, total, done); });
    std::cout << "wrote " << a->out << ": " << truth.frame_count() << " frames at " << pred.fps << " fps; MPJVE "
              << e.mpjve_cm << " cm, MPJPE " << e.mpjpe_cm << " cm\n";
  });
}

}  // namespace imuposer::cli
