// Every command of `imuposer`, once: its name (a path for nested ones, "body info"), the one-line
// description --help shows, and which program runs it. `imuposer` registers its own commands and
// lists the others for --help, handing them to `imuposer-model` (which links libtorch) with exec;
// both take names and descriptions from here, so the two lists cannot drift.
#pragma once
#include <CLI/CLI.hpp>

#include <array>
#include <string_view>

namespace imuposer::cli {

enum class Program { core, model };  // `imuposer` itself, or `imuposer-model`

struct Command {
  std::string_view path;  // "snapshot", "body info"
  std::string_view description;
  Program program;
};

inline constexpr std::array kCommands = {
    Command{"body", "Body models: inspect, generate, convert, proportion, export", Program::core},
    Command{"body info", "Print a body model's sizes, joints, height and IMU sites", Program::core},
    Command{"body generate", "Generate the procedural default body (assets/bodies/default_body.npz)", Program::core},
    Command{"body convert",
            "Convert a MakeHuman folder, a rigged mesh (glTF/FBX/Collada) or SMPL's .pkl into a body model",
            Program::core},
    Command{"body proportions",
            "Another person's build from a body: its segment lengths and girth scaled (what synth --bodies draws)",
            Program::core},
    Command{"body export", "Write a body (optionally posed) as a mesh with vertex colours, for MeshLab or Blender",
            Program::core},
    Command{"snapshot", "Render a body (optionally beside the truth, coloured by error) to a PNG, headless",
            Program::core},
    Command{"imgdiff", "Compare two images within a tolerance (exit 0 same, 1 different, 2 unreadable)", Program::core},
    Command{"combos", "List device arrangements, location combinations and groups", Program::core},
    Command{"motion", "Motions: import, inspect", Program::core},
    Command{"motion info", "Print a motion's frame count, rate and duration", Program::core},
    Command{"motion import", "Import BVH, ASF/AMC or AMASS motion onto SMPL's 24 joints (AMASS-schema .npz)",
            Program::core},
    Command{"dataset", "Datasets researchers hold: import them as motions + recorded IMUs", Program::core},
    Command{"dataset import",
            "Import DIP-IMU, the IMUPoser dataset (.pkl) or the official processed .pt files → motions/ and imu/",
            Program::core},
    Command{"synth", "Synthesize IMU + pose training shards from AMASS-schema motions (split by subject)",
            Program::core},
    Command{"train", "Train the pose model (BiLSTM) on `imuposer synth` shards", Program::model},
    Command{"predict", "Estimate full-body pose from IMUs at 1–3 (or more) of the 5 locations", Program::model},
    Command{"eval", "Score a pose model per location combination (MPJRE, MPJPE, MPJVE, jitter) → results.json",
            Program::model},
    Command{"model", "Pose-model files: convert between .npz and TorchScript", Program::model},
    Command{"model convert", "Convert a model between the .npz model file and TorchScript (by --out's extension)",
            Program::model},
    Command{"render", "Comparison video: ground truth beside the prediction coloured by per-vertex error",
            Program::core},
    Command{"report",
            "Videos for sequences × combinations, results.json, figures and index.html (resumable, shardable)",
            Program::model},
    Command{"figure", "The paper's figures and table from results.json files (SVG, PDF, PNG; Markdown/LaTeX/CSV)",
            Program::core},
    Command{"demo", "The full pipeline on the embedded defaults → a report (index.html)", Program::model},
    Command{"live", "Live mode: the IMUPoser apps' UDP streams in, device tracking, a pose out at 25 Hz",
            Program::model},
    Command{"live replay", "Stream a motion's virtual devices to a live instance over UDP, as the apps would",
            Program::model},
    Command{"live study", "Replay the paper's device-tracking study on virtual devices: per-device accuracy",
            Program::model},
    Command{"live placement", "Train or score the IMU-only pocket-or-hand model for phones without status",
            Program::model},
};

// The table's entry for `path`; std::logic_error for a name missing from the table (a programming error).
inline const Command& command(std::string_view path) {
  for (const Command& c : kCommands)
    if (c.path == path) return c;
  throw std::logic_error("command table: no entry '" + std::string(path) + "'");
}

// The last word of a path: the name CLI11 knows ("info" of "body info").
inline std::string leaf_name(std::string_view path) {
  const auto space = path.rfind(' ');
  return std::string(space == std::string_view::npos ? path : path.substr(space + 1));
}

// Adds the subcommand `path` (its last word) under `parent`, with the table's description.
inline CLI::App* add_command(CLI::App& parent, std::string_view path) {
  return parent.add_subcommand(leaf_name(path), std::string(command(path).description));
}

// Whether `name` (a top-level command) runs in `imuposer-model`.
inline bool runs_in_model_program(std::string_view name) {
  for (const Command& c : kCommands)
    if (c.path == name) return c.program == Program::model;
  return false;
}

}  // namespace imuposer::cli
