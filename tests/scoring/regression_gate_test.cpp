// The CI regression gate (regression_gate.h) on hand-made results: what counts as a regression for a relative
// and an absolute threshold, combinations in one side only, and the files it writes.
#include "imuposer/scoring/regression_gate.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../figures/fixed_results.h"
#include "imuposer/core/text_file.h"
#include "test_support.h"

namespace imuposer {
namespace {

constexpr auto errors = test::headline_errors;

TEST(RegressionGate, RelativeAndAbsoluteThresholds) {
  EvalResults base, now;
  base.combinations = {{"lw", errors(10, 8, 20, 1.0)}, {"rp", errors(10, 8, 20, 1.0)}, {"h", errors(10, 8, 20, 1.0)},
                       {"lw_rp", errors(9, 7, 18, 1.0)}};
  now.combinations = {{"lw", errors(10.4, 8, 20, 1.0)},   // +4 %, +0.4 cm
                      {"rp", errors(10.2, 8, 20, 1.2)},   // jitter +20 %
                      {"h", errors(9, 7, 19, 0.9)},       // better
                      {"lw_rp_h", errors(8, 6, 16, 1.0)}};  // new
  const RegressionReport pct = compare_results(base, now, parse_regression_threshold("5%"));
  ASSERT_EQ(pct.combinations.size(), 3u);  // lw, rp, h (supported order)
  EXPECT_EQ(pct.regressed, 1);
  EXPECT_FALSE(pct.combinations[0].regressed);  // lw: 4 % < 5 %
  EXPECT_TRUE(pct.combinations[1].regressed);   // rp: jitter
  EXPECT_EQ(pct.only_baseline, std::vector<std::string>{"lw_rp"});
  EXPECT_EQ(pct.only_now, std::vector<std::string>{"lw_rp_h"});
  const RegressionReport cm = compare_results(base, now, parse_regression_threshold("0.3cm"));
  EXPECT_EQ(cm.regressed, 1);
  EXPECT_TRUE(cm.combinations[0].regressed);   // lw: +0.4 cm MPJVE
  EXPECT_FALSE(cm.combinations[1].regressed);  // rp: +0.2 cm; jitter is not gated in cm
  EXPECT_EQ(compare_results(base, base, parse_regression_threshold("0%")).regressed, 0);
  for (const char* bad : {"5", "cm", "-1%", "nan%", "1e9cm", "3 cm"})
    EXPECT_NE(test::error_of([&] { parse_regression_threshold(bad); }).find("expected"), std::string::npos) << bad;
  const auto dir = test::scratch_dir();
  write_regression_report(pct, "old", dir.string());
  const nlohmann::json j = nlohmann::json::parse(read_text_file((dir / "regressions.json").string(), "json"));
  EXPECT_EQ(j["regressed"], 1);
  EXPECT_EQ(j["threshold"], "5%");
  EXPECT_EQ(j["combinations"][1]["metrics"]["jitter"]["regressed"], true);
  const std::string md = read_text_file((dir / "regressions.md").string(), "md");
  EXPECT_NE(md.find("1 of 3 combinations regressed past 5%"), std::string::npos) << md;
  EXPECT_LT(md.find("| rp |"), md.find("| lw |"));  // the regressed first
}

}  // namespace
}  // namespace imuposer
