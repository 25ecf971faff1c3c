#include "imuposer/report/regression_images.h"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "imuposer/core/error.h"
#include "imuposer/core/image_io.h"
#include "imuposer/core/text_file.h"
#include "imuposer/figures/methods_video.h"
#include "imuposer/scoring/metrics.h"
#include "imuposer/scoring/model_input.h"
#include "imuposer/scoring/prediction_folder.h"
#include "method_sources.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {

// The prediction a report's item recorded for its first method ("" when the item or its prediction is absent).
std::string first_prediction(const fs::path& report, const std::string& sequence, const std::string& combination) {
  const fs::path item = report / "items" / sequence / (combination + ".json");
  std::error_code ec;
  if (!fs::is_regular_file(item, ec)) return "";
  try {
    const nlohmann::json j = nlohmann::json::parse(read_text_file(item.string(), "report item"));
    if (!j.contains("methods") || j["methods"].empty()) return "";
    const fs::path p = report / j["methods"][0].at("prediction").get<std::string>();
    return fs::is_regular_file(p, ec) ? p.string() : "";
  } catch (const nlohmann::json::exception&) {
    return "";
  }
}

}  // namespace

std::map<std::string, std::string> write_regression_images(const BodyModel& body, const ReportOptions& o,
                                                           const RegressionReport& gate,
                                                           const std::string& baseline_dir) {
  std::map<std::string, std::string> out;
  MethodSources sources(body, o);
  const fs::path dir = fs::path(o.out_dir) / "regressions";
  for (const CombinationChange& c : gate.combinations) {
    if (!c.regressed) continue;
    struct Worst {
      const ReportSequence* sequence = nullptr;
      int frame = 0;
      double rise = -HUGE_VAL;
      Motion baseline, now;
    } worst;
    for (const ReportSequence& s : o.sequences) {
      const std::string was = first_prediction(baseline_dir, s.name, c.combination);
      const std::string is = first_prediction(o.out_dir, s.name, c.combination);
      if (was.empty() || is.empty()) continue;
      const Motion& truth = sources.truth(s);
      Motion before = read_prediction_at_model_rate(was, kModelFps, truth.frame_count());
      Motion after = read_prediction_at_model_rate(is, kModelFps, truth.frame_count());
      const PoseErrors eb = pose_errors(body, before, truth), ea = pose_errors(body, after, truth);
      bool better = false;  // this sequence holds a worse frame than those before it
      for (int f = 0; f < truth.frame_count(); ++f) {
        const double rise = ea.frame_mpjve_cm[f] - eb.frame_mpjve_cm[f];
        if (rise > worst.rise) {
          worst.frame = f;
          worst.rise = rise;
          better = true;
        }
      }
      if (better) {  // kept once per sequence, not per frame
        worst.sequence = &s;
        worst.baseline = std::move(before);
        worst.now = std::move(after);
      }
    }
    if (!worst.sequence) continue;
    MethodsVideoOptions mo;
    mo.video = o.video;
    mo.video.width = 1280;  // readable whatever size the report's videos are (a CI report is often small)
    mo.video.height = 720;
    mo.video.combination = c.combination;
    mo.video.title = worst.sequence->name;
    mo.difference = std::make_pair(0, 1);
    MethodsFrames frames(body, sources.truth(*worst.sequence),
                         {{"baseline", std::move(worst.baseline)}, {"now", std::move(worst.now)}}, mo);
    Image image;
    frames.draw(worst.frame, image);
    ensure_directory(dir.string());
    write_png(image.with_channels(3), (dir / (c.combination + ".png")).string());
    out[c.combination] = "regressions/" + c.combination + ".png";
  }
  return out;
}

}  // namespace imuposer
