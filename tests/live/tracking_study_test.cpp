#include "imuposer/live/tracking_study.h"

#include <gtest/gtest.h>

#include "imuposer/body/body_model_io.h"
#include "imuposer/core/error.h"
#include "imuposer/motion/sample_clips.h"

namespace imuposer {
namespace {

// The study's trials from the sample clips: a walk, and a squat for sitting down and standing up
// (the open motion capture has no chair).
std::vector<std::pair<std::string, Motion>> trials() {
  std::vector<std::pair<std::string, Motion>> out;
  for (const char* want : {"walk", "squat"})
    for (auto& [name, m] : sample_clips())
      if (name == want) out.emplace_back(name, m);
  return out;
}

const BodyModel& body() {
  static const BodyModel b = load_default_body();
  return b;
}

TEST(TrackingStudy, FifteenDistinctSupportedCombinations) {
  const std::vector<Arrangement> a = study_arrangements();
  ASSERT_EQ(a.size(), 15u);
  const std::vector<LocationSet> supported = supported_combinations();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NE(std::find(supported.begin(), supported.end(), a[i].locations()), supported.end()) << a[i].name();
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(a[i].name(), a[j].name());
  }
}

// Ticks where the phone is placed wrongly other than by swapping its pocket's side.
long phone_errors_beyond_pocket_side(const DeviceScore& s) {
  long n = 0;
  for (const auto& [truth, row] : s.confusion)
    for (const auto& [got, ticks] : row) {
      const bool side_swap =
          (truth == "left_pocket" && got == "right_pocket") || (truth == "right_pocket" && got == "left_pocket");
      if (truth != got && !side_swap) n += ticks;
    }
  return n;
}

// Without noise every device is where it is, except the phone's pocket side under a worn watch: one
// watch–phone distance cannot always tell (in a squat the wrists are ~0.5 m from either pocket).
TEST(TrackingStudy, WithoutNoiseOnlyThePocketSideCanBeWrong) {
  StudyOptions o;
  o.proximity_flicker = 0;
  o.screen_delay_max_s = 0;
  o.uwb_sigma_m = 0;
  const StudyResult r = run_tracking_study(body(), trials(), o);
  ASSERT_EQ(r.combinations.size(), 15u);
  EXPECT_GT(r.devices[0].ticks, 15 * 25 * 15);  // every combination through both trials (≥ 10 s each)
  EXPECT_EQ(r.devices[1].correct, r.devices[1].ticks);
  EXPECT_EQ(r.devices[2].correct, r.devices[2].ticks);
  // … and, for a moment after the phone moves late into a trial, the hand's side: the UWB median still
  // holds the last 3 s of readings from where it was.
  EXPECT_LT(phone_errors_beyond_pocket_side(r.devices[0]), 0.002 * r.devices[0].ticks);
  for (const StudyCombination& c : r.combinations)
    if (c.truth.watch == Watch::none) {
      EXPECT_EQ(c.devices[0].correct, c.devices[0].ticks) << c.truth.name();
    }
}

// The target: phone ≥ 95 % instance-wise, the watch and earbuds 100 % (5 participants here;
// docs/live.md's 10 give 97.7 %). All but ~1 % of ticks of the phone's errors are its pocket side.
TEST(TrackingStudy, WithStatusNoiseThePhoneIsPlacedRightInOver95PercentOfTicks) {
  long ticks = 0, correct = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    StudyOptions o;
    o.seed = seed;
    const StudyResult p = run_tracking_study(body(), trials(), o);
    EXPECT_EQ(p.devices[1].accuracy(), 1.0) << seed;
    EXPECT_EQ(p.devices[2].accuracy(), 1.0) << seed;
    EXPECT_GE(p.devices[0].accuracy(), 0.9) << seed;
    ticks += p.devices[0].ticks;
    correct += p.devices[0].correct;
  }
  EXPECT_GE(static_cast<double>(correct) / ticks, 0.95);
  const StudyResult r = run_tracking_study(body(), trials(), StudyOptions{});
  EXPECT_LT(phone_errors_beyond_pocket_side(r.devices[0]), 0.01 * r.devices[0].ticks);
  // The debouncing pays: without it, each misread proximity takes the phone off the body.
  StudyOptions raw;
  raw.tracking.proximity_settle_s = 0;
  const StudyResult r2 = run_tracking_study(body(), trials(), raw);
  EXPECT_GT(phone_errors_beyond_pocket_side(r2.devices[0]), 2 * phone_errors_beyond_pocket_side(r.devices[0]));
}

TEST(TrackingStudy, TheSameSeedGivesTheSameStudy) {
  StudyOptions o;
  o.seed = 7;
  const StudyResult a = run_tracking_study(body(), trials(), o), b = run_tracking_study(body(), trials(), o);
  EXPECT_EQ(a.datagrams, b.datagrams);
  EXPECT_EQ(a.devices[0].confusion, b.devices[0].confusion);
  o.seed = 8;
  const StudyResult c = run_tracking_study(body(), trials(), o);
  bool same_order = true;
  for (std::size_t i = 0; i < a.combinations.size(); ++i)
    same_order = same_order && a.combinations[i].truth.name() == c.combinations[i].truth.name();
  EXPECT_FALSE(same_order);
}

TEST(TrackingStudy, RefusesNoTrialsAndShortOnes) {
  EXPECT_THROW(run_tracking_study(body(), {}), InputError);
  Motion m = trials()[0].second;
  m.frames.resize(10);
  EXPECT_THROW(run_tracking_study(body(), {{"short", m}}), InputError);
}

}  // namespace
}  // namespace imuposer
