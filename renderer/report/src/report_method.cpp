#include "imuposer/report/report_method.h"

#include <regex>

#include "imuposer/core/error.h"
#include "imuposer/core/option_error.h"

namespace imuposer {

const char* report_method_kind_name(ReportMethod::Kind kind) {
  switch (kind) {
    case ReportMethod::Kind::model:
      return "model";
    case ReportMethod::Kind::predictions:
      return "predictions";
    case ReportMethod::Kind::mean_pose:
      return "mean-pose";
  }
  return "?";
}

void check_method_name(const std::string& name, const std::string& what) {
  static const std::regex safe("[A-Za-z0-9_.-]+");
  if (!std::regex_match(name, safe) || name == "." || name == "..")
    throw InputError(what + " '" + name + "': use letters, digits, _ . - (it names a folder)");
}

ReportMethod parse_report_method(const std::string& text) {
  const std::string usage = "\x1f '" + text + "': expected NAME=model[:FILE], NAME=predictions:DIR or NAME=mean-pose:DIR";
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw OptionError("method", usage);
  ReportMethod m;
  m.name = text.substr(0, eq);
  try {
    check_method_name(m.name, "method name");
  } catch (const InputError& e) {
    throw OptionError("method", "\x1f: " + std::string(e.what()));
  }
  const std::string rest = text.substr(eq + 1);
  const std::size_t colon = rest.find(':');
  const std::string kind = rest.substr(0, colon), path = colon == std::string::npos ? "" : rest.substr(colon + 1);
  bool known = false;
  for (const ReportMethod::Kind k : {ReportMethod::Kind::model, ReportMethod::Kind::predictions, ReportMethod::Kind::mean_pose})
    if (kind == report_method_kind_name(k)) {
      m.kind = k;
      known = true;
    }
  if (!known) throw OptionError("method", usage);
  if (m.kind != ReportMethod::Kind::model && path.empty())
    throw OptionError("method", "\x1f '" + text + "': " + kind + " needs a folder (NAME=" + kind + ":DIR)");
  if (colon != std::string::npos && path.empty()) throw OptionError("method", usage);
  m.path = path;
  return m;
}

}  // namespace imuposer
