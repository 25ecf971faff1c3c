#include "imuposer/scoring/regression_gate.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "imuposer/core/error.h"

#include "imuposer/core/text_file.h"
#include "imuposer/imu/device_model.h"

namespace imuposer {

RegressionThreshold parse_regression_threshold(const std::string& text) {
  RegressionThreshold t;
  std::string number;
  if (text.size() > 1 && text.back() == '%') {
    number = text.substr(0, text.size() - 1);
  } else if (text.size() > 2 && text.compare(text.size() - 2, 2, "cm") == 0) {
    number = text.substr(0, text.size() - 2);
    t.percent = false;
  } else {
    throw InputError("'" + text + "': expected a percentage or centimetres, e.g. 5% or 0.3cm");
  }
  std::size_t used = 0;
  try {
    t.value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != number.size() || !std::isfinite(t.value) || t.value < 0 || t.value > 1e6)
    throw InputError("'" + text + "': expected a number ≥ 0 before % or cm, e.g. 5% or 0.3cm");
  return t;
}

std::string threshold_name(const RegressionThreshold& t) {
  std::ostringstream o;
  o << t.value << (t.percent ? "%" : " cm");
  return o.str();
}

RegressionReport compare_results(const EvalResults& baseline, const EvalResults& now, const RegressionThreshold& t) {
  RegressionReport r;
  r.threshold = t;
  for (const LocationSet& c : supported_combinations()) {
    const auto b = baseline.combinations.find(c.name());
    const auto n = now.combinations.find(c.name());
    if (b == baseline.combinations.end() && n == now.combinations.end()) continue;
    if (n == now.combinations.end()) {
      r.only_baseline.push_back(c.name());
      continue;
    }
    if (b == baseline.combinations.end()) {
      r.only_now.push_back(c.name());
      continue;
    }
    CombinationChange cc;
    cc.combination = c.name();
    struct Metric {
      const char* name;
      double PoseErrors::*member;
      bool centimetres;  // gated by a threshold in cm too
    };
    static constexpr Metric metrics[] = {{"mpjve_cm", &PoseErrors::mpjve_cm, true},
                                         {"mpjpe_cm", &PoseErrors::mpjpe_cm, true},
                                         {"mpjre_deg", &PoseErrors::mpjre_deg, false},
                                         {"jitter", &PoseErrors::jitter, false}};
    for (const Metric& metric : metrics) {
      MetricChange m;
      m.metric = metric.name;
      m.baseline = b->second.*metric.member;
      m.now = n->second.*metric.member;
      m.gated = t.percent || metric.centimetres;
      const double rise = m.now - m.baseline;
      m.regressed = m.gated && (t.percent ? m.baseline > 0 && rise / m.baseline * 100 > t.value : rise > t.value);
      cc.regressed = cc.regressed || m.regressed;
      cc.metrics.push_back(m);
    }
    r.regressed += cc.regressed ? 1 : 0;
    r.combinations.push_back(std::move(cc));
  }
  return r;
}

void write_regression_report(const RegressionReport& r, const std::string& baseline_dir, const std::string& dir,
                             const std::map<std::string, std::string>& images) {
  const auto fmt = [](double v, int digits) {
    char b[32];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return std::string(b);
  };
  std::ostringstream md;
  md << "# Regressions against " << baseline_dir << "\n\n"
     << r.regressed << " of " << r.combinations.size() << " combinations regressed past " << threshold_name(r.threshold)
     << (r.threshold.percent ? " (any metric)" : " (MPJVE or MPJPE)") << ".\n\n"
     << "| combination | MPJVE cm | MPJPE cm | MPJRE ° | jitter | |\n|---|---|---|---|---|---|\n";
  nlohmann::ordered_json j;
  j["baseline"] = baseline_dir;
  j["threshold"] = threshold_name(r.threshold);
  j["regressed"] = r.regressed;
  j["combinations"] = nlohmann::ordered_json::array();
  for (const bool regressed_first : {true, false})
    for (const CombinationChange& c : r.combinations) {
      if (c.regressed != regressed_first) continue;
      md << "| " << c.combination;
      for (const MetricChange& m : c.metrics) {
        const double change = m.now - m.baseline;
        md << " | " << fmt(m.baseline, m.metric == "jitter" ? 2 : 1) << " → " << fmt(m.now, m.metric == "jitter" ? 2 : 1)
           << " (" << (change >= 0 ? "+" : "") << fmt(change, 2) << ")" << (m.regressed ? " **worse**" : "");
      }
      md << " | " << (c.regressed ? "regressed" : "") << " |\n";
    }
  for (const CombinationChange& c : r.combinations) {
    nlohmann::ordered_json e;
    e["combination"] = c.combination;
    e["regressed"] = c.regressed;
    if (images.count(c.combination)) e["image"] = images.at(c.combination);
    for (const MetricChange& m : c.metrics)
      e["metrics"][m.metric] = {{"baseline", m.baseline}, {"now", m.now}, {"change", m.now - m.baseline},
                                {"gated", m.gated}, {"regressed", m.regressed}};
    j["combinations"].push_back(e);
  }
  if (!images.empty()) {
    md << "\n## Worst frames\n\nEach regressed combination at the frame whose MPJVE rose most: ground truth | baseline | now | "
          "now's per-vertex error minus the baseline's (red: worse now).\n\n";
    for (const auto& [combination, image] : images) md << "### " << combination << "\n\n![" << combination << "](" << image << ")\n\n";
  }
  j["only_baseline"] = r.only_baseline;
  j["only_now"] = r.only_now;
  if (!r.only_baseline.empty()) {
    md << "\nScored in the baseline only:";
    for (const std::string& c : r.only_baseline) md << " " << c;
    md << "\n";
  }
  if (!r.only_now.empty()) {
    md << "\nScored now only:";
    for (const std::string& c : r.only_now) md << " " << c;
    md << "\n";
  }
  const std::filesystem::path d(dir);
  write_text_file((d / "regressions.md").string(), md.str());
  write_text_file((d / "regressions.json").string(), j.dump(2) + "\n");
}

}  // namespace imuposer
