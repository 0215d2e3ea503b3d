// Part of bench_roughness: glibc's atan2 and log1p against rugosa's own (src/fast_math.hpp), one thread, on the
// same 655,360 arguments (the edge count of all analysis levels of the 1.3M-face sphere). Compiled with the
// flags of src/roughness.cpp, baseline x86-64 (SSE2) only: the library adds AVX2 and AVX-512 versions.

#include "fast_math.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <random>
#include <vector>

namespace {

struct Arguments {
  std::vector<double> across, along, stretched;
};
const Arguments& arguments() {
  static const Arguments a = [] {
    Arguments x;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0, 1);
    for (int i = 0; i < 655360; ++i) {
      x.across.push_back(unit(rng));
      x.along.push_back(unit(rng));
      x.stretched.push_back(5 * unit(rng));
    }
    return x;
  }();
  return a;
}

void libm_atan2_log1p(benchmark::State& state) {
  const Arguments& a = arguments();
  std::vector<double> out(a.along.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = std::atan2(a.across[i], a.along[i]) + std::log1p(a.stretched[i]);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(libm_atan2_log1p)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void rugosa_atan2_log1p(benchmark::State& state) {
  const Arguments& a = arguments();
  std::vector<double> out(a.along.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = rugosa::detail::atan2_first_quadrant(a.across[i], a.along[i]) +
               rugosa::detail::log1p_nonnegative(a.stretched[i]);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(rugosa_atan2_log1p)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
