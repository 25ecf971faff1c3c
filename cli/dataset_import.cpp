// `imuposer dataset import dip PATH --out DIR [--json]`
// PATH: the DIP-IMU folder (subject folders s_01 … s_10 of per-sequence .pkl files) or one .pkl.
// → DIR/motions/SUBJECT/NAME.npz (AMASS schema, the ground truth at 60 Hz; `synth`, `eval` and
// `report` read this tree by subject) and DIR/imu/SUBJECT/NAME.npz (the recorded IMUs of lw rw lp rp h,
// imu/imu_file.h, 60 Hz; `predict --imu` resamples them to 25 Hz). Everything is written under a
// staging folder first and moved into place only when every file has been read: a bad file is one
// line naming it, exit 1, and nothing in DIR changes. Sequences left with NaN are skipped and listed.
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>

#include "command_table.h"
#include "commands.h"
#include "imuposer/core/error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/dip_imu.h"
#include "imuposer/imu/imu_file.h"

namespace imuposer::cli {
namespace fs = std::filesystem;

namespace {

struct Source {
  fs::path file;
  std::string subject, name;
};

std::vector<Source> dip_sources(const fs::path& in) {
  std::error_code ec;
  if (fs::is_regular_file(in, ec)) return {{in, in.parent_path().filename().string(), in.stem().string()}};
  if (!fs::is_directory(in, ec)) throw InputError(in.string() + ": no such file or folder");
  std::vector<Source> out;
  for (auto it = fs::recursive_directory_iterator(in, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file() || it->path().extension() != ".pkl") continue;
    // SUBJECT/…/NAME.pkl → subject SUBJECT, name …/NAME; a file directly in PATH: subject PATH's name.
    const fs::path rel = fs::relative(it->path(), in);
    if (!rel.has_parent_path()) {
      out.push_back({it->path(), in.filename().string(), rel.stem().string()});
      continue;
    }
    fs::path rest;
    for (auto part = std::next(rel.begin()); part != rel.end(); ++part) rest /= *part;
    out.push_back({it->path(), rel.begin()->string(), (rest.parent_path() / rest.stem()).string()});
  }
  if (ec) throw InputError(in.string() + ": cannot list (" + ec.message() + ")");
  if (out.empty()) throw InputError(in.string() + ": no .pkl files (expected DIP-IMU's s_01 … s_10 folders)");
  std::sort(out.begin(), out.end(), [](const Source& a, const Source& b) { return a.file < b.file; });
  return out;
}

// Moves every file below `from` to the same place below `to` (replacing), then removes `from`.
void move_tree(const fs::path& from, const fs::path& to) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(from))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const fs::path dest = to / fs::relative(f, from);
    fs::create_directories(dest.parent_path());
    rename_into_place(f.string(), dest.string());
  }
}

}  // namespace

void add_dataset_import(CLI::App& dataset) {
  auto* cmd = add_command(dataset, "dataset import");
  struct Args {
    std::string format, in, out;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("FORMAT", a->format, "dip (DIP-IMU's per-sequence .pkl files)")->required();
  cmd->add_option("PATH", a->in, "The dataset's folder (or one file)")->required();
  cmd->add_option("--out", a->out, "Output folder: motions/SUBJECT/NAME.npz and imu/SUBJECT/NAME.npz")->required();
  cmd->add_flag("--json", a->json, "Print a JSON summary (sequences, frames, subjects, skipped and why)");
  cmd->callback([a] {
    if (a->format != "dip")
      throw InputError("unknown dataset format '" + a->format +
                       "' (expected dip; the IMUPoser dataset and the official processed .pt files are not read yet)");
    const std::vector<Source> sources = dip_sources(a->in);
    ensure_directory(a->out);
    const fs::path staging = fs::path(a->out) / (".dataset-import-" + std::to_string(::getpid()));
    fs::remove_all(staging);
    nlohmann::ordered_json summary;
    summary["format"] = a->format;
    summary["input"] = a->in;
    summary["output"] = a->out;
    summary["skipped"] = nlohmann::ordered_json::array();
    std::map<std::string, int> subjects;
    long frames = 0;
    int sequences = 0;
    try {
      for (const Source& s : sources) {
        std::string why;
        const auto seq = read_dip_imu_sequence(s.file.string(), why);
        if (!seq) {
          summary["skipped"].push_back({{"file", s.file.string()}, {"reason", why}});
          if (!a->json) std::cerr << "imuposer: skipped " << s.file.string() << ": " << why << "\n";
          continue;
        }
        const fs::path rel = fs::path(s.subject) / (s.name + ".npz");
        fs::create_directories((staging / "motions" / rel).parent_path());
        fs::create_directories((staging / "imu" / rel).parent_path());
        write_amass_motion(seq->motion, (staging / "motions" / rel).string());
        write_imu_file(seq->imu, (staging / "imu" / rel).string());
        ++subjects[s.subject];
        frames += seq->motion.frame_count();
        ++sequences;
      }
      move_tree(staging, a->out);
    } catch (...) {
      std::error_code ec;
      fs::remove_all(staging, ec);
      throw;
    }
    std::error_code ec;
    fs::remove_all(staging, ec);
    summary["sequences"] = sequences;
    summary["frames"] = frames;
    summary["fps"] = kDipFps;
    summary["subjects"] = subjects;
    if (a->json) {
      std::cout << summary.dump(2) << "\n";
    } else {
      std::cout << "imported " << sequences << " sequences (" << frames << " frames at " << kDipFps << " Hz, "
                << subjects.size() << " subjects) into " << a->out << "/motions and " << a->out << "/imu";
      if (!summary["skipped"].empty()) std::cout << "; skipped " << summary["skipped"].size();
      std::cout << "\n";
    }
  });
}

}  // namespace imuposer::cli
