// Reports: outputs and their agreement with results.json (figure values, table), resuming an
// interrupted run without redoing finished items, shards adding up to one unsharded run, and bad
// specs, folders and names.
#include "imuposer/report/report.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/image_io.h"
#include "imuposer/core/text_file.h"
#include "imuposer/figures/figures.h"
#include "imuposer/video/video_reader.h"
#include "test_support.h"

namespace imuposer {
namespace {

namespace fs = std::filesystem;
using test::error_of;

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ReportOptions small_report(const fs::path& out) {
  ReportOptions o;
  o.sequences = {{"walk_a", test::walking_motion(60, 30, 0.0), std::nullopt, ""},
                 {"walk_b", test::walking_motion(45, 30, 0.9), std::nullopt, ""}};
  o.combinations = {parse_location_set("lw"), parse_location_set("rp_h"), parse_location_set("lw_rp_h")};
  o.video.width = 160;
  o.video.height = 90;
  o.out_dir = out.string();
  return o;
}

TEST(Report, WritesEveryOutputAndFiguresAgreeWithResults) {
  const fs::path out = test::scratch_dir() / "r";
  ReportOptions o = small_report(out);
  o.grid_frames = {0.2, 0.8};
  const ReportSummary s = run_report(body(), o);
  EXPECT_EQ(s.items, 6);
  EXPECT_EQ(s.rendered, 6);
  EXPECT_TRUE(s.complete);
  for (const char* f : {"index.html", "results.json", "figures/accuracy_by_group.svg", "figures/accuracy_by_group.png",
                        "figures/accuracy_by_region.svg", "figures/accuracy_by_region.png", "figures/sample_meshes.png",
                        "figures/sample_meshes.svg", "figures/sample_meshes.pdf", "figures/accuracy_by_group.pdf", "figures/table.md", "figures/table.tex", "figures/table.csv",
                        "videos/walk_b/rp_h.mp4", "thumbs/walk_a/lw.png", "thumbs/walk_a/lw@200.png",
                        "thumbs/walk_b/rp_h@800.png", "items/walk_a/lw_rp_h.json"})
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  const EvalResults r = parse_results_json(slurp(out / "results.json"), "results.json");
  ASSERT_EQ(r.combinations.size(), 3u);
  // The group figure draws exactly the groups' MPJVE of results.json.
  const std::vector<FigureSeries> series = {{"report", r}};
  const std::vector<std::string> groups = figure_groups(series);
  const std::vector<std::vector<double>> v = group_figure_values(series);
  ASSERT_EQ(groups.size(), 3u);  // wrist, pocket+head, wrist+pocket+head
  for (std::size_t g = 0; g < groups.size(); ++g) EXPECT_EQ(v[0][g], r.groups.at(groups[g]).mpjve_cm) << groups[g];
  // The CSV table carries results.json's numbers (4 decimals).
  std::istringstream csv(slurp(out / "figures" / "table.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "series,combination,mpjre_deg,mpjpe_cm,mpjve_cm,jitter");
  int rows = 0;
  while (std::getline(csv, line)) {
    std::stringstream cells(line);
    std::string label, combo, cell;
    std::getline(cells, label, ',');
    std::getline(cells, combo, ',');
    double vals[4];
    for (double& x : vals) {
      std::getline(cells, cell, ',');
      x = std::stod(cell);
    }
    const PoseErrors& e = r.combinations.count(combo) ? r.combinations.at(combo) : r.devices.at(combo.substr(0, 1));
    EXPECT_NEAR(vals[0], e.mpjre_deg, 5e-5) << combo;
    EXPECT_NEAR(vals[2], e.mpjve_cm, 5e-5) << combo;
    ++rows;
  }
  EXPECT_EQ(rows, 3 + 3);  // the combinations, then 1/2/3-device means
  // index.html plays every video in place.
  const std::string html = slurp(out / "index.html");
  EXPECT_NE(
      html.find(
          "<video controls preload=\"none\" poster=\"thumbs/walk_b/lw_rp_h.png\" src=\"videos/walk_b/lw_rp_h.mp4\">"),
      std::string::npos);
  // The poster is the video's own frame at thumbnail_at (0.375), overlay and all, at the page's 320×180
  // (this video is 160×90); the mesh grid's cells are rendered at 640×360.
  const Image poster = read_png((out / "thumbs" / "walk_a" / "lw.png").string());
  ASSERT_EQ(poster.width, 320);
  ASSERT_EQ(poster.height, 180);
  std::vector<Image> frames;
  read_video((out / "videos" / "walk_a" / "lw.mp4").string(), [&](const Image& f) { frames.push_back(f); });
  ASSERT_EQ(frames.size(), 50u);  // 60 frames at 30 fps → 2 s at 25 Hz
  const double at_poster = test::mean_abs_difference(frames[18].resized(320, 180), poster);  // round(0.375 · 49)
  EXPECT_LT(at_poster, 4.0);  // H.264's loss
  EXPECT_LT(at_poster, test::mean_abs_difference(frames[40].resized(320, 180), poster));
  const Image cell = read_png((out / "thumbs" / "walk_a" / "lw@200.png").string());
  EXPECT_EQ(cell.width, 640);
  EXPECT_EQ(cell.height, 360);
}

TEST(Report, AnInterruptedRunResumesWithoutRedoingFinishedItems) {
  const fs::path out = test::scratch_dir() / "r";
  const ReportOptions o = small_report(out);
  // Interrupt after the second finished item (an exception out of the progress callback).
  EXPECT_THROW(run_report(body(), o,
                          [](int done, int, long) {
                            if (done == 2) throw std::runtime_error("interrupted");
                          }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(out / "results.json"));
  const auto before = fs::last_write_time(out / "videos" / "walk_a" / "lw.mp4");
  const ReportSummary s = run_report(body(), o);
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.rendered, 4);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(fs::last_write_time(out / "videos" / "walk_a" / "lw.mp4"), before);
  // A changed input (refinement off) makes every item stale.
  ReportOptions raw = o;
  raw.refine = false;
  EXPECT_EQ(run_report(body(), raw).rendered, 6);
}

TEST(Report, TwoShardsGiveExactlyTheUnshardedOutputs) {
  const fs::path dir = test::scratch_dir();
  run_report(body(), small_report(dir / "whole"));
  ReportOptions a = small_report(dir / "sharded"), b = a;
  a.shard = 1;
  a.shards = b.shards = 2;
  b.shard = 2;
  const ReportSummary sa = run_report(body(), a);
  EXPECT_EQ(sa.items, 3);
  EXPECT_FALSE(sa.complete);
  const ReportSummary sb = run_report(body(), b);
  EXPECT_TRUE(sb.complete);
  std::vector<std::string> whole, sharded;
  for (const auto& e : fs::recursive_directory_iterator(dir / "whole"))
    if (e.is_regular_file()) whole.push_back(fs::relative(e.path(), dir / "whole").string());
  for (const auto& e : fs::recursive_directory_iterator(dir / "sharded"))
    if (e.is_regular_file()) sharded.push_back(fs::relative(e.path(), dir / "sharded").string());
  std::sort(whole.begin(), whole.end());
  std::sort(sharded.begin(), sharded.end());
  EXPECT_EQ(whole, sharded);
  for (const std::string& f : whole) EXPECT_EQ(slurp(dir / "whole" / f), slurp(dir / "sharded" / f)) << f;
}

TEST(Report, BadSpecsFoldersAndNames) {
  const fs::path dir = test::scratch_dir();
  write_amass_motion(test::walking_motion(30, 30, 0), (dir / "m.npz").string());
  const auto spec = [&](const std::string& text) {
    std::ofstream(dir / "spec.json") << text;
    return (dir / "spec.json").string();
  };
  EXPECT_NE(error_of([&] {
              read_report_spec(spec(R"({"sequences": ["m.npz"], "combinations": ["lw_rw_lp_rp_h"]})"), body());
            }).find("'lw_rw_lp_rp_h' is not one of the 24"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_report_spec(spec(R"({"sequences": ["gone.npz"]})"), body());
            }).find("gone.npz: no such file"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_report_spec(spec(R"({"sequences": ["m.npz"], "colour": "red"})"), body());
            }).find("unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_report_spec(spec(R"({"sequences": ["m.npz"], "grid_frames": [1.5]})"), body());
            }).find("grid_frames: fractions"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_report_spec(spec(R"({"sequences": ["m.npz"], "aa": "msaa8"})"), body());
            }).find("spec.json:aa: unknown anti-aliasing 'msaa8'"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_report_spec(spec(R"({"sequences": ["m.npz"], "view": "back"})"), body());
            }).find("spec.json:view: unknown view 'back'"),
            std::string::npos);
  const ReportOptions ok = read_report_spec(
      spec(
          R"({"sequences": ["m.npz", {"name": "again", "motion": "m.npz"}], "combinations": ["h"], "size": "160x90", "aa": "msaa4"})"),
      body());
  EXPECT_EQ(ok.sequences.size(), 2u);
  EXPECT_EQ(ok.sequences[0].name, "m");
  EXPECT_EQ(ok.video.width, 160);
  EXPECT_EQ(ok.video.anti_aliasing, AntiAliasing::msaa4);
  EXPECT_EQ(read_report_spec(spec(R"({"sequences": ["m.npz"]})"), body()).video.anti_aliasing, AntiAliasing::fxaa);
  ReportOptions o = small_report(dir / "x");
  o.sequences[1].name = "bad name";
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("sequence name 'bad name'"), std::string::npos);
  o = small_report("/proc/imuposer_report");
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("/proc/imuposer_report: cannot create the folder"),
            std::string::npos);
  int shard = 0, shards = 0;
  EXPECT_NE(error_of([&] { parse_shard("3/2", shard, shards); }).find("K must be 1 … N"), std::string::npos);
  parse_shard("2/5", shard, shards);
  EXPECT_EQ(shard, 2);
  EXPECT_EQ(shards, 5);
}

// Issue 11: a report of all 24 combinations gives byte-identical videos run after run, and each
// equals the video its item gives when rendered alone (garbled labels showed up in some items only).
TEST(Report, TwentyFourItemsRepeatByteForByteAndMatchTheirItemsRenderedAlone) {
  const fs::path dir = test::scratch_dir();
  const auto report = [&](const fs::path& out, std::vector<LocationSet> combos) {
    ReportOptions o;
    o.sequences = {{"walk", test::walking_motion(12, 25, 0.3), std::nullopt, ""}};
    o.combinations = std::move(combos);
    o.video.width = 192;
    o.video.height = 108;
    o.out_dir = out.string();
    EXPECT_TRUE(run_report(body(), o).complete);
  };
  report(dir / "a", supported_combinations());
  report(dir / "b", supported_combinations());
  for (const LocationSet& c : supported_combinations()) {
    const fs::path v = fs::path("videos") / "walk" / (c.name() + ".mp4");
    EXPECT_EQ(slurp(dir / "a" / v), slurp(dir / "b" / v)) << c.name() << ": two runs differ";
  }
  for (const char* alone : {"lw_rw_rp", "h", "lw_rp_h"}) {
    report(dir / alone, {parse_location_set(alone)});
    const fs::path v = fs::path("videos") / "walk" / (std::string(alone) + ".mp4");
    EXPECT_EQ(slurp(dir / "a" / v), slurp(dir / alone / v)) << alone << ": differs from the item rendered alone";
  }
}

TEST(Report, ADamagedVideoIsRenderedAgainNotSkipped) {
  const fs::path out = test::scratch_dir() / "r";
  const ReportOptions o = small_report(out);
  ASSERT_TRUE(run_report(body(), o).complete);
  const fs::path cut = out / "videos" / "walk_a" / "lw.mp4", grown = out / "videos" / "walk_b" / "rp_h.mp4";
  fs::resize_file(cut, fs::file_size(cut) / 2);             // a box overruns the file
  std::ofstream(grown, std::ios::app) << "trailing bytes";  // the file is not the recorded one
  std::ofstream(temporary_path_for(cut.string())) << "left by a killed run";
  const ReportSummary s = run_report(body(), o);
  EXPECT_EQ(s.rendered, 2);
  EXPECT_EQ(s.skipped, 4);
  EXPECT_NO_THROW(probe_video(cut.string()));
  for (const auto& e : fs::directory_iterator(cut.parent_path()))
    EXPECT_NE(e.path().filename().string()[0], '.') << "left: " << e.path();
}

TEST(Report, AnotherBodyMakesEveryItemStale) {
  const fs::path out = test::scratch_dir() / "r";
  const ReportOptions o = small_report(out);
  run_report(body(), o);
  BodyModel taller = body();
  taller.v_template *= 1.05;
  EXPECT_EQ(run_report(taller, o).rendered, 6);
  EXPECT_EQ(run_report(taller, o).skipped, 6);
}

TEST(Report, RefusesRepeatedCombinationsDotNamesAndBadNumbersBeforeAnyWork) {
  const fs::path dir = test::scratch_dir();
  ReportOptions o = small_report(dir / "dup");
  o.combinations = {parse_location_set("lw_h"), parse_location_set("h_lw")};
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("combination lw_h is listed twice"), std::string::npos);
  for (const char* name : {".", ".."}) {
    o = small_report(dir / "dots");
    o.sequences[0].name = name;
    EXPECT_NE(error_of([&] { run_report(body(), o); }).find("not . or .."), std::string::npos) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "dots" / "videos"));
  EXPECT_FALSE(fs::exists(dir / "dots" / "lw.mp4"));
  o = small_report(dir / "crf");
  o.video.video.crf = 99;
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("crf must be 0–51 (got 99)"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "crf" / "videos"));
  write_amass_motion(test::walking_motion(30, 30, 0), (dir / "m.npz").string());
  const auto spec = [&](const std::string& text) {
    std::ofstream(dir / "spec.json") << text;
    return (dir / "spec.json").string();
  };
  const auto spec_error = [&](const std::string& text) {
    return error_of([&] { read_report_spec(spec(text), body()); });
  };
  EXPECT_NE(spec_error(R"({"sequences": ["m.npz"], "combinations": ["lw_h", "h_lw"]})")
                .find("combination 'h_lw' is listed twice (as lw_h)"),
            std::string::npos);
  EXPECT_NE(spec_error(R"({"sequences": ["m.npz"], "crf": 1e300})").find("spec.json:crf: expected a whole number 0–51"),
            std::string::npos);
  EXPECT_NE(spec_error(R"({"sequences": ["m.npz"], "crf": 20.7})").find("spec.json:crf: expected a whole number 0–51"),
            std::string::npos);
  EXPECT_NE(spec_error(R"({"sequences": ["m.npz"], "crf": 52})").find("spec.json:crf"), std::string::npos);
  EXPECT_NE(spec_error(R"({"sequences": ["m.npz"], "preset": "warp"})").find("spec.json: unknown x264 preset 'warp'"),
            std::string::npos);
  EXPECT_NE(spec_error(R"({"sequences": ["m.npz"], "size": "99999999999x2"})")
                .find("spec.json:size '99999999999x2': expected WIDTHxHEIGHT"),
            std::string::npos);
  fs::create_directories(dir / "folder.json");
  EXPECT_NE(error_of([&] {
              read_report_spec((dir / "folder.json").string(), body());
            }).find("folder.json: a folder, not a regular file"),
            std::string::npos);
  int shard = 0, shards = 0;
  EXPECT_NE(error_of([&] {
              parse_shard("1/2147483648", shard, shards);
            }).find("shard '1/2147483648': K and N must be at most"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer

namespace imuposer {
namespace {

// A single-method report's stored predictions as another method's folder: the same numbers (float32 files:
// within 1e-3 cm), a mean-pose baseline scored beside them, a changed file re-rendering its item alone, and a
// missing one refused before any work.
TEST(ReportMethods, SideBySideScoredAlikeAndStampedPerItem) {
  const fs::path dir = test::scratch_dir();
  ReportOptions single = small_report(dir / "one");
  single.combinations = {parse_location_set("lw"), parse_location_set("lw_rp_h")};
  ASSERT_TRUE(run_report(body(), single).complete);
  ASSERT_TRUE(fs::is_regular_file(dir / "one" / "predictions" / "report" / "walk_a" / "lw.npz"));
  fs::create_directories(dir / "train");
  write_amass_motion(test::walking_motion(90, 30, 0.4), (dir / "train" / "t.npz").string());

  ReportOptions o = single;
  o.out_dir = (dir / "many").string();
  o.methods = {{"ours", ReportMethod::Kind::model, ""},
               {"copy", ReportMethod::Kind::predictions, (dir / "one" / "predictions" / "report").string()},
               {"mean", ReportMethod::Kind::mean_pose, (dir / "train").string()}};
  o.difference = std::make_pair("mean", "ours");
  const ReportSummary s = run_report(body(), o);
  EXPECT_EQ(s.rendered, 4);
  ASSERT_TRUE(s.complete);
  for (const char* f : {"results/ours.json", "results/copy.json", "results/mean.json", "comparison.json",
                        "thumbs/walk_a/lw@375.copy.png", "predictions/mean/walk_b/lw_rp_h.npz", "figures/methods.md"})
    EXPECT_TRUE(fs::is_regular_file(dir / "many" / f)) << f;
  EXPECT_EQ(slurp(dir / "many" / "results.json"), slurp(dir / "many" / "results" / "ours.json"));
  const nlohmann::json c = nlohmann::json::parse(slurp(dir / "many" / "comparison.json"));
  EXPECT_EQ(c["methods"], nlohmann::json({"ours", "copy", "mean"}));
  for (const char* combo : {"lw", "lw_rp_h"}) {
    const nlohmann::json& row = c["combinations"][combo];
    EXPECT_NEAR(row["copy"]["mpjve_cm"].get<double>(), row["ours"]["mpjve_cm"].get<double>(), 1e-3) << combo;
    EXPECT_NEAR(row["copy"]["mpjre_deg"].get<double>(), row["ours"]["mpjre_deg"].get<double>(), 1e-3) << combo;
    // The mean pose: one constant prediction (no jitter), scored as any method.
    EXPECT_LT(row["mean"]["jitter"].get<double>(), 1e-6) << combo;
    EXPECT_GT(row["mean"]["mpjve_cm"].get<double>(), 0.5) << combo;
  }
  // The single report's numbers are the first method's here.
  const EvalResults one = parse_results_json(slurp(dir / "one" / "results.json"), "one");
  const EvalResults ours = parse_results_json(slurp(dir / "many" / "results.json"), "many");
  EXPECT_DOUBLE_EQ(one.combinations.at("lw").mpjve_cm, ours.combinations.at("lw").mpjve_cm);
  const std::string page = slurp(dir / "many" / "index.html");
  EXPECT_NE(page.find("class=\"method\" value=\"2\""), std::string::npos) << "a checkbox per method";
  EXPECT_NE(page.find("<option>lw_rp_h</option>"), std::string::npos) << "the combination picker";
  EXPECT_EQ(read_video((dir / "many" / "videos" / "walk_a" / "lw.mp4").string()).width, 160);

  // One prediction file changes: that item alone is rendered again.
  fs::copy_file(dir / "one" / "predictions" / "report" / "walk_a" / "lw_rp_h.npz",
                dir / "one" / "predictions" / "report" / "walk_a" / "lw.npz", fs::copy_options::overwrite_existing);
  const ReportSummary again = run_report(body(), o);
  EXPECT_EQ(again.rendered, 1);
  EXPECT_EQ(again.skipped, 3);

  // A damaged prediction file stops the report before any item, naming it.
  const fs::path damaged = dir / "one" / "predictions" / "report" / "walk_b" / "lw.npz";
  const std::string kept = slurp(damaged);
  write_text_file(damaged.string(), "not a prediction");
  o.out_dir = (dir / "damaged").string();
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("walk_b/lw.npz"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "damaged"));
  write_text_file(damaged.string(), kept);

  // A hole in a predictions folder stops the report before any work.
  fs::remove(dir / "one" / "predictions" / "report" / "walk_b" / "lw.npz");
  o.out_dir = (dir / "holed").string();
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("method 'copy': no prediction"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "holed"));
}

TEST(ReportMethods, BadMethodsAreRefusedBeforeAnyWork) {
  const fs::path dir = test::scratch_dir();
  ReportOptions o = small_report(dir / "r");
  o.methods = {{"a", ReportMethod::Kind::model, ""}, {"a", ReportMethod::Kind::model, ""}};
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("'a' is given twice"), std::string::npos);
  o.methods = std::vector<ReportMethod>(5, ReportMethod{});
  for (int i = 0; i < 5; ++i) o.methods[i].name = "m" + std::to_string(i);
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("at most 4"), std::string::npos);
  o.methods = {{"a", ReportMethod::Kind::model, ""}, {"b", ReportMethod::Kind::mean_pose, (dir / "nowhere").string()}};
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("nowhere: no such folder"), std::string::npos);
  o.methods.resize(1);
  o.difference = std::make_pair("a", "z");
  EXPECT_NE(error_of([&] { run_report(body(), o); }).find("'z' is not one of the report's methods (a)"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "r"));
  for (const char* bad : {"x", "=model", "a b=model", "x=film", "x=predictions", "x=mean-pose:", "x=model:"})
    EXPECT_THROW(parse_report_method(bad), InputError) << bad;
  EXPECT_EQ(parse_report_method("x=model").path, "");
  EXPECT_EQ(parse_report_method("x=predictions:a:b").path, "a:b");
  EXPECT_EQ(parse_report_method("m=mean-pose:train").kind, ReportMethod::Kind::mean_pose);
}

}  // namespace
}  // namespace imuposer
