#include "imuposer/imu/device_model.h"

#include <algorithm>
#include <bit>
#include <map>
#include <sstream>

#include "imuposer/core/error.h"

namespace imuposer {
namespace {

constexpr const char* kPhoneNames[] = {"none", "left_pocket", "right_pocket", "left_hand", "right_hand", "head"};
constexpr const char* kWatchNames[] = {"none", "left_wrist", "right_wrist"};
constexpr const char* kEarbudNames[] = {"none", "head", "case_left_pocket", "case_right_pocket"};

LocationSet with(LocationSet s, Location l) {
  s.bits = static_cast<std::uint8_t>(s.bits | (1u << static_cast<int>(l)));
  return s;
}

const char* kind_of(int location) {
  return location < 2 ? "wrist" : location < 4 ? "pocket" : "head";
}

}  // namespace

const std::array<const char*, kLocationCount> kLocationNames = {"lw", "rw", "lp", "rp", "h"};

int LocationSet::size() const {
  return std::popcount(static_cast<unsigned>(bits));
}

LocationSet LocationSet::mirrored() const {
  LocationSet m;
  const auto swap = [&](Location a, Location b) {
    if (has(a)) m = with(m, b);
    if (has(b)) m = with(m, a);
  };
  swap(Location::lw, Location::rw);
  swap(Location::lp, Location::rp);
  if (has(Location::h)) m = with(m, Location::h);
  return m;
}

std::string LocationSet::name() const {
  std::string out;
  for (int i = 0; i < kLocationCount; ++i)
    if (bits & (1u << i)) out += (out.empty() ? "" : "_") + std::string(kLocationNames[i]);
  return out.empty() ? "none" : out;
}

bool LocationSet::operator<(const LocationSet& o) const {
  if (size() != o.size()) return size() < o.size();
  // Same size: compare location lists in input order (lw first).
  for (int i = 0; i < kLocationCount; ++i) {
    const bool a = bits & (1u << i), b = o.bits & (1u << i);
    if (a != b) return a;
  }
  return false;
}

LocationSet parse_location_set(const std::string& name) {
  LocationSet s;
  std::stringstream ss(name);
  std::string part;
  while (std::getline(ss, part, '_')) {
    const auto it =
        std::find_if(kLocationNames.begin(), kLocationNames.end(), [&](const char* n) { return part == n; });
    if (it == kLocationNames.end())
      throw InputError("combination '" + name + "': unknown location '" + part +
                       "' (expected lw, rw, lp, rp, h joined by _)");
    const auto l = static_cast<Location>(it - kLocationNames.begin());
    if (s.has(l)) throw InputError("combination '" + name + "': location '" + part + "' given twice");
    s = with(s, l);
  }
  if (s.bits == 0) throw InputError("combination '" + name + "': no locations");
  return s;
}

std::vector<LocationSet> parse_combination_list(const std::vector<std::string>& names, const std::string& what) {
  if (names.size() == 1 && names[0] == "all") return supported_combinations();
  std::vector<LocationSet> out;
  for (const std::string& n : names) {
    const LocationSet s = parse_location_set(n);
    if (std::find(out.begin(), out.end(), s) != out.end())
      throw InputError(what + ": combination '" + n + "' is listed twice" +
                       (n == s.name() ? "" : " (as " + s.name() + ")"));
    out.push_back(s);
  }
  if (out.empty()) throw InputError(what + ": no combinations");
  return out;
}

void require_distinct(const std::vector<LocationSet>& sets, const std::string& what) {
  for (std::size_t i = 0; i < sets.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (sets[k] == sets[i]) throw InputError(what + ": combination " + sets[i].name() + " is listed twice");
}

LocationSet Arrangement::locations() const {
  LocationSet s;
  switch (phone) {
    case Phone::none:
      break;
    case Phone::left_pocket:
      s = with(s, Location::lp);
      break;
    case Phone::right_pocket:
      s = with(s, Location::rp);
      break;
    case Phone::left_hand:
      s = with(s, Location::lw);
      break;
    case Phone::right_hand:
      s = with(s, Location::rw);
      break;
    case Phone::head:
      s = with(s, Location::h);
      break;
  }
  if (watch == Watch::left_wrist) s = with(s, Location::lw);
  if (watch == Watch::right_wrist) s = with(s, Location::rw);
  switch (earbuds) {
    case Earbuds::none:
      break;
    case Earbuds::head:
      s = with(s, Location::h);
      break;
    case Earbuds::case_left_pocket:
      s = with(s, Location::lp);
      break;
    case Earbuds::case_right_pocket:
      s = with(s, Location::rp);
      break;
  }
  return s;
}

const char* phone_place_name(Phone p) {
  return kPhoneNames[static_cast<int>(p)];
}
const char* watch_place_name(Watch w) {
  return kWatchNames[static_cast<int>(w)];
}
const char* earbuds_place_name(Earbuds e) {
  return kEarbudNames[static_cast<int>(e)];
}

std::string Arrangement::name() const {
  return std::string("phone=") + phone_place_name(phone) + " watch=" + watch_place_name(watch) +
         " earbuds=" + earbuds_place_name(earbuds);
}

std::vector<Arrangement> valid_arrangements() {
  std::vector<Arrangement> out;
  for (int p = 0; p < 6; ++p)
    for (int w = 0; w < 3; ++w)
      for (int e = 0; e < 4; ++e) {
        const Arrangement a{static_cast<Phone>(p), static_cast<Watch>(w), static_cast<Earbuds>(e)};
        if (a.locations().bits == 0) continue;                               // nothing carried
        if (a.phone == Phone::head && a.earbuds == Earbuds::head) continue;  // earbuds in while on a call at the ear
        out.push_back(a);
      }
  return out;
}

std::vector<LocationSet> supported_combinations() {
  std::vector<LocationSet> out;
  for (const Arrangement& a : valid_arrangements()) {
    const LocationSet s = a.locations();
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string group_name(const LocationSet& s) {
  std::string out;
  for (int i = 0; i < kLocationCount; ++i)
    if (s.bits & (1u << i)) out += (out.empty() ? "" : "+") + std::string(kind_of(i));
  return out;
}

std::vector<CombinationGroup> combination_groups() {
  std::vector<CombinationGroup> out;
  for (const LocationSet& s : supported_combinations()) {
    const std::string g = group_name(s);
    auto it = std::find_if(out.begin(), out.end(), [&](const CombinationGroup& c) { return c.name == g; });
    if (it == out.end())
      out.push_back({g, {s}});
    else
      it->combinations.push_back(s);
  }
  return out;
}

}  // namespace imuposer
