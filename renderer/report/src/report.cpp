#include "imuposer/report/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include "imuposer/core/error.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/core/image_io.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/figures/figures.h"
#include "imuposer/gl/body_scene.h"
#include "imuposer/imu/imu_file.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/model/evaluation.h"
#include "imuposer/model/motion_estimator.h"
#include "imuposer/model/pose_model.h"
#include "imuposer/motion/heading.h"
#include "imuposer/motion/keyframe_motion.h"
#include "imuposer/motion/resample_grid.h"
#include "imuposer/scoring/model_input.h"
#include "imuposer/video/video_reader.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

constexpr int kThumbW = 320, kThumbH = 180;  // the page's video size: posters (the video's own frame, scaled)
constexpr int kGridW = 640, kGridH = 360;    // the mesh grid's cells (drawn at half size, sharp in its 2× PNG)
// Bumped when what an item's files show changes for the same inputs (overlay, posters), so that a rerun
// redoes items an older build wrote. 2: the sequence's name in the overlay, posters from the video.
constexpr int kItemRevision = 2;

// FNV-1a, 64 bit: a stable digest of an item's inputs (std::hash is not stable across builds).
struct Digest {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ULL;
  }
  void text(const std::string& s) {
    bytes(s.data(), s.size());
    bytes("\0", 1);
  }
  void number(double v) { bytes(&v, sizeof v); }
  std::string hex() const {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
};

void digest_motion(Digest& d, const Motion& m) {
  d.number(m.fps);
  for (const Pose& p : m.frames) {
    for (const Eigen::Matrix3d& r : p.rotations) d.bytes(r.data(), sizeof(double) * 9);
    d.bytes(p.translation.data(), sizeof(double) * 3);
  }
}

void digest_sparse(Digest& d, const SparseRows& m) {
  SparseRows c = m;
  c.makeCompressed();
  const Eigen::Index dims[2] = {c.rows(), c.cols()};
  d.bytes(dims, sizeof dims);
  d.bytes(c.valuePtr(), sizeof(double) * c.nonZeros());
  d.bytes(c.innerIndexPtr(), sizeof(int) * c.nonZeros());
  d.bytes(c.outerIndexPtr(), sizeof(int) * (c.outerSize() + 1));
}

// Everything of the body that reaches an item's output: its IMU sites and skinning (the synthesized
// IMUs, the meshes drawn, the vertex errors) and its joints (the metrics).
std::string body_digest(const BodyModel& b) {
  Digest d;
  const Eigen::Index dims[4] = {b.v_template.rows(), b.faces.rows(), b.shape_dirs.cols(), b.pose_dirs.cols()};
  d.bytes(dims, sizeof dims);
  d.bytes(b.v_template.data(), sizeof(double) * b.v_template.size());
  d.bytes(b.faces.data(), sizeof(int) * b.faces.size());
  digest_sparse(d, b.joint_regressor);
  digest_sparse(d, b.skinning_weights);
  d.bytes(b.parents.data(), sizeof(int) * b.parents.size());
  d.bytes(b.shape_dirs.data(), sizeof(double) * b.shape_dirs.size());
  d.bytes(b.pose_dirs.data(), sizeof(double) * b.pose_dirs.size());
  for (const auto& [site, vertex] : b.sites) {
    d.text(site);
    d.number(vertex);
  }
  return d.hex();
}

std::string model_digest(const PoseModel& model) {
  Digest d;
  d.text(model.metadata_json());
  try {
    for (const auto& [name, a] : model.weights()) {
      d.text(name);
      const std::vector<double> v = a.to_doubles();
      d.bytes(v.data(), v.size() * sizeof(double));
    }
  } catch (const InputError&) {
    d.text("torchscript without official names");
  }
  return d.hex();
}

std::string video_digest(const ComparisonOptions& o) {
  std::ostringstream s;
  s << "r" << kItemRevision << "/" << o.width << "x" << o.height << "/" << static_cast<int>(o.anti_aliasing) << "/" << static_cast<int>(o.view) << "/"
    << (o.second_row ? static_cast<int>(*o.second_row) : -1) << "/" << static_cast<int>(o.colour_map) << "/"
    << o.error_max_m << "/" << o.video.crf << "/" << o.video.preset;
  return s.str();
}

void write_atomically(const fs::path& path, const std::string& content) {
  ensure_directory(path.parent_path().string());
  write_text_file(path.string(), content);
}

struct Item {
  const ReportSequence* sequence;
  LocationSet combination;
  std::string rel_video, rel_thumb;
  fs::path video, thumb, json;
  std::vector<fs::path> grid_thumbs;  // one per grid frame
  std::string stamp;
};

// Every file an item writes.
std::vector<fs::path> item_files(const Item& it) {
  std::vector<fs::path> files = {it.video, it.thumb, it.json};
  files.insert(files.end(), it.grid_thumbs.begin(), it.grid_thumbs.end());
  return files;
}

// The lock file claiming an item while a run renders it.
fs::path claim_path(const Item& it) {
  return it.json.parent_path() / ("." + it.json.stem().string() + ".lock");
}

// The item's recorded metrics when its files are complete and carry `stamp`.
bool finished(const Item& it, PoseErrors* errors) {
  std::error_code ec;
  if (!fs::is_regular_file(it.json, ec) || !fs::is_regular_file(it.video, ec) || !fs::is_regular_file(it.thumb, ec))
    return false;
  for (const fs::path& g : it.grid_thumbs)
    if (!fs::is_regular_file(g, ec)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_text_file(it.json.string(), "report item"));
    if (j.value("stamp", "") != it.stamp) return false;
    // The video is the one recorded: same size in bytes, and it parses with the frames it should hold.
    if (!j.contains("video_bytes") || fs::file_size(it.video, ec) != j.at("video_bytes").get<std::uintmax_t>())
      return false;
    if (probe_video(it.video.string()).frames != j.at("frames").get<int>()) return false;
    if (errors) *errors = parse_pose_errors_json(j.at("errors").dump(), it.json.string());
    return true;
  } catch (const std::exception&) {
    return false;  // unreadable: redo it
  }
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s)
    o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  return o;
}

// The frame a fraction of the way through `frames` frames.
int frame_at(double fraction, int frames) {
  return std::clamp(static_cast<int>(std::lround(fraction * (frames - 1))), 0, frames - 1);
}

std::vector<double> grid_fractions(const ReportOptions& o) {
  return o.grid_frames.empty() ? std::vector<double>{o.thumbnail_at} : o.grid_frames;
}

// The grid of sample meshes (figures.h): sequences (at most 4) × grid frames as rows, the chosen
// combinations as columns.
// `frames[r]`: sequence r's frame count at 25 Hz.
void write_sample_grid(const std::vector<Item>& items, const ReportOptions& o, const std::vector<int>& frames,
                       const fs::path& dir) {
  std::vector<LocationSet> cols;
  const std::vector<std::string> wanted = o.grid_combinations.empty()
                                              ? std::vector<std::string>{"lw", "rp", "h", "lw_rp", "lw_h", "lw_rp_h"}
                                              : o.grid_combinations;
  for (const std::string& name : wanted)
    for (const LocationSet& c : o.combinations)
      if (c.name() == name) cols.push_back(c);
  for (const LocationSet& c : o.combinations)
    if (cols.size() < 3 && std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
  std::vector<std::string> row_names, col_names;
  std::vector<std::vector<std::string>> images;
  for (const LocationSet& c : cols) col_names.push_back(c.name());
  const std::vector<double> fractions = grid_fractions(o);
  for (std::size_t r = 0; r < std::min<std::size_t>(o.sequences.size(), 4); ++r) {
    const int n = frames[r];
    for (std::size_t g = 0; g < fractions.size(); ++g) {
      char label[96];
      std::snprintf(label, sizeof label, "%s, %.1f s", o.sequences[r].name.c_str(),
                    frame_at(fractions[g], n) / kModelFps);
      row_names.push_back(label);
      images.emplace_back();
      for (const LocationSet& c : cols)
        for (const Item& it : items)
          if (it.sequence == &o.sequences[r] && it.combination == c)
            images.back().push_back(it.grid_thumbs[g].string());
    }
  }
  write_mesh_grid(row_names, col_names, images, o.video.colour_map, o.video.error_max_m, dir.string(),
                  static_cast<double>(kThumbW) / kGridW);
}

void write_index(const std::vector<Item>& items, const EvalResults& r, const ReportOptions& o, const fs::path& out) {
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(o.title)
    << "</title>\n"
    << "<style>body{font-family:'DejaVu "
       "Sans',sans-serif;margin:2em;color:#222}table{border-collapse:collapse}td,th{padding:4px 10px;"
       "border-bottom:1px solid "
       "#ddd;text-align:right}td:first-child,th:first-child{text-align:left}.grid{display:flex;flex-wrap:wrap;gap:12px}"
       ".card{width:320px}.card video{width:320px;height:180px;background:#eee}figure{display:inline-block;margin:0 "
       "1em 1em 0}</style></head><body>\n"
    << "<h1>" << html_escape(o.title) << "</h1>\n<p>" << o.sequences.size() << " sequences × " << o.combinations.size()
    << " device-location combinations; " << (o.refine ? "refined" : "not refined")
    << (o.online ? "; online inference (each frame from its 125-frame window)" : "; offline inference") << "; "
    << (!o.sequences.empty() && o.sequences.front().imu ? "recorded IMUs"
                                                        : "virtual IMUs (synthesized from the motion)")
    << ". Metrics: <a href=\"results.json\">results.json</a>, "
    << "table: <a href=\"figures/table.md\">Markdown</a>, <a href=\"figures/table.tex\">LaTeX</a>, <a "
       "href=\"figures/table.csv\">CSV</a>.</p>\n";
  h << "<h2>Combinations</h2>\n<table><tr><th>combination</th><th>devices</th><th>MPJRE °</th><th>MPJPE "
       "cm</th><th>MPJVE cm</th><th>jitter 10² m/s³</th></tr>\n";
  char row[256];
  for (const LocationSet& c : o.combinations) {
    const PoseErrors& e = r.combinations.at(c.name());
    std::snprintf(
        row, sizeof row,
        "<tr><td><a href=\"#%s\">%s</a></td><td>%d</td><td>%.1f</td><td>%.1f</td><td>%.1f</td><td>%.2f</td></tr>\n",
        c.name().c_str(), c.name().c_str(), c.size(), e.mpjre_deg, e.mpjpe_cm, e.mpjve_cm, e.jitter);
    h << row;
  }
  for (const auto& [n, e] : r.devices) {
    std::snprintf(row, sizeof row,
                  "<tr><th>%s-device mean</th><td></td><td>%.1f</td><td>%.1f</td><td>%.1f</td><td>%.2f</td></tr>\n",
                  n.c_str(), e.mpjre_deg, e.mpjpe_cm, e.mpjve_cm, e.jitter);
    h << row;
  }
  h << "</table>\n<h2>Figures</h2>\n";
  for (const char* f : {"accuracy_by_group", "accuracy_by_region"})
    h << "<figure><a href=\"figures/" << f << ".svg\"><img src=\"figures/" << f << ".png\" width=\"450\" alt=\"" << f
      << "\"></a><figcaption><a href=\"figures/" << f << ".svg\">SVG</a> · <a href=\"figures/" << f
      << ".pdf\">PDF</a></figcaption></figure>\n";
  h << "<figure><a href=\"figures/sample_meshes.svg\"><img src=\"figures/sample_meshes.png\" width=\"900\" "
       "alt=\"sample mesh predictions\"></a><figcaption><a href=\"figures/sample_meshes.svg\">SVG</a> · <a "
       "href=\"figures/sample_meshes.pdf\">PDF</a></figcaption></figure>\n<h2>Videos</h2>\n";
  for (const LocationSet& c : o.combinations) {
    h << "<h3 id=\"" << c.name() << "\">" << c.name() << "</h3>\n<div class=\"grid\">\n";
    for (const Item& it : items)
      if (it.combination == c)
        h << "<div class=\"card\"><video controls preload=\"none\" poster=\"" << it.rel_thumb << "\" src=\""
          << it.rel_video << "\"></video><br>" << html_escape(it.sequence->name) << "</div>\n";
    h << "</div>\n";
  }
  h << "</body></html>\n";
  write_atomically(out / "index.html", h.str());
}

}  // namespace

void check_sequence_name(const std::string& name, const std::string& what) {
  static const std::regex safe("[A-Za-z0-9_.-]+");
  if (!std::regex_match(name, safe) || name == "." || name == "..")
    throw InputError(what + " '" + name + "': use letters, digits, _ . - (a plain file name, not . or ..)");
}

void parse_shard(const std::string& text, int& shard, int& shards) {
  const std::regex re(R"((\d+)/(\d+))");
  std::smatch m;
  if (!std::regex_match(text, m, re)) throw OptionError("shard", "\x1f '" + text + "': expected K/N, e.g. 2/8");
  try {
    shard = std::stoi(m[1]);
    shards = std::stoi(m[2]);
  } catch (const std::out_of_range&) {
    throw OptionError("shard", "\x1f '" + text + "': K and N must be at most 1000000");
  }
  if (shards > 1000000) throw OptionError("shard", "\x1f '" + text + "': K and N must be at most 1000000");
  if (shards < 1 || shard < 1 || shard > shards) throw OptionError("shard", "\x1f '" + text + "': K must be 1 … N");
}

namespace {

// Everything about the options that can be wrong, before any prediction or file is made.
void check_report_options(const ReportOptions& o) {
  if (o.sequences.empty()) throw InputError("the report has no sequences");
  if (o.combinations.empty()) throw InputError("the report has no combinations");
  require_distinct(o.combinations, "the report");
  if (o.out_dir.empty()) throw OptionError("out_dir", "the report needs an output folder (\x1f)");
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards) throw InputError("bad shard");
  check_video_options(o.video.video, "the report's video options");
  for (std::size_t i = 0; i < o.sequences.size(); ++i) {
    check_sequence_name(o.sequences[i].name, "sequence name");
    for (std::size_t k = 0; k < i; ++k)
      if (o.sequences[k].name == o.sequences[i].name)
        throw InputError("sequence name '" + o.sequences[i].name + "' appears twice");
    if (o.sequences[i].motion.frame_count() < 3)
      throw InputError("sequence '" + o.sequences[i].name + "': fewer than 3 frames");
    if (const std::optional<ImuSequence>& imu = o.sequences[i].imu) {  // checked now, not after other videos
      const Motion& m = o.sequences[i].motion;
      check_recorded_frames(frames_at_rate(*imu, kModelFps),
                            static_cast<int>(resampled_count(m.frame_count(), m.fps, kModelFps)), kModelFps,
                            o.sequences[i].imu_path);
    }
    if (o.sequences[i].imu.has_value() != o.sequences[0].imu.has_value())
      throw InputError("sequence '" + o.sequences[i].name +
                       "': " + (o.sequences[i].imu ? "recorded IMUs, but '" : "virtual IMUs, but '") +
                       o.sequences[0].name + "' has " + (o.sequences[0].imu ? "recorded" : "virtual") +
                       " ones (a report's results are on one kind: make two reports)");
  }
}

// OUT exists and takes files.
void prepare_output_folder(const fs::path& out) {
  ensure_directory(out.string());
  const fs::path probe = temporary_path_for((out / "write_test").string());
  std::ofstream t(probe);
  const bool ok = static_cast<bool>(t << "x" << std::flush);
  t.close();
  std::error_code ec;
  fs::remove(probe, ec);
  if (!ok) throw InputError(out.string() + ": not writable");
}

// Every item (sequence-major), with its paths under `out` and the stamp of its inputs; `common` is
// the digest of what all items share (model, body, options).
std::vector<Item> make_items(const ReportOptions& o, const fs::path& out, const std::string& common) {
  std::vector<Item> items;
  for (const ReportSequence& s : o.sequences) {
    Digest md;
    digest_motion(md, s.motion);
    if (s.imu) {  // recorded IMUs are an input too
      md.text("recorded");
      md.number(s.imu->fps);
      for (int f = 0; f < s.imu->frame_count(); ++f)
        for (int l = 0; l < kLocationCount; ++l) {
          md.bytes(s.imu->acceleration[f][l].data(), sizeof(double) * 3);
          md.bytes(s.imu->orientation[f][l].data(), sizeof(double) * 9);
        }
    }
    for (const LocationSet& c : o.combinations) {
      Item it;
      it.sequence = &s;
      it.combination = c;
      it.rel_video = "videos/" + s.name + "/" + c.name() + ".mp4";
      it.rel_thumb = "thumbs/" + s.name + "/" + c.name() + ".png";
      it.video = out / it.rel_video;
      it.thumb = out / it.rel_thumb;
      for (const double f : grid_fractions(o))
        it.grid_thumbs.push_back(out / "thumbs" / s.name /
                                 (c.name() + "@" + std::to_string(std::lround(f * 1000)) + ".png"));
      it.json = out / "items" / s.name / (c.name() + ".json");
      Digest d = md;
      d.text(c.name());
      d.text(common);
      it.stamp = d.hex();
      items.push_back(std::move(it));
    }
  }
  return items;
}

// What rendering one item needs and keeps between items: the model, the thumbnail renderer, and each
// sequence's IMUs and 25 Hz truth (made once per sequence).
struct ItemRenderer {
  const BodyModel& body;
  const ReportOptions& o;
  const MotionEstimator& estimator;
  std::unique_ptr<Renderer> thumbs;
  std::map<const ReportSequence*, std::pair<ImuSequence, Motion>> prepared;

  const std::pair<ImuSequence, Motion>& inputs(const ReportSequence& s) {
    auto& prep = prepared[&s];
    if (prep.second.frame_count() == 0) {
      const Motion framed = estimator.frame_motion(s.motion);
      Motion truth = resample(framed, kModelFps);
      if (!s.imu) {
        prep = {synthesize_imus(body, framed, kModelFps), std::move(truth)};
      } else {  // recorded (lengths checked by check_report_options): at 25 Hz, turned as the motion was
        ImuSequence imu = imus_at_rate(*s.imu, kModelFps);
        turn_imus(imu, facing_angle(framed, 0) - facing_angle(s.motion, 0));
        prep = {std::move(imu), std::move(truth)};
      }
    }
    return prep;
  }

  // Predicts, writes the video, thumbnails and (last: it marks the item finished) the item's json.
  // Returns the frames rendered.
  int render(const Item& it) {
    const auto& [imu, truth] = inputs(*it.sequence);
    const Motion pred = estimator.estimate(imu, it.combination, "sequence '" + it.sequence->name + "'");
    ensure_directory(it.video.parent_path().string());
    ensure_directory(it.thumb.parent_path().string());
    ComparisonOptions vo = o.video;
    vo.combination = it.combination.name();
    vo.title = it.sequence->name;
    const int poster_frame = frame_at(o.thumbnail_at, truth.frame_count());
    Image poster;
    const PoseErrors e = write_comparison_video(body, truth, pred, vo, it.video.string(), {},
                                                [&](int f, const Image& frame) {
                                                  if (f == poster_frame) poster = frame.with_channels(3);
                                                });
    write_png(poster.resized(kThumbW, kThumbH), it.thumb.string());  // the page shows the video at this size
    if (!thumbs) thumbs = std::make_unique<Renderer>(o.video.gl, RenderSettings{kGridW, kGridH, o.video.anti_aliasing});
    const std::vector<double> fractions = grid_fractions(o);
    for (std::size_t g = 0; g < fractions.size(); ++g) {
      const int f = frame_at(fractions[g], truth.frame_count());
      write_png(thumbs
                    ->render(comparison_scene(body, truth.frames[f], pred.frames[f], o.video, o.video.view,
                                              static_cast<double>(kGridW) / kGridH))
                    .with_channels(3),
                it.grid_thumbs[g].string());
    }
    nlohmann::ordered_json j;
    j["sequence"] = it.sequence->name;
    j["combination"] = it.combination.name();
    j["stamp"] = it.stamp;
    j["video"] = it.rel_video;
    j["thumbnail"] = it.rel_thumb;
    j["frames"] = truth.frame_count();
    std::error_code size_error;
    j["video_bytes"] = fs::file_size(it.video, size_error);
    if (size_error) throw InputError(it.video.string() + ": cannot read back (" + size_error.message() + ")");
    j["errors"] = nlohmann::ordered_json::parse(pose_errors_json(e));
    write_atomically(it.json, j.dump(2) + "\n");
    return truth.frame_count();
  }
};

// results.json, figures, the mesh grid and index.html, when every item (of every shard) is finished:
// checked and written under one lock, so that runs finishing together cannot interleave, and the last
// to finish sees every item. Returns whether they were written.
bool write_summary(const std::vector<Item>& items, const ReportOptions& o, ItemRenderer& renderer,
                   const fs::path& out) {
  const FileLock summary_lock = FileLock::acquire((out / ".summary.lock").string());
  std::map<std::string, std::vector<PoseErrors>> per_combo;
  for (const Item& it : items) {
    PoseErrors e;
    if (!finished(it, &e)) return false;
    per_combo[it.combination.name()].push_back(e);
  }
  EvalResults r;
  r.sequences = static_cast<int>(o.sequences.size());
  r.refined = o.refine;
  r.online = o.online;
  r.recorded_imus = !o.sequences.empty() && o.sequences.front().imu.has_value();  // all or none (checked)
  std::vector<int> frames_25hz;
  for (const ReportSequence& s : o.sequences) {
    const auto it = renderer.prepared.find(&s);
    frames_25hz.push_back(it != renderer.prepared.end() ? it->second.second.frame_count()
                                                        : resample(s.motion, kModelFps).frame_count());
    r.frames += frames_25hz.back();
  }
  aggregate_results(per_combo, o.combinations, r);
  write_results_json(r, (out / "results.json").string());
  write_figures({{o.label, r}}, (out / "figures").string());
  write_sample_grid(items, o, frames_25hz, out / "figures");
  write_index(items, r, o, out);
  return true;
}

}  // namespace

ReportSummary run_report(const BodyModel& body, const ReportOptions& o,
                         const std::function<void(int, int, long)>& progress) {
  check_report_options(o);
  const fs::path out(o.out_dir);
  const PoseModel model = PoseModel::load_or_default(o.model);  // a bad --model leaves no folder behind
  prepare_output_folder(out);
  EstimateOptions estimate_options;  // default refinement weights
  estimate_options.refine = o.refine;
  estimate_options.online = o.online;
  const MotionEstimator estimator(model, estimate_options);
  std::string common = model_digest(model) + "/" + body_digest(body) + "/" + (o.refine ? "refine" : "raw") + "/" +
                       (o.online ? "online/" : "") + video_digest(o.video) + "/" + std::to_string(o.thumbnail_at);
  for (const double f : grid_fractions(o)) common += "/" + std::to_string(f);
  const std::vector<Item> items = make_items(o, out, common);
  ReportSummary summary;
  std::vector<const Item*> mine;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (static_cast<int>(i % o.shards) == o.shard - 1) mine.push_back(&items[i]);
  summary.items = static_cast<int>(mine.size());
  ItemRenderer renderer{body, o, estimator, nullptr, {}};
  long frames = 0;
  int done = 0;
  for (const Item* it : mine) {
    if (finished(*it, nullptr)) {
      ++summary.skipped;
    } else {
      // Claimed while it is rendered: a second run on this folder leaves it to the first.
      ensure_directory(it->json.parent_path().string());
      const std::optional<FileLock> claim = FileLock::try_acquire(claim_path(*it).string());
      if (!claim) {
        ++summary.busy;
      } else if (finished(*it, nullptr)) {  // finished by another run since the first look
        ++summary.skipped;
      } else {
        // Ours now: temporaries of this item's files can only be left by a killed run.
        for (const fs::path& f : item_files(*it)) remove_temporaries_of(f.string());
        frames += renderer.render(*it);
        ++summary.rendered;
      }
    }
    if (progress) progress(++done, summary.items, frames);
  }
  summary.complete = write_summary(items, o, renderer, out);
  return summary;
}

std::vector<ReportSequence> sequences_from_folder(const std::string& motions_dir, const std::string& imu_dir) {
  std::error_code ec;
  if (!imu_dir.empty() && !fs::is_directory(imu_dir, ec)) throw InputError(imu_dir + ": no such folder");
  std::vector<ReportSequence> out;
  for (const std::string& f : list_motions(motions_dir)) {
    ReportSequence s;
    // The path below the folder, '/' as '_' and anything outside [A-Za-z0-9_.-] as '_' too (folder names
    // from datasets hold spaces and brackets; a name that then repeats is refused as any repeat is).
    std::string name = fs::path(f).lexically_relative(motions_dir).replace_extension().string();
    for (char& c : name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-')) c = '_';
    s.name = name;
    s.motion = read_amass_motion(f);
    if (!imu_dir.empty()) {
      s.imu_path = (fs::path(imu_dir) / fs::path(f).lexically_relative(motions_dir)).string();
      if (!fs::is_regular_file(s.imu_path, ec))
        throw InputError(s.imu_path + ": no recorded IMUs for " + f + " (the IMU folder mirrors the motions' layout)");
      s.imu = read_imu_file(s.imu_path);
    }
    out.push_back(std::move(s));
  }
  return out;
}

ReportOptions read_report_spec(const std::string& path, const BodyModel& body) {
  const std::string text = read_text_file(path, "report spec (JSON)", 64 << 20);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object()) throw InputError(path + ": expected a JSON object");
  static const std::vector<std::string> keys = {"title",        "label",        "grid_combinations",
                                                "grid_frames",  "thumbnail_at", "sequences",
                                                "combinations", "model",        "refine",
                                                "online",       "size",         "crf",
                                                "preset",       "view",         "second_row",
                                                "aa",           "out"};
  for (const auto& [k, v] : j.items())
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) throw InputError(path + ": unknown key '" + k + "'");
  const fs::path base = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& p) {
    return fs::path(p).is_absolute() ? p : (base / p).lexically_normal().string();
  };
  ReportOptions o;
  try {
    o.title = j.value("title", o.title);
    o.label = j.value("label", o.label);
    o.thumbnail_at = j.value("thumbnail_at", o.thumbnail_at);
    if (!(o.thumbnail_at >= 0 && o.thumbnail_at <= 1))
      throw InputError(path + ":thumbnail_at: a fraction of the sequence, 0 to 1");
    if (j.contains("grid_frames"))
      for (const auto& f : j["grid_frames"]) {
        const double v = f.get<double>();
        if (!(v >= 0 && v <= 1)) throw InputError(path + ":grid_frames: fractions of the sequence, 0 to 1");
        o.grid_frames.push_back(v);
      }
    if (j.contains("grid_combinations") &&
        !(j["grid_combinations"].is_array() && j["grid_combinations"].empty()))  // []: the default grid
      for (const LocationSet& c :
           parse_combination_list(j["grid_combinations"].get<std::vector<std::string>>(), path + ":grid_combinations"))
        o.grid_combinations.push_back(c.name());
    if (!j.contains("sequences") || !j["sequences"].is_array() || j["sequences"].empty())
      throw InputError(path + ":sequences: expected a list of one or more motions");
    for (std::size_t i = 0; i < j["sequences"].size(); ++i) {
      const nlohmann::json& s = j["sequences"][i];
      const std::string where = path + ":sequences[" + std::to_string(i) + "]";
      ReportSequence seq;
      const auto add_folder = [&](const std::string& dir, const std::string& imu_dir) {
        for (ReportSequence& f : sequences_from_folder(dir, imu_dir)) o.sequences.push_back(std::move(f));
      };
      if (s.is_string() && fs::is_directory(resolve(s.get<std::string>()))) {
        add_folder(resolve(s.get<std::string>()), "");
        continue;
      }
      if (s.is_object() && s.contains("motions")) {
        add_folder(resolve(s["motions"].get<std::string>()),
                   s.contains("imu") ? resolve(s["imu"].get<std::string>()) : "");
        continue;
      }
      if (s.is_string()) {
        const std::string file = resolve(s.get<std::string>());
        if (!fs::exists(file)) throw InputError(where + ": " + file + ": no such file");
        seq.name = fs::path(file).stem().string();
        seq.motion = read_amass_motion(file);
      } else if (s.is_object() && s.contains("motion")) {
        const std::string file = resolve(s["motion"].get<std::string>());
        if (!fs::exists(file)) throw InputError(where + ": " + file + ": no such file");
        seq.name = s.value("name", fs::path(file).stem().string());
        seq.motion = read_amass_motion(file);
        if (s.contains("imu")) {
          seq.imu_path = resolve(s["imu"].get<std::string>());
          if (!fs::exists(seq.imu_path)) throw InputError(where + ": " + seq.imu_path + ": no such file");
          seq.imu = read_imu_file(seq.imu_path);
        }
      } else if (s.is_object() && s.contains("keyframes")) {
        const std::string file = resolve(s["keyframes"].get<std::string>());
        if (!fs::exists(file)) throw InputError(where + ": " + file + ": no such file");
        seq.name = s.value("name", fs::path(file).stem().string());
        seq.motion = read_keyframe_motion(file, body);
      } else {
        throw InputError(
            where +
            ": expected a motion path, a folder, {\"name\", \"motion\", \"imu\"}, {\"motions\", \"imu\"} or "
            "{\"name\", \"keyframes\"}");
      }
      check_sequence_name(seq.name, where + ": sequence name");
      o.sequences.push_back(std::move(seq));
    }
    if (j.contains("combinations") && !(j["combinations"].is_string() && j["combinations"] == "all")) {
      if (!j["combinations"].is_array()) throw InputError(path + ":combinations: expected \"all\" or a list");
      o.combinations =
          parse_combination_list(j["combinations"].get<std::vector<std::string>>(), path + ":combinations");
      const std::vector<LocationSet> supported = supported_combinations();
      for (const LocationSet& set : o.combinations)
        if (std::find(supported.begin(), supported.end(), set) == supported.end())
          throw InputError(path + ":combinations: '" + set.name() + "' is not one of the 24 (see `imuposer combos`)");
    }
    if (j.contains("model")) o.model = resolve(j["model"].get<std::string>());
    o.refine = j.value("refine", true);
    o.online = j.value("online", false);
    if (j.contains("size")) {
      const std::string size = j["size"].get<std::string>();
      parse_image_size(size, path + ":size", o.video.width, o.video.height);
    }
    if (j.contains("crf")) {
      const nlohmann::json& c = j["crf"];
      if (!c.is_number_integer()) throw InputError(path + ":crf: expected a whole number 0–51 (got " + c.dump() + ")");
      const long long v = c.get<long long>();
      if (v < 0 || v > 51) throw InputError(path + ":crf: expected a whole number 0–51 (got " + c.dump() + ")");
      o.video.video.crf = static_cast<int>(v);
    }
    o.video.video.preset = j.value("preset", o.video.video.preset);
    check_video_options(o.video.video, path);
    const auto field = [&](const char* key, const auto& parse) {  // the spec and the key named on a bad word
      try {
        parse(j[key].get<std::string>());
      } catch (const InputError& e) {
        throw InputError(path + ":" + key + ": " + e.what());
      }
    };
    if (j.contains("view")) field("view", [&](const std::string& v) { o.video.view = parse_view(v); });
    if (j.contains("second_row")) field("second_row", [&](const std::string& v) { o.video.second_row = parse_view(v); });
    if (j.contains("aa")) field("aa", [&](const std::string& v) { o.video.anti_aliasing = parse_anti_aliasing(v); });
    if (j.contains("out")) o.out_dir = resolve(j["out"].get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + std::string(e.what()));
  }
  return o;
}

}  // namespace imuposer
