// Shared by the benchmarks: Google Benchmark's console output, then a summary computed from every
// run's adjusted real time (in the benchmark's unit) and counters, so each program can print its
// ratios against the baseline it measured in the same run.
#pragma once
#include <benchmark/benchmark.h>

#include <functional>
#include <map>
#include <string>

namespace imuposer::bench {

struct RunResult {
  double real_time = 0;                    // per iteration, in the benchmark's time unit
  std::map<std::string, double> counters;  // e.g. items_per_second
};
using Results = std::map<std::string, RunResult>;  // by function name (without /min_time… suffixes)

// Runs the registered benchmarks (honouring the usual --benchmark_* flags), then `summary(results)`.
inline int run_with_summary(int argc, char** argv, const std::function<void(Results&)>& summary) {
  class Reporter : public benchmark::ConsoleReporter {
   public:
    explicit Reporter(const std::function<void(Results&)>& s) : summary_(s) {}
    void ReportRuns(const std::vector<Run>& runs) override {
      for (const Run& r : runs) {
        if (r.run_type != Run::RT_Iteration) continue;
        RunResult& out = results_[r.run_name.function_name];
        out.real_time = r.GetAdjustedRealTime();
        for (const auto& [name, c] : r.counters) out.counters[name] = c.value;
      }
      ConsoleReporter::ReportRuns(runs);
    }
    void Finalize() override {
      ConsoleReporter::Finalize();
      summary_(results_);
    }

   private:
    std::function<void(Results&)> summary_;
    Results results_;
  };
  benchmark::Initialize(&argc, argv);
  Reporter reporter(summary);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace imuposer::bench
