// The consumer-device model of IMUPoser: which body locations carry IMU data, derived from where a
// person's phone, watch and earbuds are, not typed in as a list.
//
// Locations, in the model's input order: lw, rw (left/right wrist), lp, rp (left/right front
// pocket), h (head). A phone in a hand counts as that wrist, and a phone and the earbud case in the
// same pocket as one location.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace imuposer {

constexpr int kLocationCount = 5;
enum class Location : std::uint8_t { lw = 0, rw = 1, lp = 2, rp = 3, h = 4 };
extern const std::array<const char*, kLocationCount> kLocationNames;  // "lw" "rw" "lp" "rp" "h"

// A set of locations as a bit mask (bit i = Location i).
struct LocationSet {
  std::uint8_t bits = 0;
  bool has(Location l) const { return bits & (1u << static_cast<int>(l)); }
  int size() const;
  LocationSet mirrored() const;  // left ↔ right
  std::string name() const;      // "lw_rp_h": present locations joined in input order
  bool operator==(const LocationSet& o) const { return bits == o.bits; }
  bool operator<(const LocationSet& o) const;  // fewer locations first, then by input order
};
// "lw_rp_h" → set; throws InputError naming `name` for an unknown or repeated location.
LocationSet parse_location_set(const std::string& name);

// A list of combinations, each parsed by parse_location_set (any order of its locations), or the one
// entry "all" (supported_combinations()). InputError "WHAT: combination 'h_lw' is listed twice (as
// lw_h)" for a repeat, so no combination is counted twice; the order given is kept.
std::vector<LocationSet> parse_combination_list(const std::vector<std::string>& names, const std::string& what);

// InputError "WHAT: combination NAME is listed twice" when `sets` repeats one.
void require_distinct(const std::vector<LocationSet>& sets, const std::string& what);

enum class Phone : std::uint8_t { none, left_pocket, right_pocket, left_hand, right_hand, head };
enum class Watch : std::uint8_t { none, left_wrist, right_wrist };
enum class Earbuds : std::uint8_t { none, head, case_left_pocket, case_right_pocket };

struct Arrangement {
  Phone phone;
  Watch watch;
  Earbuds earbuds;
  LocationSet locations() const;
  std::string name() const;  // e.g. "phone=left_pocket watch=none earbuds=head"
};

// Each device's place by name: "none", "left_pocket", "right_pocket", "left_hand", "right_hand", "head";
// "none", "left_wrist", "right_wrist"; "none", "head", "case_left_pocket", "case_right_pocket".
const char* phone_place_name(Phone p);
const char* watch_place_name(Watch w);
const char* earbuds_place_name(Earbuds e);

// All device arrangements minus the invalid ones (nothing carried; earbuds in the ears while the
// phone is held to the head): 68, in enumeration order (phone, then watch, then earbuds).
std::vector<Arrangement> valid_arrangements();

// The distinct location sets of the valid arrangements (24), sorted (fewest locations first).
std::vector<LocationSet> supported_combinations();

// A left/right-agnostic group: the multiset of location kinds (wrist, pocket, head) of its sets.
struct CombinationGroup {
  std::string name;                       // e.g. "wrist+pocket+head", "wrist+wrist"
  std::vector<LocationSet> combinations;  // its members among the supported combinations
};
// The 12 groups of the supported combinations, fewest locations first.
std::vector<CombinationGroup> combination_groups();
// The group name of one set (its location kinds, sorted wrist, pocket, head).
std::string group_name(const LocationSet& s);

}  // namespace imuposer
