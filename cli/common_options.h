// Options several commands share, declared once so each reads the same in every --help.
#pragma once
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "imuposer/core/shard.h"
#include <string>
#include <system_error>
#include <vector>

#include "image_size.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/gl/camera.h"
#include "imuposer/gl/colour_map.h"
#include "imuposer/gl/gl_context.h"
#include "imuposer/imu/device_model.h"

namespace imuposer::cli {

// --body FILE: the body model (SMPL/SMPL-H .npz or one `body convert` wrote); empty = embedded.
inline CLI::Option* add_body_option(CLI::App& cmd, std::string& path) {
  return cmd.add_option("--body", path,
                        "Body model .npz (SMPL, SMPL-H or `body convert` output) or the official SMPL .pkl; default: "
                        "the embedded procedural body");
}

// --model FILE: a model file (or, where `torchscript`, a TorchScript module too); empty = the shipped model.
inline CLI::Option* add_model_option(CLI::App& cmd, std::string& path, bool torchscript = false) {
  return cmd.add_option("--model", path,
                        torchscript ? "Model file or TorchScript module (default: the shipped model)"
                                    : "Model file (default: the shipped model)");
}

// A CLI11 check from a library parser: its InputError is the usage error's message (exit 2).
template <typename Parse>
CLI::Validator parsed_by(Parse parse, const std::string& description) {
  return CLI::Validator(
      [parse](std::string& v) -> std::string {
        try {
          parse(v);
          return "";
        } catch (const InputError& e) {
          std::string m = e.what();
          return m.substr(std::min(m.find_first_not_of(' '), m.size()));
        }
      },
      description);
}

// A combination name (lw_rp_h, …; device_model.h's parse_location_set).
inline CLI::Validator combination_check() {
  return parsed_by([](const std::string& v) { parse_location_set(v); }, "COMBINATION");
}

// Each name of a --combos list is a combination (a usage error otherwise; a name listed twice is the
// list's problem, parse_combination_list's InputError, exit 1).
inline void check_combination_names(const std::vector<std::string>& names, const std::string& flag) {
  for (const std::string& n : names)
    if (n != "all") try {
        parse_location_set(n);
      } catch (const InputError& e) {
        throw CLI::ValidationError(flag, e.what());
      }
}

// --size WIDTHxHEIGHT (16–8192 each; parsed by renderer parse_image_size). `note` is appended in brackets.
inline CLI::Option* add_size_option(CLI::App& cmd, std::string& size, const std::string& default_size,
                                    const std::string& note = "") {
  return cmd
      .add_option("--size", size, "Image size WIDTHxHEIGHT, 16–8192 each" + (note.empty() ? "" : " (" + note + ")"))
      ->default_val(default_size)
      ->check(parsed_by(
          [](const std::string& v) {
            int w = 0, h = 0;
            parse_image_size(v, "", w, h);  // CLI11 names the flag
          },
          "WxH"));
}

// --crf N: the H.264 quality of MP4 output.
inline CLI::Option* add_crf_option(CLI::App& cmd, int& crf, const std::string& note = "") {
  return cmd.add_option("--crf", crf, "x264 quality, 0–51, lower is better" + (note.empty() ? "" : " (" + note + ")"))
      ->default_val(20);
}

// The renderer's options that `render` and `snapshot` share, with one wording each.
// Words outside each list are usage errors (exit 2), checked while parsing, in the library's words.
inline CLI::Validator view_check() {
  return parsed_by([](const std::string& v) { parse_view(v); }, "VIEW");
}
inline void add_view_option(CLI::App& cmd, std::string& view) {
  cmd.add_option("--view", view, "Camera: front | side | top")->default_val("front")->check(view_check());
}
inline void add_gl_option(CLI::App& cmd, std::string& gl) {
  cmd.add_option("--gl", gl, "GL context: auto | osmesa | egl")
      ->default_val("auto")
      ->check(parsed_by([](const std::string& v) { parse_gl_backend(v); }, "GL"));
}
inline void add_aa_option(CLI::App& cmd, std::string& aa) {
  cmd.add_option("--aa", aa, "Anti-aliasing: fxaa | msaa4 | ssaa2 | none")
      ->default_val("fxaa")
      ->check(parsed_by([](const std::string& v) { parse_anti_aliasing(v); }, "AA"));
}
// --space world|root (issue 31): bodies at their own roots, or root-centred; "" when not given (the caller's default).
inline void add_space_option(CLI::App& cmd, std::string& space) {
  cmd.add_option("--space", space,
                 "world: each body at its own root, the camera following the truth, a top-view path inset | root: "
                 "both root-centred (default: world when the prediction carries a root translation)")
      ->check(CLI::IsMember({"world", "root"}));
}
inline void add_colour_map_option(CLI::App& cmd, std::string& colour_map) {
  cmd.add_option("--colour-map", colour_map, "Error colours: white-red (the paper's) | viridis | turbo")
      ->default_val("white-red")
      ->check(parsed_by([](const std::string& v) { parse_colour_map(v); }, "MAP"));
}
// --preset P: x264's presets.
inline void add_preset_option(CLI::App& cmd, std::string& preset, const std::string& note = "") {
  cmd.add_option("--preset", preset, "x264 preset, ultrafast … veryslow" + (note.empty() ? "" : " (" + note + ")"))
      ->default_val("veryfast")
      ->check(CLI::IsMember({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower",
                             "veryslow", "placebo"}));
}

// The whole of `text` as a finite number (std::nullopt for "", "3x", "nan", "inf", out of double's range).
inline std::optional<double> parse_finite(const std::string& text) {
  double x = 0;
  std::size_t used = 0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

// A finite number in [lo, hi] (CLI11's Range lets NaN and, with an infinite bound, inf through).
inline CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& v) -> std::string {
        const std::optional<double> x = parse_finite(v);
        if (!x || *x < lo || *x > hi) {
          std::ostringstream s;
          s << "'" << v << "' is not a number in [" << lo << ", " << hi << "]";
          return s.str();
        }
        return "";
      },
      "NUMBER");
}

inline void add_error_max_option(CLI::App& cmd, double& error_max) {
  cmd.add_option("--error-max", error_max, "Error at the top of the colour map, metres")
      ->default_val(0.5)
      ->check(finite_range(1e-6, 1e6));
}

// --seed N: an integer 0 … 2^64 − 1 (CLI11 alone reads "-1" into an unsigned seed as 2^64 − 1, and
// wraps larger values).
template <typename Seed>
CLI::Option* add_seed_option(CLI::App& cmd, Seed& seed, const std::string& what) {
  const CLI::Validator in_range(
      [](std::string& v) {
        unsigned long long n = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
        if (v.empty() || v[0] == '-' || v[0] == '+' || ec != std::errc() || end != v.data() + v.size() ||
            n > static_cast<unsigned long long>(std::numeric_limits<Seed>::max()))
          return "expected an integer 0 to " + std::to_string(std::numeric_limits<Seed>::max()) + ", got " + v;
        return std::string();
      },
      "");
  return cmd.add_option("--seed", seed, what)->default_val(0)->check(in_range);
}

// Before the work: `path` (given as `flag`) can be written — through a symlink, the file it names:
// that file's folder exists and it is not a folder itself (nor a symlink loop). A standard stream, a
// FIFO or a character device passes when `streams_ok` (outputs written with write_text_file: JSON,
// PNG, …) and is refused otherwise (npz, MP4, meshes). InputError naming both otherwise. (An empty
// `--out` never gets here: run_app refuses it for every command as a usage error.)
inline void check_output_file(const std::string& path, const std::string& flag, bool streams_ok = true) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (streams_ok && written_directly(path)) return;
  std::string target;
  try {
    target = output_target(path);
  } catch (const InputError& e) {
    throw InputError(flag + " " + e.what());
  }
  const fs::path parent = fs::path(target).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(flag + " " + path + ": " + parent.string() +
                     (fs::exists(parent, ec) ? " is not a folder" : ": no such folder"));
  if (fs::is_directory(target, ec)) throw InputError(flag + " " + path + ": is a folder (give a file name)");
}

// `--shard K/N` (core/shard.h), checked as a usage error; `what`: what the share is of and what completes it.
inline CLI::Option* add_shard_option(CLI::App& cmd, std::string& value, const std::string& what) {
  return cmd.add_option("--shard", value, "K/N: " + what)
      ->check(parsed_by(
          [](const std::string& v) {
            int k = 0, n = 0;
            parse_shard(v, k, n);
          },
          "K/N"));
}

}  // namespace imuposer::cli
