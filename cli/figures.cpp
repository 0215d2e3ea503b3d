#include "figures.hpp"

#include <algorithm>
#include <cmath>

namespace rugosa::cli {

Rgb color_scale(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(std::min(4 * t - 1.5, -4 * t + 4.5), 0.0, 1.0);
  const double g = std::clamp(std::min(4 * t - 0.5, -4 * t + 3.5), 0.0, 1.0);
  const double b = std::clamp(std::min(4 * t + 0.5, -4 * t + 2.5), 0.0, 1.0);
  return {static_cast<std::uint8_t>(std::lround(255 * r)), static_cast<std::uint8_t>(std::lround(255 * g)),
          static_cast<std::uint8_t>(std::lround(255 * b))};
}

Histogram histogram(const std::vector<double>& v, bool unit_range) {
  Histogram h;
  h.counts.assign(kHistogramBins, 0);
  if (v.empty()) return h;
  if (!unit_range) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    h.low = *lo;
    h.high = *hi > *lo ? *hi : *lo + 1;
  }
  for (double x : v) {
    const int b = static_cast<int>((x - h.low) / (h.high - h.low) * kHistogramBins);
    ++h.counts[std::clamp(b, 0, kHistogramBins - 1)];
  }
  return h;
}

}  // namespace rugosa::cli
