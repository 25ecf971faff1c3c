// `imuposer dataset import dip|imuposer|processed PATH --out DIR [--fps F] [--json]`
// PATH: the DIP-IMU folder (subject folders s_01 … s_10 of per-sequence .pkl files), the IMUPoser
// dataset's folder (P1 … P10 of per-activity .pkl files of torch tensors; its rate given by --fps), or
// one .pkl; processed: the official preprocessing's output (imu/processed_dataset.h) — a set folder
// (pose.pt, …), a 25 fps .pt dict, or a folder above them (every set below; SUBJECT is the set's path
// with '/' as '_', NAME its index in the set, 0000 …). → DIR/motions/SUBJECT/NAME.npz (AMASS schema, the ground truth
// at the source rate; `synth`, `eval` and `report` read this tree by subject) and DIR/imu/SUBJECT/NAME.npz (the
// recorded IMUs of lw rw lp rp h, imu/imu_file.h; `predict --imu` and `eval --imu` resample them to 25 Hz). Everything
// is written under a staging folder beside DIR (.DIR.dataset-import-PID; those of killed runs are removed by the next)
// and moved into place only when every file has been read and every destination checked: a bad file is one line naming
// it, exit 1, and DIR is left as it was (not even created). Sequences left with NaN are skipped and listed.
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "command_table.h"
#include "commands.h"
#include "common_options.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/core/text_file.h"
#include "imuposer/imu/dip_imu.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imuposer_dataset.h"
#include "imuposer/imu/processed_dataset.h"

namespace imuposer::cli {
namespace fs = std::filesystem;

namespace {

struct Source {
  fs::path file;
  std::string subject, name;
};

// A file or folder the walk found and did not read: named in the summary's "skipped", never dropped
// silently.
struct NotRead {
  std::string file, reason;
};

// Why a directory entry named like an input (NAME.pkl, NAME.pt) is not read: a dangling link, a FIFO, a
// socket, a device or a folder ("" for a regular file, which is read).
std::string not_a_file(const fs::directory_entry& e) {
  std::error_code ec;
  const fs::file_status link = e.symlink_status(ec);
  const fs::file_status target = fs::status(e.path(), ec);
  if (fs::is_symlink(link) && !fs::exists(target)) return "a link to nothing (dangling), not read";
  if (fs::is_regular_file(target)) return "";
  if (fs::is_fifo(target)) return "a FIFO, not a file: not read";
  if (fs::is_socket(target)) return "a socket, not a file: not read";
  if (fs::is_block_file(target) || fs::is_character_file(target)) return "a device, not a file: not read";
  if (fs::is_directory(target)) return "";  // walked into
  return "not a regular file: not read";
}

bool has_extension(const fs::path& p, const std::string& ext) {
  return lower_extension(p) == ext;
}

// SUBJECT/…/NAME.pkl below `in` → subject SUBJECT, name …/NAME; a file directly in `in` (or `in`
// itself) takes the name of its folder as the subject (paths made canonical first: "s_01/", ".").
std::vector<Source> dip_sources(const fs::path& given, std::vector<NotRead>& not_read) {
  std::error_code ec;
  if (!fs::exists(given, ec)) throw InputError(given.string() + ": no such file or folder");
  const fs::path in = fs::canonical(given, ec);
  if (ec) throw InputError(given.string() + ": cannot open (" + ec.message() + ")");
  if (fs::is_regular_file(in, ec)) return {{in, in.parent_path().filename().string(), in.stem().string()}};
  if (!fs::is_directory(in, ec)) throw InputError(given.string() + ": not a file or folder");
  std::vector<Source> out;
  for (auto it = fs::recursive_directory_iterator(in, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!has_extension(it->path(), ".pkl")) continue;
    if (const std::string why = not_a_file(*it); !why.empty()) {
      not_read.push_back({it->path().string(), why});
      continue;
    }
    if (!it->is_regular_file()) continue;
    const fs::path rel = it->path().lexically_relative(in);  // as walked: a symlink is its own name
    if (!rel.has_parent_path()) {
      out.push_back({it->path(), in.filename().string(), rel.stem().string()});
      continue;
    }
    fs::path rest;
    for (auto part = std::next(rel.begin()); part != rel.end(); ++part) rest /= *part;
    out.push_back({it->path(), rel.begin()->string(), (rest.parent_path() / rest.stem()).string()});
  }
  if (ec) throw InputError(given.string() + ": cannot list (" + ec.message() + ")");
  if (out.empty()) throw InputError(given.string() + ": no .pkl files (expected DIP-IMU's s_01 … s_10 folders)");
  std::sort(out.begin(), out.end(), [](const Source& a, const Source& b) { return a.file < b.file; });
  return out;
}

// The official preprocessing's sets below `given`: folders holding pose.pt, and .pt files outside
// them (25 fps dicts); subject = the path below `given` with '/' as '_' (a file: without ".pt").
std::vector<Source> processed_sources(const fs::path& given, std::vector<NotRead>& not_read) {
  std::error_code ec;
  if (!fs::exists(given, ec)) throw InputError(given.string() + ": no such file or folder");
  const fs::path in = fs::canonical(given, ec);
  if (ec) throw InputError(given.string() + ": cannot open (" + ec.message() + ")");
  if (fs::is_regular_file(in, ec)) return {{in, in.stem().string(), ""}};
  // A set's own files are pose.pt, tran.pt, …; a set inside it is not part of it: named, not read.
  const auto note_sets_inside = [&](const fs::path& set) {
    std::error_code inner, st;
    for (auto sub = fs::recursive_directory_iterator(set, inner); !inner && sub != fs::recursive_directory_iterator();
         sub.increment(inner))
      if (sub->is_directory(st) && is_processed_set_folder(sub->path().string())) {
        not_read.push_back(
            {sub->path().string(), "a set inside the set " + set.string() + ": not read (import it on its own)"});
        sub.disable_recursion_pending();
      }
  };
  if (is_processed_set_folder(in.string())) {
    note_sets_inside(in);
    return {{in, in.filename().string(), ""}};
  }
  if (!fs::is_directory(in, ec)) throw InputError(given.string() + ": not a file or folder");
  const auto subject_of = [&](const fs::path& p) {
    std::string s = p.lexically_relative(in).string();
    std::replace(s.begin(), s.end(), '/', '_');
    return s;
  };
  std::vector<Source> out;
  for (auto it = fs::recursive_directory_iterator(in, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    std::error_code st;
    if (it->is_directory(st) && is_processed_set_folder(it->path().string())) {
      out.push_back({it->path(), subject_of(it->path()), ""});
      it.disable_recursion_pending();
      note_sets_inside(it->path());
    } else if (has_extension(it->path(), ".pt")) {
      if (const std::string why = not_a_file(*it); !why.empty())
        not_read.push_back({it->path().string(), why});
      else if (it->is_regular_file(st))
        out.push_back({it->path(), subject_of(it->path().parent_path() / it->path().stem()), ""});
    }
  }
  if (ec) throw InputError(given.string() + ": cannot list (" + ec.message() + ")");
  if (out.empty())
    throw InputError(given.string() +
                     ": no processed sets (folders with pose.pt, or .pt files: the official preprocessing's output)");
  std::sort(out.begin(), out.end(), [](const Source& a, const Source& b) { return a.file < b.file; });
  return out;
}

// Staging folders of imports into `out` that no run holds (their run was killed): removed. A run holds
// STAGING.lock (flock) from before it creates STAGING until it is gone — a lock, not a PID, so runs in
// other PID namespaces or on other hosts sharing the folder are never mistaken for dead ones.
void remove_stale_staging(const fs::path& parent, const std::string& prefix) {
  std::error_code ec;
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) == 0 && !(n.size() > 5 && n.compare(n.size() - 5, 5, ".lock") == 0))
      found.push_back(e.path());
  }
  for (const fs::path& staging : found) {
    const fs::path lock = staging.string() + ".lock";
    if (const std::optional<FileLock> held = FileLock::try_acquire(lock.string())) {
      fs::remove_all(staging, ec);
      fs::remove(lock, ec);
    }
  }
}

// A staging name no other run uses: the process id and random bits.
std::string staging_token() {
  std::random_device rd;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%ld-%08x%08x", static_cast<long>(::getpid()), rd(), rd());
  return buf;
}

// A subject (a folder name below motions/ and imu/): refused when empty, "." or "..", or holding a '/'.
void check_subject(const std::string& subject, const fs::path& source) {
  if (subject.empty() || subject == "." || subject == ".." || subject.find('/') != std::string::npos ||
      subject.rfind("../", 0) == 0)
    throw InputError(source.string() + ": would import as subject '" + subject + "' (not a folder name)");
}

// The files below `from`, and where each goes below `to`; refused before anything moves when a
// destination is not a file (a folder of the same name).
std::vector<std::pair<fs::path, fs::path>> planned_moves(const fs::path& from, const fs::path& to) {
  std::vector<std::pair<fs::path, fs::path>> moves;
  for (const auto& e : fs::recursive_directory_iterator(from))
    if (e.is_regular_file()) moves.emplace_back(e.path(), to / fs::relative(e.path(), from));
  std::sort(moves.begin(), moves.end());
  std::error_code ec;
  for (const auto& [src, dest] : moves) {
    if (fs::exists(dest, ec) && !fs::is_regular_file(dest, ec))
      throw InputError(dest.string() + ": exists and is not a file (nothing was written)");
    for (fs::path p = dest.parent_path(); p != to && !p.empty(); p = p.parent_path())
      if (fs::exists(p, ec) && !fs::is_directory(p, ec))
        throw InputError(p.string() + ": exists and is not a folder (nothing was written)");
  }
  return moves;
}

}  // namespace

void add_dataset_import(CLI::App& dataset) {
  auto* cmd = add_command(dataset, "dataset import");
  struct Args {
    std::string format, in, out;
    double fps = 0;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option(
         "FORMAT", a->format,
         "dip (DIP-IMU's per-sequence .pkl files), imuposer (the IMUPoser dataset's per-activity .pkl files) or "
         "processed (the official preprocessing's .pt files: set folders of pose.pt, … or 25 fps dicts)")
      ->required()
      ->check(CLI::IsMember({"dip", "imuposer", "processed"}));
  cmd->add_option("PATH", a->in, "The dataset's folder (or one file)")->required();
  cmd->add_option("--out", a->out, "Output folder: motions/SUBJECT/NAME.npz and imu/SUBJECT/NAME.npz")->required();
  cmd->add_option("--fps", a->fps,
                  "The recording's frame rate in Hz (imuposer: required, its files carry none; dip: 60, fixed; "
                  "processed: 60 for set folders, 25 for the 25 fps dicts)")
      ->check(finite_range(0, 1000));
  cmd->add_flag("--json", a->json, "Print a JSON summary (sequences, frames, subjects, skipped and why)");
  cmd->callback([a] {
    if (a->format != "dip" && a->format != "imuposer" && a->format != "processed")
      throw InputError("unknown dataset format '" + a->format + "' (expected dip, imuposer or processed)");
    const bool dip = a->format == "dip", processed = a->format == "processed";
    if (dip && a->fps != 0 && a->fps != kDipFps) throw InputError("--fps: DIP-IMU is recorded at 60 Hz");
    if (a->format == "imuposer" && a->fps == 0)
      throw CLI::ValidationError("--fps", "needed (1–1000) for the IMUPoser dataset (its files carry no frame rate: see its README)");
    const double fps = dip ? kDipFps : a->fps;
    if (!dip && fps != 0) check_frame_rate(fps, "--fps");
    std::vector<NotRead> not_read;
    const std::vector<Source> sources = processed ? processed_sources(a->in, not_read) : dip_sources(a->in, not_read);
    std::sort(not_read.begin(), not_read.end(), [](const NotRead& x, const NotRead& y) { return x.file < y.file; });
    // Staged beside the output folder (same file system, so the final moves are renames); the output
    // folder itself is created only when everything has been read.
    const fs::path out = fs::absolute(a->out).lexically_normal();
    const fs::path parent = out.has_filename() ? out.parent_path() : out.parent_path().parent_path();
    const std::string name = out.has_filename() ? out.filename().string() : out.parent_path().filename().string();
    std::error_code ec;
    if (!fs::is_directory(parent, ec)) throw InputError(a->out + ": no such folder " + parent.string());
    if (fs::exists(out, ec) && !fs::is_directory(out, ec)) throw InputError(a->out + ": exists and is not a folder");
    // The staging name: "." + NAME (cut to leave room) + ".dataset-import-" + PID-TOKEN + ".lock" ≤ 255 bytes.
    std::string short_name = name.substr(0, std::min<std::size_t>(name.size(), 180));
    while (!short_name.empty() && short_name.size() < name.size() &&
           (static_cast<unsigned char>(name[short_name.size()]) & 0xC0) == 0x80)
      short_name.pop_back();  // not inside a UTF-8 character
    const std::string prefix = "." + short_name + ".dataset-import-";
    remove_stale_staging(parent, prefix);
    const fs::path staging = parent / (prefix + staging_token());
    const FileLock held = FileLock::acquire(staging.string() + ".lock");  // before the folder exists
    struct Unlock {  // the lock file goes after the staging folder (which is gone by then)
      fs::path lock;
      ~Unlock() {
        std::error_code e;
        fs::remove(lock, e);
      }
    } unlock{staging.string() + ".lock"};
    nlohmann::ordered_json summary;
    summary["format"] = a->format;
    summary["input"] = a->in;
    summary["output"] = a->out;
    summary["skipped"] = nlohmann::ordered_json::array();
    std::map<std::string, int> subjects;
    std::map<std::string, std::string> imus;  // processed: per set, where its IMUs came from
    std::map<std::string, double> rates;      // per set
    long frames = 0;
    int sequences = 0;
    std::string report, skipped_lines;
    for (const NotRead& n : not_read) {
      summary["skipped"].push_back({{"file", n.file}, {"reason", n.reason}});
      if (!a->json) skipped_lines += "imuposer: skipped " + n.file + ": " + n.reason + "\n";
    }
    std::map<fs::path, std::string> written;  // staged file → the source it came from
    try {
      fs::create_directories(staging);
      const auto stage = [&](const std::string& subject, const std::string& name, const std::string& file,
                             const std::optional<RecordedSequence>& seq, const std::string& why) {
        if (!seq) {
          summary["skipped"].push_back({{"file", file}, {"reason", why}});
          if (!a->json) skipped_lines += "imuposer: skipped " + file + ": " + why + "\n";
          return;
        }
        const fs::path rel = fs::path(subject) / (name + ".npz");
        if (const auto [it, fresh] = written.try_emplace(rel, file); !fresh)
          throw InputError(file + " and " + it->second + " would both import as motions/" + rel.string() +
                           " (rename one; nothing was written)");
        fs::create_directories((staging / "motions" / rel).parent_path());
        fs::create_directories((staging / "imu" / rel).parent_path());
        write_amass_motion(seq->motion, (staging / "motions" / rel).string());
        write_imu_file(seq->imu, (staging / "imu" / rel).string());
        ++subjects[subject];
        frames += seq->motion.frame_count();
        ++sequences;
      };
      for (const Source& s : sources) {
        check_subject(s.subject, s.file);
        if (processed) {
          ProcessedSet set = read_processed_set(s.file.string(), fps);
          imus[s.subject] = set.imus;
          rates[s.subject] = set.fps;
          for (std::size_t i = 0; i < set.sequences.size(); ++i) {
            char name[24];
            std::snprintf(name, sizeof name, "%04zu", i);
            stage(s.subject, name, s.file.string() + ": sequence " + std::to_string(i), set.sequences[i].data,
                  set.sequences[i].skipped);
            set.sequences[i].data.reset();  // one sequence's memory at a time beside the set's arrays
          }
          continue;
        }
        std::string why;
        const auto seq =
            dip ? read_dip_imu_sequence(s.file.string(), why) : read_imuposer_sequence(s.file.string(), fps, why);
        stage(s.subject, s.name, s.file.string(), seq, why);
      }
      summary["sequences"] = sequences;
      summary["frames"] = frames;
      if (processed) {
        summary["fps"] = rates;
        summary["imus"] = imus;
      } else {
        summary["fps"] = fps;
      }
      summary["subjects"] = subjects;
      // The report is made before anything moves (a path that is not UTF-8 is shown with U+FFFD).
      if (a->json) {
        report = summary.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
      } else {
        std::ostringstream rate;
        if (!processed) {
          rate << fps;
        } else {  // the sets' rates, each once
          std::set<double> distinct;
          for (const auto& [set, hz] : rates) distinct.insert(hz);
          for (const double hz : distinct) rate << (rate.tellp() > 0 ? "/" : "") << hz;
        }
        const std::string hz = rate.str();
        report = "imported " + std::to_string(sequences) + " sequences (" + std::to_string(frames) + " frames at " +
                 hz + " Hz, " + std::to_string(subjects.size()) + " subjects) into " + a->out + "/motions and " +
                 a->out + "/imu";
        if (!summary["skipped"].empty()) report += "; skipped " + std::to_string(summary["skipped"].size());
        report += "\n";
      }
      std::error_code renamed;  // a new output folder appears whole, in one step
      if (!fs::exists(out, ec))
        fs::rename(staging, out, renamed);
      else
        renamed = std::make_error_code(std::errc::file_exists);
      if (renamed) {  // merged file by file: each file whole; a run killed now leaves those moved so far
        const auto moves = planned_moves(staging, out);
        for (const auto& [src, dest] : moves) {
          fs::create_directories(dest.parent_path());
          rename_into_place(src.string(), dest.string());
        }
      }
    } catch (...) {
      fs::remove_all(staging, ec);
      throw;
    }
    fs::remove_all(staging, ec);
    std::cerr << skipped_lines;
    std::cout << report;
  });
}

}  // namespace imuposer::cli
