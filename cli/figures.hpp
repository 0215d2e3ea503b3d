#pragma once
// What the CLI's pictures share: the colour scale of roughness maps and value histograms.

#include <rugosa/io.hpp>
#include <rugosa/render.hpp>

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>
#include <vector>

namespace rugosa::cli {

/// The unit vector of an up axis as --up gives it ("+Y", "-x", ...).
Vec3 up_vector(const std::string& up);

/// The snapshots' camera: `mesh` upright along `up` ("+Y", "-X", ...), seen from its front (front_of()) turned by
/// `view` = yaw, pitch[, roll] in degrees.
RenderOptions snapshot_view(const TriangleMesh& mesh, const std::string& up, const std::vector<double>& view);

/// --up and --view for the snapshots (and the report's first up axis), on `cmd`.
void add_view_options(CLI::App* cmd, std::string& up, std::vector<double>& view);

/// Default of --view: slightly from the right and above the front.
inline const std::vector<double> kDefaultView = {20, 10};

/// Bins of every histogram rugosa writes (CSV, SVG, the report).
constexpr int kHistogramBins = 32;

/// Blue (0) - cyan - green - yellow - red (1): the usual scale of roughness maps (the paper's Fig. 4 legend).
/// The report's viewer (report/src/viewer.js, colorScale) uses the same formula.
Rgb color_scale(double t);

/// Counts of values in kHistogramBins equal bins over [low, high].
struct Histogram {
  double low = 0, high = 1;
  std::vector<std::size_t> counts;
};

/// The histogram over [0, 1] (unit_range) or over [min, max] of the values.
Histogram histogram(const std::vector<double>& values, bool unit_range);

}  // namespace rugosa::cli
