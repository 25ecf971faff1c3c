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

#include "digest.h"
#include "imuposer/body/body_digest.h"
#include "imuposer/core/error.h"
#include "imuposer/core/file_lock.h"
#include "imuposer/core/image_io.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/figures/figures.h"
#include "imuposer/figures/methods_video.h"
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
#include "imuposer/scoring/root_motion.h"
#include "imuposer/video/video_reader.h"
#include "method_sources.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

constexpr int kThumbW = 320, kThumbH = 180;  // the page's video size: posters (the video's own frame, scaled)
constexpr int kGridW = 640, kGridH = 360;    // the mesh grid's cells (drawn at half size, sharp in its 2× PNG)
// Bumped when what an item's files show changes for the same inputs (overlay, posters), so that a rerun
// redoes items an older build wrote. 2: the sequence's name in the overlay, posters from the video.
// 3: methods (their predictions stored, the json's per-method errors).
constexpr int kItemRevision = 3;

std::string video_digest(const ComparisonOptions& o) {
  std::ostringstream s;
  s << "r" << kItemRevision << "/" << o.width << "x" << o.height << "/" << static_cast<int>(o.anti_aliasing) << "/"
    << static_cast<int>(o.view) << "/" << (o.second_row ? static_cast<int>(*o.second_row) : -1) << "/"
    << static_cast<int>(o.colour_map) << "/" << o.error_max_m << "/" << o.video.crf << "/" << o.video.preset
    << (o.world ? "/world" : "");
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
  std::vector<std::vector<fs::path>> grid_thumbs;  // [method][grid frame]
  std::vector<fs::path> predictions;              // per method: predictions/METHOD/SEQ/COMBO.npz
  std::string stamp;
};

// Every file an item writes.
std::vector<fs::path> item_files(const Item& it) {
  std::vector<fs::path> files = {it.video, it.thumb, it.json};
  for (const std::vector<fs::path>& g : it.grid_thumbs) files.insert(files.end(), g.begin(), g.end());
  files.insert(files.end(), it.predictions.begin(), it.predictions.end());
  return files;
}

// The lock file claiming an item while a run renders it.
fs::path claim_path(const Item& it) {
  return it.json.parent_path() / ("." + it.json.stem().string() + ".lock");
}

// The item's recorded metrics (per method) when its files are complete and carry `stamp`.
bool finished(const Item& it, std::vector<PoseErrors>* errors) {
  std::error_code ec;
  for (const fs::path& f : item_files(it))
    if (!fs::is_regular_file(f, ec)) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(read_text_file(it.json.string(), "report item"));
    if (j.value("stamp", "") != it.stamp) return false;
    // The video is the one recorded: same size in bytes, and it parses with the frames it should hold.
    if (!j.contains("video_bytes") || fs::file_size(it.video, ec) != j.at("video_bytes").get<std::uintmax_t>())
      return false;
    if (probe_video(it.video.string()).frames != j.at("frames").get<int>()) return false;
    if (j.at("methods").size() != it.predictions.size()) return false;
    if (errors) {
      errors->clear();
      for (const nlohmann::json& m : j.at("methods"))
        errors->push_back(parse_pose_errors_json(m.at("errors").dump(), it.json.string()));
    }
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

// The grid of sample meshes (figures.h): sequences (at most 4) × grid frames × methods as rows, the chosen
// combinations as columns. `frames[r]`: sequence r's frame count at 25 Hz.
void write_sample_grid(const std::vector<Item>& items, const ReportOptions& o, const std::vector<std::string>& methods,
                       const std::vector<int>& frames, const fs::path& dir) {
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
    for (std::size_t g = 0; g < fractions.size(); ++g)
      for (std::size_t m = 0; m < methods.size(); ++m) {
        char label[160];
        std::snprintf(label, sizeof label, "%s, %.1f s%s%s", o.sequences[r].name.c_str(),
                      frame_at(fractions[g], n) / kModelFps, methods.size() > 1 ? ", " : "",
                      methods.size() > 1 ? methods[m].c_str() : "");
        row_names.push_back(label);
        images.emplace_back();
        for (const LocationSet& c : cols)
          for (const Item& it : items)
            if (it.sequence == &o.sequences[r] && it.combination == c) images.back().push_back(it.grid_thumbs[m][g].string());
      }
  }
  write_mesh_grid(row_names, col_names, images, o.video.colour_map, o.video.error_max_m, dir.string(),
                  static_cast<double>(kThumbW) / kGridW);
}

// The top-view paths of the travelling sequences (the truth's path at least kTravelMetres; at most 8) × the mesh
// grid's combinations, for the first method (figures.h: write_trajectory_figure), when its predictions carry a
// root translation; otherwise the figure's files of an earlier run are removed. Returns whether it was written.
bool write_trajectory_grid(const std::vector<Item>& items, const ReportOptions& o, MethodSources& sources,
                           const fs::path& dir) {
  std::vector<std::string> rows, cols;
  std::vector<std::vector<PathPair>> paths;
  const std::vector<std::string> wanted = o.grid_combinations.empty()
                                              ? std::vector<std::string>{"lw", "rp", "h", "lw_rp", "lw_h", "lw_rp_h"}
                                              : o.grid_combinations;
  std::vector<LocationSet> combos;
  for (const std::string& name : wanted)
    for (const LocationSet& c : o.combinations)
      if (c.name() == name) combos.push_back(c);
  for (const LocationSet& c : combos) cols.push_back(c.name());
  bool travels = false;
  for (const ReportSequence& s : o.sequences) {
    if (rows.size() == 8 || combos.empty()) break;
    const Motion& truth = sources.truth(s);
    if (path_length(root_positions(truth), root_cuts(truth.frames, truth.fps),
                    static_cast<int>(std::lround(truth.fps))) < kTravelMetres)
      continue;
    std::vector<PathPair> row;
    for (const LocationSet& c : combos)
      for (const Item& it : items)
        if (it.sequence == &s && it.combination == c) {
          Motion t = truth, p = read_amass_motion(it.predictions.front().string());
          if (p.frame_count() != t.frame_count()) continue;
          travels = travels || has_root_translation(p);
          place_in_world(sources.body(), t, p);
          row.push_back(world_paths(t, p));
        }
    rows.push_back(s.name);
    paths.push_back(std::move(row));
  }
  if (!travels || rows.empty()) {
    std::error_code ec;
    for (const char* ext : {".svg", ".pdf", ".png"}) fs::remove(dir / (std::string("trajectories") + ext), ec);
    return false;
  }
  write_trajectory_figure(rows, cols, paths, o.video.colour_map, 1.0, dir.string());
  return true;
}

// index.html: the methods' table (the paper's Table 2 shape), every combination's metrics per method (a user
// picks the methods shown and the combination), the figures and the videos.
void write_index(const std::vector<Item>& items, const std::vector<std::string>& methods,
                 const std::vector<EvalResults>& results, const ReportOptions& o, const fs::path& out,
                 bool trajectories) {
  std::ostringstream h;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(o.title)
    << "</title>\n"
    << "<style>body{font-family:'DejaVu "
       "Sans',sans-serif;margin:2em;color:#222}table{border-collapse:collapse}td,th{padding:4px 10px;"
       "border-bottom:1px solid "
       "#ddd;text-align:right}td:first-child,th:first-child{text-align:left}.grid{display:flex;flex-wrap:wrap;gap:12px}"
       ".card{width:320px}.card video{width:320px;height:180px;background:#eee}figure{display:inline-block;margin:0 "
       "1em 1em 0}.picker{margin:1em 0}.picker label{margin-right:1em}</style></head><body>\n"
    << "<h1>" << html_escape(o.title) << "</h1>\n<p>" << o.sequences.size() << " sequences × " << o.combinations.size()
    << " device-location combinations";
  if (methods.size() > 1) h << " × " << methods.size() << " methods";
  h << "; " << (o.refine ? "refined" : "not refined")
    << (o.online ? "; online inference (each frame from its 125-frame window)" : "; offline inference") << "; "
    << (!o.sequences.empty() && o.sequences.front().imu ? "recorded IMUs"
                                                        : "virtual IMUs (synthesized from the motion)")
    << ". Metrics: <a href=\"results.json\">results.json</a>";
  if (methods.size() > 1) {
    h << " (" << html_escape(methods.front()) << "; every method's in <code>results/</code>, side by side in <a "
      << "href=\"comparison.json\">comparison.json</a>)";
  }
  h << ", table: <a href=\"figures/table.md\">Markdown</a>, <a href=\"figures/table.tex\">LaTeX</a>, <a "
       "href=\"figures/table.csv\">CSV</a>; methods: <a href=\"figures/methods.md\">Markdown</a>, <a "
       "href=\"figures/methods.tex\">LaTeX</a>, <a href=\"figures/methods.csv\">CSV</a>.</p>\n";
  char row[512];
  h << "<h2>Methods</h2>\n<table><tr><th>method</th><th>input</th>";
  for (const char* n : {"1", "2", "3"}) h << "<th>MPJVE cm, " << n << " device" << (n[0] == '1' ? "" : "s") << "</th>";
  h << "</tr>\n";
  const std::vector<ReportMethod> kinds = report_methods(o);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const ReportMethod& method = kinds[m];
    h << "<tr class=\"m" << m << "\"><td>" << html_escape(methods.size() > 1 ? methods[m] : o.label) << "</td><td>"
      << report_method_kind_name(method.kind) << "</td>";
    for (const char* n : {"1", "2", "3"}) {
      const auto it = results[m].devices.find(n);
      if (it == results[m].devices.end()) {
        h << "<td></td>";
      } else {
        std::snprintf(row, sizeof row, "<td>%.1f</td>", it->second.mpjve_cm);
        h << row;
      }
    }
    h << "</tr>\n";
  }
  h << "</table>\n<h2>Combinations</h2>\n";
  h << "<div class=\"picker\">combination <select id=\"combo\" onchange=\"pick()\"><option value=\"all\">all</option>";
  for (const LocationSet& c : o.combinations) h << "<option>" << c.name() << "</option>";
  h << "</select>";
  if (methods.size() > 1) {
    h << " &nbsp; methods ";
    for (std::size_t m = 0; m < methods.size(); ++m)
      h << "<label><input type=\"checkbox\" class=\"method\" value=\"" << m << "\" checked onchange=\"pick()\"> "
        << html_escape(methods[m]) << "</label>";
  }
  h << "</div>\n<table><tr><th>combination</th><th>devices</th>";
  for (std::size_t m = 0; m < methods.size(); ++m)
    for (const char* metric : {"MPJRE °", "MPJPE cm", "MPJVE cm", "jitter 10² m/s³"})
      h << "<th class=\"m" << m << "\">" << (methods.size() > 1 ? html_escape(methods[m]) + "<br>" : "") << metric
        << "</th>";
  h << "</tr>\n";
  const auto cells = [&](const PoseErrors& e, std::size_t m) {
    std::snprintf(row, sizeof row,
                  "<td class=\"m%zu\">%.1f</td><td class=\"m%zu\">%.1f</td><td class=\"m%zu\">%.1f</td><td "
                  "class=\"m%zu\">%.2f</td>",
                  m, e.mpjre_deg, m, e.mpjpe_cm, m, e.mpjve_cm, m, e.jitter);
    h << row;
  };
  for (const LocationSet& c : o.combinations) {
    h << "<tr class=\"combo\" data-combo=\"" << c.name() << "\"><td><a href=\"#" << c.name() << "\">" << c.name()
      << "</a></td><td>" << c.size() << "</td>";
    for (std::size_t m = 0; m < methods.size(); ++m) cells(results[m].combinations.at(c.name()), m);
    h << "</tr>\n";
  }
  for (const auto& [n, e] : results.front().devices) {
    h << "<tr><th>" << n << "-device mean</th><td></td>";
    for (std::size_t m = 0; m < methods.size(); ++m) cells(results[m].devices.at(n), m);
    h << "</tr>\n";
  }
  h << "</table>\n<h2>Figures</h2>\n";
  for (const char* f : {"accuracy_by_group", "accuracy_by_region"})
    h << "<figure><a href=\"figures/" << f << ".svg\"><img src=\"figures/" << f << ".png\" width=\"450\" alt=\"" << f
      << "\"></a><figcaption><a href=\"figures/" << f << ".svg\">SVG</a> · <a href=\"figures/" << f
      << ".pdf\">PDF</a></figcaption></figure>\n";
  h << "<figure><a href=\"figures/sample_meshes.svg\"><img src=\"figures/sample_meshes.png\" width=\"900\" "
       "alt=\"sample mesh predictions\"></a><figcaption><a href=\"figures/sample_meshes.svg\">SVG</a> · <a "
       "href=\"figures/sample_meshes.pdf\">PDF</a></figcaption></figure>\n";
  if (trajectories)
    h << "<figure><a href=\"figures/trajectories.svg\"><img src=\"figures/trajectories.png\" width=\"900\" "
         "alt=\"top-view root paths\"></a><figcaption><a href=\"figures/trajectories.svg\">SVG</a> · <a "
         "href=\"figures/trajectories.pdf\">PDF</a></figcaption></figure>\n";
  h << "<h2>Videos</h2>\n";
  for (const LocationSet& c : o.combinations) {
    h << "<section class=\"combo\" data-combo=\"" << c.name() << "\"><h3 id=\"" << c.name() << "\">" << c.name()
      << "</h3>\n<div class=\"grid\">\n";
    for (const Item& it : items)
      if (it.combination == c)
        h << "<div class=\"card\"><video controls preload=\"none\" poster=\"" << it.rel_thumb << "\" src=\""
          << it.rel_video << "\"></video><br>" << html_escape(it.sequence->name) << "</div>\n";
    h << "</div></section>\n";
  }
  h << "<script>function pick(){const c=document.getElementById('combo').value;"
       "document.querySelectorAll('.combo').forEach(e=>{e.hidden=c!=='all'&&e.dataset.combo!==c;});"
       "document.querySelectorAll('input.method').forEach(b=>{document.querySelectorAll('.m'+b.value).forEach(e=>{"
       "e.hidden=!b.checked;});});}</script>\n";
  h << "</body></html>\n";
  write_atomically(out / "index.html", h.str());
}

}  // namespace

namespace {
std::optional<std::pair<int, int>> difference_indices(const ReportOptions& o, const std::vector<ReportMethod>& methods);
}  // namespace

void check_sequence_name(const std::string& name, const std::string& what) {
  static const std::regex safe("[A-Za-z0-9_.-]+");
  if (!std::regex_match(name, safe) || name == "." || name == "..")
    throw InputError(what + " '" + name + "': use letters, digits, _ . - (a plain file name, not . or ..)");
}

void check_report_methods(const ReportOptions& o) {
  const std::vector<ReportMethod> methods = report_methods(o);
  if (methods.size() > static_cast<std::size_t>(kMaxMethodsPerVideo))
    throw OptionError("method", "\x1f: " + std::to_string(methods.size()) + " methods, a report shows at most " +
                                    std::to_string(kMaxMethodsPerVideo) + " side by side");
  for (std::size_t i = 0; i < methods.size(); ++i) {
    check_method_name(methods[i].name, "method name");
    for (std::size_t k = 0; k < i; ++k)
      if (methods[k].name == methods[i].name)
        throw OptionError("method", "\x1f: the name '" + methods[i].name + "' is given twice");
  }
  difference_indices(o, methods);
}


namespace {

// Everything about the options that can be wrong, before any prediction or file is made.
void check_report_options(const ReportOptions& o) {
  check_report_methods(o);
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
// the digest of what all items share (methods, body, options).
std::vector<Item> make_items(const ReportOptions& o, const MethodSources& sources, const fs::path& out,
                             const std::string& common) {
  const std::vector<ReportMethod>& methods = sources.methods();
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
    const std::string key = s.key.empty() ? s.name : s.key;
    for (const LocationSet& c : o.combinations) {
      Item it;
      it.sequence = &s;
      it.combination = c;
      it.rel_video = "videos/" + s.name + "/" + c.name() + ".mp4";
      it.rel_thumb = "thumbs/" + s.name + "/" + c.name() + ".png";
      it.video = out / it.rel_video;
      it.thumb = out / it.rel_thumb;
      for (const ReportMethod& m : methods) {
        it.grid_thumbs.emplace_back();
        // One method: COMBO@PERMILLE.png (as reports before methods); several: COMBO@PERMILLE.METHOD.png.
        for (const double f : grid_fractions(o))
          it.grid_thumbs.back().push_back(out / "thumbs" / s.name /
                                          (c.name() + "@" + std::to_string(std::lround(f * 1000)) +
                                           (methods.size() > 1 ? "." + m.name : "") + ".png"));
        it.predictions.push_back(out / "predictions" / m.name / key / (c.name() + ".npz"));
      }
      it.json = out / "items" / s.name / (c.name() + ".json");
      Digest d = md;
      d.text(c.name());
      d.text(common);
      d.text(sources.item_digest(s, c));
      it.stamp = d.hex();
      items.push_back(std::move(it));
    }
  }
  return items;
}

// The difference panel's method indices, from the names in the options.
std::optional<std::pair<int, int>> difference_indices(const ReportOptions& o, const std::vector<ReportMethod>& methods) {
  if (!o.difference) return std::nullopt;
  const auto index = [&](const std::string& name) {
    for (std::size_t i = 0; i < methods.size(); ++i)
      if (methods[i].name == name) return static_cast<int>(i);
    std::string names;
    for (const ReportMethod& m : methods) names += (names.empty() ? "" : ", ") + m.name;
    throw OptionError("difference", "\x1f: '" + name + "' is not one of the report's methods (" + names + ")");
  };
  const int a = index(o.difference->first), b = index(o.difference->second);
  if (a == b) throw OptionError("difference", "\x1f: compares two different methods (got '" + o.difference->first + "' twice)");
  return std::make_pair(a, b);
}

// What rendering one item needs and keeps between items: the methods' sources (each sequence's truth and
// IMUs made once) and the thumbnail renderer.
struct ItemRenderer {
  const BodyModel& body;
  const ReportOptions& o;
  MethodSources& sources;
  std::optional<std::pair<int, int>> difference;
  std::unique_ptr<Renderer> thumbs;

  // Predicts, writes the video, thumbnails, predictions and (last: it marks the item finished) the item's
  // json. Returns the frames rendered.
  int render(const Item& it) {
    const Motion& truth = sources.truth(*it.sequence);
    const std::vector<Motion> preds = sources.predict(*it.sequence, it.combination);
    const std::vector<ReportMethod>& methods = sources.methods();
    ensure_directory(it.video.parent_path().string());
    ensure_directory(it.thumb.parent_path().string());
    ComparisonOptions vo = o.video;
    vo.combination = it.combination.name();
    vo.title = it.sequence->name;
    const int poster_frame = frame_at(o.thumbnail_at, truth.frame_count());
    Image poster;
    const auto keep_poster = [&](int f, const Image& frame) {
      if (f == poster_frame) poster = frame.with_channels(3);
    };
    std::vector<PoseErrors> errors;
    if (methods.size() == 1 && !difference) {  // both bodies in one scene, the second row if asked
      vo.world = o.space == "world" || (o.space.empty() && has_root_translation(preds.front()));
      errors.push_back(write_comparison_video(body, truth, preds.front(), vo, it.video.string(), {}, keep_poster));
    } else {
      MethodsVideoOptions mo;
      mo.video = vo;
      mo.difference = difference;
      std::vector<MethodPrediction> shown;
      for (std::size_t m = 0; m < methods.size(); ++m) shown.push_back({methods[m].name, preds[m]});
      errors = write_methods_video(body, truth, std::move(shown), mo, it.video.string(), keep_poster);
    }
    write_png(poster.resized(kThumbW, kThumbH), it.thumb.string());  // the page shows the video at this size
    if (!thumbs) thumbs = std::make_unique<Renderer>(o.video.gl, RenderSettings{kGridW, kGridH, o.video.anti_aliasing});
    const std::vector<double> fractions = grid_fractions(o);
    for (std::size_t m = 0; m < methods.size(); ++m) {
      for (std::size_t g = 0; g < fractions.size(); ++g) {
        const int f = frame_at(fractions[g], truth.frame_count());
        write_png(thumbs
                      ->render(comparison_scene(body, truth.frames[f], preds[m].frames[f], o.video, o.video.view,
                                                static_cast<double>(kGridW) / kGridH))
                      .with_channels(3),
                  it.grid_thumbs[m][g].string());
      }
      ensure_directory(it.predictions[m].parent_path().string());
      write_amass_motion(preds[m], it.predictions[m].string(), /*float32=*/true);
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
    j["methods"] = nlohmann::ordered_json::array();
    for (std::size_t m = 0; m < methods.size(); ++m) {
      nlohmann::ordered_json e;
      e["name"] = methods[m].name;
      e["prediction"] = fs::path(it.predictions[m]).lexically_relative(o.out_dir).generic_string();
      e["errors"] = nlohmann::ordered_json::parse(pose_errors_json(errors[m]));
      j["methods"].push_back(std::move(e));
    }
    write_atomically(it.json, j.dump(2) + "\n");
    return truth.frame_count();
  }
};

// comparison.json: the methods side by side, per combination, group and device count, the four metrics.
std::string comparison_json(const std::vector<std::string>& methods, const std::vector<EvalResults>& results) {
  nlohmann::ordered_json j;
  j["methods"] = methods;
  const auto metrics = [](const PoseErrors& e) {
    nlohmann::ordered_json m;
    m["mpjre_deg"] = e.mpjre_deg;
    m["mpjpe_cm"] = e.mpjpe_cm;
    m["mpjve_cm"] = e.mpjve_cm;
    m["jitter"] = e.jitter;
    return m;
  };
  for (const char* part : {"combinations", "groups", "devices"}) {
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    const auto of = [&](const EvalResults& r) -> const std::map<std::string, PoseErrors>& {
      return std::string(part) == "combinations" ? r.combinations : std::string(part) == "groups" ? r.groups : r.devices;
    };
    for (const auto& [name, e] : of(results.front())) {
      nlohmann::ordered_json row;
      for (std::size_t m = 0; m < methods.size(); ++m)
        if (of(results[m]).count(name)) row[methods[m]] = metrics(of(results[m]).at(name));
      p[name] = std::move(row);
    }
    j[part] = std::move(p);
  }
  return j.dump(2) + "\n";
}

// results.json (the first method), results/METHOD.json and comparison.json (several methods), the figures,
// the mesh grid and index.html, when every item (of every shard) is finished: checked and written under one
// lock, so that runs finishing together cannot interleave, and the last to finish sees every item. Returns
// whether they were written.
bool write_summary(const std::vector<Item>& items, const ReportOptions& o, MethodSources& sources,
                   const fs::path& out) {
  const FileLock summary_lock = FileLock::acquire((out / ".summary.lock").string());
  const std::vector<ReportMethod>& methods = sources.methods();
  std::vector<std::map<std::string, std::vector<PoseErrors>>> per_combo(methods.size());
  for (const Item& it : items) {
    std::vector<PoseErrors> e;
    if (!finished(it, &e)) return false;
    for (std::size_t m = 0; m < methods.size(); ++m) per_combo[m][it.combination.name()].push_back(e[m]);
  }
  std::vector<int> frames_25hz;
  long frames = 0;
  for (const ReportSequence& s : o.sequences) {
    frames_25hz.push_back(static_cast<int>(resampled_count(s.motion.frame_count(), s.motion.fps, kModelFps)));
    frames += frames_25hz.back();
  }
  std::vector<std::string> names;
  std::vector<EvalResults> results;
  std::vector<FigureSeries> series;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    EvalResults r;
    r.sequences = static_cast<int>(o.sequences.size());
    r.refined = o.refine;
    r.online = o.online;
    r.recorded_imus = !o.sequences.empty() && o.sequences.front().imu.has_value();  // all or none (checked)
    r.frames = frames;
    aggregate_results(per_combo[m], o.combinations, r);
    names.push_back(methods[m].name);
    results.push_back(r);
    series.push_back({methods.size() > 1 ? methods[m].name : o.label, r});
  }
  write_results_json(results.front(), (out / "results.json").string());
  if (methods.size() > 1) {
    ensure_directory((out / "results").string());
    for (std::size_t m = 0; m < methods.size(); ++m)
      write_results_json(results[m], (out / "results" / (names[m] + ".json")).string());
    write_atomically(out / "comparison.json", comparison_json(names, results));
  }
  write_figures(series, (out / "figures").string());
  write_sample_grid(items, o, names, frames_25hz, out / "figures");
  const bool trajectories = write_trajectory_grid(items, o, sources, out / "figures");
  write_index(items, names, results, o, out, trajectories);
  return true;
}

}  // namespace

ReportSummary run_report(const BodyModel& body, const ReportOptions& o,
                         const std::function<void(int, int, long)>& progress) {
  check_report_options(o);
  const fs::path out(o.out_dir);
  MethodSources sources(body, o);  // a bad method (model, folder, missing file) leaves no folder behind
  const std::optional<std::pair<int, int>> difference = difference_indices(o, sources.methods());
  prepare_output_folder(out);
  std::string common = sources.digest() + "/" + body_digest(body) + "/" + video_digest(o.video) + "/" +
                       std::to_string(o.thumbnail_at) + (difference ? "/difference " + std::to_string(difference->first) +
                                                                          "," + std::to_string(difference->second)
                                                                    : std::string());
  for (const double f : grid_fractions(o)) common += "/" + std::to_string(f);
  if (!o.space.empty()) common += "/space " + o.space;
  const std::vector<Item> items = make_items(o, sources, out, common);
  ReportSummary summary;
  std::vector<const Item*> mine;
  for (std::size_t i = 0; i < items.size(); ++i)
    if (static_cast<int>(i % o.shards) == o.shard - 1) mine.push_back(&items[i]);
  summary.items = static_cast<int>(mine.size());
  ItemRenderer renderer{body, o, sources, difference, nullptr};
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
  summary.complete = write_summary(items, o, sources, out);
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
    s.key = fs::path(f).lexically_relative(motions_dir).replace_extension().generic_string();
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
                                                "aa",           "out",          "methods",
                                                "difference"};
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
    if (j.contains("methods")) {
      if (j.contains("model")) throw InputError(path + ": give \"model\" or \"methods\", not both");
      if (!j["methods"].is_array() || j["methods"].empty())
        throw InputError(path + ":methods: expected a list of 1 to 4 methods");
      for (std::size_t i = 0; i < j["methods"].size(); ++i) {
        const nlohmann::json& mj = j["methods"][i];
        const std::string where = path + ":methods[" + std::to_string(i) + "]";
        if (!mj.is_object()) throw InputError(where + ": expected {\"name\", \"model\" | \"predictions\" | \"mean_pose\"}");
        for (const auto& [k, v] : mj.items())
          if (k != "name" && k != "model" && k != "predictions" && k != "mean_pose" && k != "fps" && k != "heading")
            throw InputError(where + ": unknown key '" + k + "'");
        ReportMethod m;
        m.name = mj.value("name", std::string());
        check_method_name(m.name, where + ": name");
        const int kinds = static_cast<int>(mj.contains("model")) + static_cast<int>(mj.contains("predictions")) +
                          static_cast<int>(mj.contains("mean_pose"));
        if (kinds != 1) throw InputError(where + ": give one of \"model\", \"predictions\", \"mean_pose\"");
        if (mj.contains("model")) {
          m.kind = ReportMethod::Kind::model;
          const std::string file = mj["model"].get<std::string>();
          m.path = file.empty() ? "" : resolve(file);  // "": the shipped model
        } else if (mj.contains("predictions")) {
          m.kind = ReportMethod::Kind::predictions;
          m.path = resolve(mj["predictions"].get<std::string>());
        } else {
          m.kind = ReportMethod::Kind::mean_pose;
          m.path = resolve(mj["mean_pose"].get<std::string>());
        }
        if (mj.contains("fps")) {
          m.prediction_fps = mj["fps"].get<double>();
          if (!(m.prediction_fps >= 1 && m.prediction_fps <= 1000)) throw InputError(where + ":fps: expected 1 to 1000");
        }
        if (mj.contains("heading")) {
          const std::string h = mj["heading"].get<std::string>();
          if (h != "calibrated" && h != "as-recorded")
            throw InputError(where + ":heading: expected calibrated or as-recorded (got '" + h + "')");
          m.prediction_heading = parse_heading_mode(h);
        }
        o.methods.push_back(std::move(m));
      }
    }
    if (j.contains("difference")) {
      const nlohmann::json& d = j["difference"];
      if (!d.is_array() || d.size() != 2 || !d[0].is_string() || !d[1].is_string())
        throw InputError(path + ":difference: expected [\"A\", \"B\"] (two method names)");
      o.difference = std::make_pair(d[0].get<std::string>(), d[1].get<std::string>());
    }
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
