// What a report's methods predict (report_method.h): models loaded once, mean poses computed once, every
// prediction file checked before any work, and each sequence's truth and IMUs made once per framing.
// Every prediction comes back in the report's frame: the truth framed as its first method frames it
// (a prediction made on another framing is turned by the heading between the two, which changes none of
// the metrics: they compare bodies turned alike).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "imuposer/body/body_model.h"
#include "imuposer/imu/imu_synthesis.h"
#include "imuposer/report/report.h"

namespace imuposer {

class MethodSources {
 public:
  // InputError for a bad model file, an empty mean-pose folder, a predictions folder that is not one or
  // lacks a file for one of the report's items (naming the first and how many).
  MethodSources(const BodyModel& body, const ReportOptions& options);
  ~MethodSources();
  MethodSources(const MethodSources&) = delete;
  MethodSources& operator=(const MethodSources&) = delete;

  const std::vector<ReportMethod>& methods() const;
  const BodyModel& body() const;
  // What every item shares of its methods (models' weights and options, mean poses, prediction settings).
  std::string digest() const;
  // What one item's prediction files hold (their bytes), "" for methods without files.
  std::string item_digest(const ReportSequence& s, const LocationSet& c) const;
  // The report's truth of `s` at 25 Hz.
  const Motion& truth(const ReportSequence& s);
  // Each method's prediction of `s` × `c` at 25 Hz, the truth's length, in the report's frame.
  std::vector<Motion> predict(const ReportSequence& s, const LocationSet& c);
  // The file of a predictions method for `s` × `c`.
  std::string prediction_file(std::size_t method, const ReportSequence& s, const LocationSet& c) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The methods a report runs: `options.methods`, or the one model method (`options.label`, `options.model`).
std::vector<ReportMethod> report_methods(const ReportOptions& options);

}  // namespace imuposer
