#include "imuposer/motion/motion_import.h"

#include <algorithm>
#include <filesystem>
#include <regex>

#include "imuposer/core/error.h"
#include "imuposer/core/file_extension.h"
#include "imuposer/core/option_error.h"
#include "imuposer/core/text_file.h"
#include "imuposer/motion/asf_amc_reader.h"
#include "imuposer/motion/bvh_reader.h"

namespace imuposer {
namespace fs = std::filesystem;

namespace {
}  // namespace

std::string find_asf_for(const std::string& amc) {
  const fs::path dir = fs::path(amc).parent_path().empty() ? fs::path(".") : fs::path(amc).parent_path();
  const std::string stem = fs::path(amc).stem().string();
  std::vector<fs::path> all;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && lower_extension(e.path().string()) == ".asf") all.push_back(e.path());
  std::sort(all.begin(), all.end());
  std::vector<fs::path> prefixed;
  std::size_t best = 0;
  for (const auto& p : all) {
    const std::string s = p.stem().string();
    if (stem.rfind(s, 0) == 0 && (stem.size() == s.size() || stem[s.size()] == '_' || stem[s.size()] == '-')) {
      if (s.size() > best) {
        prefixed = {p};
        best = s.size();
      } else if (s.size() == best)
        prefixed.push_back(p);
    }
  }
  if (prefixed.size() == 1) return prefixed[0].string();
  if (prefixed.empty() && all.size() == 1) return all[0].string();
  throw OptionError("asf", amc + ": cannot tell which .asf skeleton it belongs to (" + std::to_string(all.size()) + " in " +
                   dir.string() + "); name the skeleton file (\x1f)");
}

std::string motion_subject(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  std::smatch m;
  static const std::regex hdm("^HDM_([A-Za-z0-9]+)_.*");
  static const std::regex cmu("^([0-9]+)_[0-9]+.*");
  if (std::regex_match(stem, m, hdm)) return m[1];
  if (std::regex_match(stem, m, cmu)) return m[1];
  const std::string parent = fs::path(path).parent_path().filename().string();
  return parent.empty() ? stem : parent;
}

Motion import_motion(const std::string& path, const BodyModel& body, const MotionImportOptions& options,
                     MotionImportReport* report) {
  const std::string ext = lower_extension(path);
  require_regular_file(path, "motion file");
  MotionImportReport local;
  MotionImportReport& r = report ? *report : local;
  if (ext == ".npz") {
    r.format = "amass";
    return read_amass_motion(path);
  }
  SkeletonClip clip;
  if (ext == ".bvh") {
    r.format = "bvh";
    clip = read_bvh(path);
  } else if (ext == ".amc") {
    r.format = "asf/amc";
    double fps = options.fps;
    if (!(fps > 0)) {
      std::smatch m;
      static const std::regex suffix("^HDM_.*_([0-9]{2,4})$");
      const std::string stem = fs::path(path).stem().string();
      fps = std::regex_match(stem, m, suffix) ? std::stod(m[1]) : 120.0;
    }
    clip = read_asf_amc(options.asf.empty() ? find_asf_for(path) : options.asf, path, fps);
  } else if (ext == ".asf") {
    throw InputError(path + ": an .asf file is a skeleton without motion; import its .amc files");
  } else {
    throw InputError(path + ": unknown motion format '" + ext + "' (expected .npz, .bvh or .amc)");
  }
  const RetargetMap map = choose_retarget_map(clip, options.map);
  return retarget_to_smpl(clip, map, body, options.retarget, &r.retarget);
}

}  // namespace imuposer
