#include "figures.hpp"

#include "report.hpp"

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

Vec3 up_vector(const std::string& up) {
  const std::string u = up_axis(up);
  Vec3 v = Vec3::Zero();
  v[u.size() == 2 && u[1] == 'X' ? 0 : u.size() == 2 && u[1] == 'Z' ? 2 : 1] = u[0] == '-' ? -1 : 1;
  return v;
}

RenderOptions snapshot_view(const TriangleMesh& mesh, const std::string& up, const std::vector<double>& view) {
  RenderOptions o;
  o.up = up_vector(up);
  o.front = front_of(mesh, o.up);
  o.yaw = (view.size() > 0 ? view[0] : 0) * M_PI / 180;
  o.pitch = (view.size() > 1 ? view[1] : 0) * M_PI / 180;
  o.roll = (view.size() > 2 ? view[2] : 0) * M_PI / 180;
  return o;
}

void add_view_options(CLI::App* cmd, std::string& up, std::vector<double>& view) {
  cmd->add_option("--up", up, "The model's up axis (+Y +Z +X -Y -Z -X): snapshots show it upright from its front, "
                              "and the report's viewer starts with it")
      ->default_val("+Y")
      ->transform(up_axis)
      ->check(CLI::IsMember({"+Y", "+Z", "+X", "-Y", "-Z", "-X"}));
  cmd->add_option("--view", view, "Snapshot view: yaw,pitch[,roll] in degrees from the front (default 20,10)")
      ->delimiter(',')
      ->expected(2, 3);
}

}  // namespace rugosa::cli
