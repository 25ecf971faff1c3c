// `imuposer motion import IN --out OUT [--map NAME|FILE] [--asf FILE] [--fps F] [--resample F] [--float32] [--rest
// MODE]
//                          [--up y|z] [--units U] [--body FILE] [--json]`
// IN a file (.bvh, .amc, .npz) → OUT an AMASS-schema .npz. IN a folder → every motion file below it
// (sorted) → OUT/SUBJECT/NAME.npz, so that `imuposer synth --motions OUT` splits by subject; a file
// that fails is reported in one line and skipped, and the command exits 1 after the rest are done.
#include "imuposer/motion/motion_import.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "flag_names.h"
#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/motion/motion.h"
#include "imuposer/motion/retarget_map.h"
#include "progress.h"

namespace imuposer::cli {
namespace fs = std::filesystem;

namespace {

double parse_units(const std::string& text) {
  if (text.empty()) return 0;
  if (text == "m") return 1;
  if (text == "dm") return 0.1;
  if (text == "cm") return 0.01;
  if (text == "mm") return 0.001;
  if (text == "in") return 0.0254;
  if (const std::optional<double> v = parse_finite(text); v && *v > 0) return *v;
  throw InputError(text + ": expected m, dm, cm, mm, in or metres per file unit (> 0)");
}

bool is_motion_file(const fs::path& p) {
  const std::string e = lower_extension(p);
  return e == ".bvh" || e == ".amc" || e == ".npz";
}

nlohmann::ordered_json describe(const std::string& in, const std::string& out, const Motion& m,
                                const MotionImportReport& r) {
  nlohmann::ordered_json j;
  j["input"] = in;
  j["output"] = out;
  j["format"] = r.format;
  j["frames"] = m.frame_count();
  j["fps"] = m.fps;
  j["seconds"] = m.seconds();
  if (r.format != "amass") {
    j["map"] = r.retarget.map;
    j["rest"] = r.retarget.rest;
    j["up"] = std::string(1, r.retarget.up);
    j["metres_per_unit"] = r.retarget.metres_per_unit;
    j["translation_scale"] = r.retarget.translation_scale;
    j["dropped_rest_frame"] = r.retarget.dropped_rest_frame;
    j["filled_frames"] = r.retarget.filled_frames;
    j["trimmed_frames"] = r.retarget.trimmed_frames;
    j["pelvis_offset_deg"] = r.retarget.pelvis_offset_deg;
  }
  return j;
}

}  // namespace

void add_motion_import(CLI::App& motion) {
  auto* cmd = add_command(motion, "motion import");
  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>();
  auto body_path = std::make_shared<std::string>(), rest = std::make_shared<std::string>("auto");
  auto up = std::make_shared<std::string>(), units = std::make_shared<std::string>();
  auto o = std::make_shared<MotionImportOptions>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("IN", *in, "Motion file (.bvh, .amc, .npz) or a folder of them")->required();
  cmd->add_option("--out", *out, "Output .npz (a folder when IN is a folder)")->required();
  std::string shipped;
  for (const std::string& name : shipped_retarget_map_names()) shipped += (shipped.empty() ? "" : ", ") + name;
  cmd->add_option("--map", o->map, "Joint map: a shipped name (" + shipped + ") or a JSON file; default: detected");
  cmd->add_option("--asf", o->asf, "ASF skeleton of an .amc (default: found beside it)");
  auto* fps = cmd->add_option("--fps", o->fps, "Frame rate of .amc files (default: HDM05's name suffix, else 120)");
  cmd->add_option("--rest", *rest, "Rest reference: auto, first-frame, zero-pose or none")->default_val("auto");
  cmd->add_option("--up", *up, "Up axis of the source: y or z (default: detected)");
  cmd->add_option("--units", *units, "Length unit of a BVH: m, dm, cm, mm, in or metres per unit (default: detected)")
      ->check(parsed_by([](const std::string& v) { parse_units(v); }, "UNIT"));
  auto resample_fps = std::make_shared<double>(0);
  auto float32 = std::make_shared<bool>(false);
  auto* resample_option =
      cmd->add_option("--resample", *resample_fps, "Resample the imported motion to this frame rate (default: keep)");
  cmd->add_flag("--float32", *float32, "Store the arrays as float32 (half the size)");
  add_body_option(*cmd, *body_path);
  cmd->add_flag("--json", *json, "Print what was imported as JSON");
  cmd->callback([=] {
    o->retarget.rest = parse_retarget_rest(*rest);
    if (!up->empty() && *up != "y" && *up != "z") throw InputError("--up " + *up + ": expected y or z");
    o->retarget.up = up->empty() ? 0 : (*up)[0];
    o->retarget.metres_per_unit = parse_units(*units);
    if (fps->count() > 0) check_frame_rate(o->fps, "--fps " + fps->as<std::string>());
    if (resample_option->count() > 0)
      check_frame_rate(*resample_fps, "--resample " + resample_option->as<std::string>());
    // The imported motion as written: resampled and stored as asked.
    auto write = [=](const Motion& m, const std::string& path) {
      const Motion out_motion = *resample_fps > 0 ? resample(m, *resample_fps) : m;
      write_amass_motion(out_motion, path, *float32);
      return out_motion;
    };
    const BodyModel body = load_body_or_default(*body_path);

    if (!fs::is_directory(*in)) {
      MotionImportReport report;
      const Motion imported = import_motion(*in, body, *o, &report);
      if (fs::is_directory(*out)) throw InputError("--out " + *out + ": is a folder; give a .npz file name");
      if (!fs::path(*out).parent_path().empty() && !fs::is_directory(fs::path(*out).parent_path()))
        throw InputError("--out " + *out + ": folder " + fs::path(*out).parent_path().string() + " does not exist");
      const Motion m = write(imported, *out);
      const auto j = describe(*in, *out, m, report);
      if (*json)
        std::cout << j.dump(2) << "\n";
      else
        std::cout << "wrote " << *out << ": " << m.frame_count() << " frames at " << m.fps << " fps (" << report.format
                  << (report.format == "amass" ? "" : ", map " + report.retarget.map + ", rest " + report.retarget.rest)
                  << ")\n";
      return;
    }

    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(*in))
      if (e.is_regular_file() && is_motion_file(e.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(*in + ": no .bvh, .amc or .npz files below this folder");
    if (fs::exists(*out) && !fs::is_directory(*out)) throw InputError("--out " + *out + ": exists and is not a folder");
    std::error_code ec;
    fs::create_directories(*out, ec);
    if (ec || !fs::is_directory(*out)) throw InputError("--out " + *out + ": cannot create this folder");
    const Progress progress("motion import", "files");
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    int failed = 0;
    long frames = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const std::string path = files[i].string();
      try {
        MotionImportReport report;
        const fs::path target = fs::path(*out) / motion_subject(path) / (files[i].stem().string() + ".npz");
        fs::create_directories(target.parent_path());
        const Motion m = write(import_motion(path, body, *o, &report), target.string());
        all.push_back(describe(path, target.string(), m, report));
        frames += m.frame_count();
      } catch (const InputError& e) {
        std::cerr << "error: " << user_message(e) << " (skipped)\n";
        ++failed;
      }
      progress(static_cast<int>(i + 1), static_cast<int>(files.size()), frames);
    }
    if (*json)
      std::cout << all.dump(2) << "\n";
    else
      std::cout << "imported " << files.size() - failed << " of " << files.size() << " files into " << *out << "\n";
    if (failed)
      throw InputError(std::to_string(failed) + " of " + std::to_string(files.size()) +
                       " files could not be imported (see above)");
  });
}

}  // namespace imuposer::cli
