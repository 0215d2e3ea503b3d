#pragma once
// Shared pieces of the benchmarks: test files made once per run, and a reporter that prints the ratios
// between benchmarks of the same run (the targets are ratios, never absolute times).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace rugosa::bench {

// A scratch folder for this run's input files (removed at exit).
const std::filesystem::path& scratch_dir();

// A console reporter that also prints "ratio A / B = x" for the given pairs of benchmark names.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  struct Ratio {
    std::string numerator, denominator, label;
  };
  explicit RatioReporter(std::vector<Ratio> ratios)
      : benchmark::ConsoleReporter(OO_Tabular), ratios_(std::move(ratios)) {}
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

 private:
  std::vector<Ratio> ratios_;
  std::map<std::string, double> seconds_;
};

// Runs the registered benchmarks with the reporter; call from main().
int run_with_ratios(int argc, char** argv, std::vector<RatioReporter::Ratio> ratios);

}  // namespace rugosa::bench
