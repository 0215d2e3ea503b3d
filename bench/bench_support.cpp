#include "bench_support.hpp"

#include <rugosa/platform.hpp>

#include <cstdio>
#include <unistd.h>

namespace rugosa::bench {

const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("rugosa_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] { std::filesystem::remove_all(scratch_dir()); });
    return d;
  }();
  return dir;
}

void RatioReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& r : runs)
    if (r.run_type == Run::RT_Iteration || r.aggregate_name == "median")
      seconds_[r.run_name.function_name + (r.run_name.args.empty() ? "" : "/" + r.run_name.args)] =
          r.GetAdjustedRealTime();
  ConsoleReporter::ReportRuns(runs);
}

void RatioReporter::Finalize() {
  ConsoleReporter::Finalize();
  std::printf("\nRatios (real time, same run):\n");
  for (const Ratio& q : ratios_) {
    auto a = seconds_.find(q.numerator), b = seconds_.find(q.denominator);
    if (a == seconds_.end() || b == seconds_.end()) {
      std::printf("  %-60s n/a (not run)\n", q.label.c_str());
      continue;
    }
    std::printf("  %-60s %.3f\n", q.label.c_str(), a->second / b->second);
  }
}

int run_with_ratios(int argc, char** argv, std::vector<RatioReporter::Ratio> ratios) {
  tune_memory(argv);  // for rugosa and its peers alike: they share the process
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter(std::move(ratios));
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace rugosa::bench
