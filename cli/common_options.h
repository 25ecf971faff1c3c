// Options several commands share, declared once so each reads the same in every --help.
#pragma once
#include <CLI/CLI.hpp>

#include <charconv>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>

#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"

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

// --size WIDTHxHEIGHT (16–8192 each; parsed by renderer parse_image_size). `note` is appended in brackets.
inline CLI::Option* add_size_option(CLI::App& cmd, std::string& size, const std::string& default_size,
                                    const std::string& note = "") {
  return cmd
      .add_option("--size", size, "Image size WIDTHxHEIGHT, 16–8192 each" + (note.empty() ? "" : " (" + note + ")"))
      ->default_val(default_size);
}

// --crf N: the H.264 quality of MP4 output.
inline CLI::Option* add_crf_option(CLI::App& cmd, int& crf, const std::string& note = "") {
  return cmd.add_option("--crf", crf, "x264 quality, 0–51, lower is better" + (note.empty() ? "" : " (" + note + ")"))
      ->default_val(20);
}

// The renderer's options that `render` and `snapshot` share, with one wording each.
inline void add_view_option(CLI::App& cmd, std::string& view) {
  cmd.add_option("--view", view, "Camera: front | side | top")->default_val("front");
}
inline void add_gl_option(CLI::App& cmd, std::string& gl) {
  cmd.add_option("--gl", gl, "GL context: auto | osmesa | egl")->default_val("auto");
}
inline void add_aa_option(CLI::App& cmd, std::string& aa) {
  cmd.add_option("--aa", aa, "Anti-aliasing: fxaa | msaa4 | ssaa2 | none")->default_val("fxaa");
}
inline void add_colour_map_option(CLI::App& cmd, std::string& colour_map) {
  cmd.add_option("--colour-map", colour_map, "Error colours: white-red (the paper's) | viridis | turbo")
      ->default_val("white-red");
}
inline void add_error_max_option(CLI::App& cmd, double& error_max) {
  cmd.add_option("--error-max", error_max, "Error at the top of the colour map, metres")->default_val(1.0);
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
// PNG, …) and is refused otherwise (npz, MP4, meshes). InputError naming both otherwise.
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
    throw InputError(flag + " " + path + ": no such folder " + parent.string());
  if (fs::is_directory(target, ec)) throw InputError(flag + " " + path + ": is a folder (give a file name)");
}

}  // namespace imuposer::cli
