#include "imuposer/imu/device_model.h"

#include <gtest/gtest.h>

#include <set>

#include "imuposer/core/error.h"
#include "test_support.h"

namespace imuposer {
namespace {

TEST(DeviceModel, SixtyEightArrangementsByActiveLocations) {
  const auto arrangements = valid_arrangements();
  EXPECT_EQ(arrangements.size(), 68u);  // 6 phone × 3 watch × 4 earbud states, minus 1 + 3 invalid
  int by_size[4] = {0, 0, 0, 0};
  for (const Arrangement& a : arrangements) ++by_size[a.locations().size()];
  EXPECT_EQ(by_size[0], 0);
  EXPECT_EQ(by_size[1], 14);
  EXPECT_EQ(by_size[2], 36);
  EXPECT_EQ(by_size[3], 18);
  for (const Arrangement& a : arrangements)
    EXPECT_FALSE(a.phone == Phone::head && a.earbuds == Earbuds::head) << a.name();
}

TEST(DeviceModel, SharedLocationsMerge) {
  // A phone in the left hand with a watch on the left wrist is one location; so are a phone and
  // the earbud case in the same pocket.
  EXPECT_EQ((Arrangement{Phone::left_hand, Watch::left_wrist, Earbuds::none}.locations().name()), "lw");
  EXPECT_EQ((Arrangement{Phone::right_pocket, Watch::none, Earbuds::case_right_pocket}.locations().name()), "rp");
  EXPECT_EQ((Arrangement{Phone::left_pocket, Watch::right_wrist, Earbuds::head}.locations().name()), "rw_lp_h");
}

TEST(DeviceModel, TwentyFourCombinationsInTwelveGroups) {
  const auto combos = supported_combinations();
  ASSERT_EQ(combos.size(), 24u);
  EXPECT_EQ(combos.front().name(), "lw");
  EXPECT_EQ(combos.back().size(), 3);
  std::set<std::string> names;
  for (const auto& c : combos) names.insert(c.name());
  EXPECT_EQ(names.size(), 24u);
  EXPECT_TRUE(names.count("lw_rp_h"));
  EXPECT_FALSE(names.count("lp_rp_h"));  // the phone cannot be at the head and in a pocket with the case in the other
  const auto groups = combination_groups();
  ASSERT_EQ(groups.size(), 12u);
  std::size_t members = 0;
  for (const auto& g : groups) {
    members += g.combinations.size();
    for (const auto& c : g.combinations) {
      EXPECT_EQ(group_name(c), g.name);
      // Left/right-agnostic: a set's mirror image is in the same group.
      EXPECT_EQ(group_name(c.mirrored()), g.name);
    }
  }
  EXPECT_EQ(members, 24u);
  EXPECT_EQ(groups.front().combinations.front().size(), 1);
}

TEST(DeviceModel, NamesParseBackAndBadNamesAreRejected) {
  for (const auto& c : supported_combinations()) EXPECT_EQ(parse_location_set(c.name()), c);
  EXPECT_THROW(parse_location_set("lw_xx"), InputError);
  EXPECT_THROW(parse_location_set("lw_lw"), InputError);
  EXPECT_THROW(parse_location_set(""), InputError);
}

TEST(DeviceModel, CombinationListsRefuseRepeatsInAnyOrder) {
  EXPECT_EQ(parse_combination_list({"all"}, "x").size(), 24u);
  const std::vector<LocationSet> l = parse_combination_list({"h_lw", "rp"}, "x");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].name(), "lw_h");
  EXPECT_NE(test::error_of([&] {
              parse_combination_list({"lw", "lw"}, "--combos");
            }).find("--combos: combination 'lw' is listed twice"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              parse_combination_list({"lw_h", "h_lw"}, "--combos");
            }).find("'h_lw' is listed twice (as lw_h)"),
            std::string::npos);
  EXPECT_NE(test::error_of([&] {
              require_distinct({parse_location_set("rp"), parse_location_set("rp")}, "eval");
            }).find("eval: combination rp is listed twice"),
            std::string::npos);
}

}  // namespace
}  // namespace imuposer
