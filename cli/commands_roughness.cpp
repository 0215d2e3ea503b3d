// rugosa roughness: every measure on every analysis level, as PLY scalars and colours, CSV distributions and an
// SVG plot of them.

#include "commands.hpp"
#include "figures.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/output_folder.hpp>
#include <rugosa/render.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/validation.hpp>
#include <rugosa/wavelet_io.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

namespace rugosa::cli {
namespace {

constexpr int kBins = kHistogramBins;

std::string svg_plot(int level, const std::vector<std::pair<std::string, Histogram>>& plots) {
  const int w = 260, hgt = 150, cols = 4;
  const int rows = static_cast<int>((plots.size() + cols - 1) / cols);
  std::ostringstream s;
  s << fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
                   "font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
                   cols * w, rows * hgt + 24);
  s << fmt::format("<text x=\"8\" y=\"16\" font-size=\"13\">rugosa roughness distributions, level {}</text>\n", level);
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const auto& [title, h] = plots[i];
    const int x0 = static_cast<int>(i % cols) * w + 10, y0 = static_cast<int>(i / cols) * hgt + 30;
    const std::size_t peak = std::max<std::size_t>(1, *std::max_element(h.counts.begin(), h.counts.end()));
    s << fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", x0, y0 + 10, title);
    const double bw = (w - 30.0) / kBins, ph = hgt - 50.0;
    for (int b = 0; b < kBins; ++b) {
      const double bh = ph * static_cast<double>(h.counts[b]) / static_cast<double>(peak);
      const Rgb c = color_scale((b + 0.5) / kBins);
      s << fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"rgb({},{},{})\"/>\n",
                       x0 + b * bw, y0 + 16 + ph - bh, bw * 0.9, bh, c[0], c[1], c[2]);
    }
    s << fmt::format("<text x=\"{}\" y=\"{}\" fill=\"#555\">{:.3g}</text><text x=\"{}\" y=\"{}\" fill=\"#555\" "
                     "text-anchor=\"end\">{:.3g}</text>\n",
                     x0, y0 + hgt - 22, h.low, x0 + w - 30, y0 + hgt - 22, h.high);
  }
  s << "</svg>\n";
  return s.str();
}

struct RoughnessSettings {
  std::string mesh, dir, level = "all", color = "log_norm";
  std::vector<std::string> measures;
  std::string predict = "midpoint", update = "none", coefficient_scale = "local";
  double stretch = 5.0, radius = 3.0;
  bool snapshots = false, overwrite = false, triangulate = false;
  std::vector<double> view = kDefaultView;
  std::string up = "+Y";
};

void run_roughness(const RoughnessSettings& s) {
  std::vector<Measure> measures;
  for (const auto& m : s.measures.empty() ? std::vector<std::string>{} : s.measures) measures.push_back(parse_measure(m));
  if (measures.empty()) measures = all_measures();
  const Measure color = parse_measure(s.color);
  if (std::find(measures.begin(), measures.end(), color) == measures.end()) measures.push_back(color);

  prepare_output_folder(s.dir, s.overwrite);
  const MeshFile file = read_mesh(s.mesh, {.triangulate = s.triangulate});
  require_manifold(file.mesh, s.mesh, first_index_of(file.format));
  const SubdivisionHierarchy h = recover_hierarchy(file.mesh, {.check_manifold = false});  // checked above
  if (h.depth() == 0) throw no_levels_error(s.mesh, file.mesh, h);
  double length_scale = 0;
  try {
    length_scale = roughness_length_scale(file.mesh);
  } catch (const MeshError& e) {
    throw MeshError(s.mesh + ": " + e.what());
  }
  std::vector<int> levels;
  if (s.level == "all") {
    for (int j = 0; j < h.depth(); ++j) levels.push_back(j);
  } else {
    int j = -1;
    try {
      j = std::stoi(s.level);
    } catch (...) {
    }
    if (j < 0 || j >= h.depth())
      throw InvalidArgument(fmt::format("--level {}: the mesh has analysis levels 0 to {} (or all)", s.level, h.depth() - 1));
    levels.push_back(j);
  }
  const WaveletDecomposition d =
      analyze(h, file.mesh, {.predict = parse_prediction(s.predict), .update = parse_update(s.update)});
  RoughnessOptions options;
  // normal_roughness compares every level with the smooth (modified Butterfly) surface through the coarser one.
  WaveletDecomposition smooth;
  if (std::find(measures.begin(), measures.end(), Measure::NormalRoughness) != measures.end()) {
    smooth = analyze(h, file.mesh, {.predict = Prediction::Zorin});
    options.smooth_analysis = &smooth;
  }
  options.stretch = s.stretch;
  options.scale = parse_coefficient_scale(s.coefficient_scale);
  options.curvature.radius = s.radius;
  options.length_scale = length_scale;

  write_folder(s.dir, [&](const std::filesystem::path& tmp) {
    nlohmann::ordered_json summary;
    summary["input"] = s.mesh;
    summary["predict"] = s.predict;
    summary["update"] = s.update;
    summary["stretch"] = s.stretch;
    summary["coefficient_scale"] = s.coefficient_scale;
    summary["curvature_radius_edges"] = s.radius;
    summary["color"] = s.color;
    summary["normalization"] = "per level min-max to [0, 1] of the per-vertex values";
    nlohmann::ordered_json out_levels = nlohmann::ordered_json::array();
    for (int j : levels) {
      const LevelRoughness lr = level_roughness(h, file.mesh, d, j, measures, options);
      const std::filesystem::path ldir = tmp / fmt::format("level{}", j);
      std::filesystem::create_directories(ldir);
      MeshAttributes a;
      std::string csv = "measure,scope,bin,low,high,count\n";
      std::vector<std::pair<std::string, Histogram>> plots;
      nlohmann::ordered_json stats;
      for (std::size_t m = 0; m < measures.size(); ++m) {
        const std::string name = measure_name(measures[m]);
        a.vertex_scalars.push_back({name, lr.normalized[m]});
        if (measures[m] == color)
          for (double t : lr.normalized[m]) a.vertex_colors.push_back(color_scale(t));
        auto add = [&](const std::string& scope, const Histogram& hist) {
          for (int b = 0; b < kBins; ++b) {
            const double lo = hist.low + (hist.high - hist.low) * b / kBins, hi = hist.low + (hist.high - hist.low) * (b + 1) / kBins;
            csv += fmt::format("{},{},{},{},{},{}\n", name, scope, b, lo, hi, hist.counts[b]);
          }
        };
        const Histogram hv = histogram(lr.normalized[m], true);
        add("vertex", hv);
        plots.push_back({name + " (per vertex, normalised)", hv});
        if (!lr.edge[m].empty()) {
          const Histogram he = histogram(lr.edge[m], false);
          add("edge", he);
          plots.push_back({name + " (per edge)", he});
        }
        const auto& raw = lr.vertex[m];
        const auto [lo, hi] = std::minmax_element(raw.begin(), raw.end());
        double mean = 0;
        for (double x : raw) mean += x;
        stats[name] = {{"min", *lo},
                       {"max", *hi},
                       {"mean", mean / std::max<std::size_t>(raw.size(), 1)},
                       {"edge_length_correlation", edge_length_correlation(lr.mesh, lr.topology, raw)}};
      }
      write_mesh(ldir / "roughness.ply", lr.mesh, a);
      if (s.snapshots)
        write_png(ldir / fmt::format("snapshot-{}.png", measure_name(color)),
                  render(lr.mesh, {}, a.vertex_colors, snapshot_view(file.mesh, s.up, s.view)));
      write_file_atomic(ldir / "distributions.csv", csv);
      write_file_atomic(ldir / "distributions.svg", svg_plot(j, plots));
      out_levels.push_back({{"level", j},
                            {"vertices", lr.mesh.num_vertices()},
                            {"faces", lr.mesh.num_faces()},
                            {"measures", stats}});
    }
    summary["levels"] = out_levels;
    write_file_atomic(tmp / "summary.json", summary.dump(2) + "\n");
  });
  fmt::print("{}: roughness of {} level(s) written to {}/level<j>/ (roughness.ply, distributions.csv/.svg)\n",
             s.mesh, levels.size(), s.dir);
}

}  // namespace

void add_roughness_command(CLI::App& app) {
  auto s = std::make_shared<RoughnessSettings>();
  CLI::App* cmd = app.add_subcommand("roughness", "Roughness measures on every analysis level");
  cmd->add_option("mesh", s->mesh, "Semi-regular mesh")->required();
  cmd->add_option("-o,--output", s->dir, "Output folder")->required();
  add_overwrite_flag(cmd, s->overwrite);
  add_triangulate_flag(cmd, s->triangulate);
  cmd->add_option("--level", s->level, "Analysis level j (0 = base) or all")->default_val("all");
  cmd->add_option("--measures", s->measures,
                  "Measures (default all): norm log_norm angle_half angle_full kmin kmax curvature_deviation "
                  "smoothing_difference normal_roughness)")
      ->delimiter(',');
  cmd->add_option("--color", s->color, "Measure that colours the vertices")->default_val("log_norm");
  cmd->add_option("--predict", s->predict, "Prediction of the analysis")
      ->check(CLI::IsMember({"midpoint", "butterfly", "zorin", "compact"}))
      ->default_val("midpoint");
  cmd->add_option("--update", s->update, "Update of the analysis")->check(CLI::IsMember({"none", "mean", "lsq"}))->default_val("none");
  cmd->add_option("--stretch", s->stretch, "Stretch factor of log_norm")->default_val(5.0)->check(CLI::PositiveNumber);
  add_coefficient_scale_option(cmd, s->coefficient_scale);
  cmd->add_option("--curvature-radius", s->radius, "Curvature ball radius in mean edge lengths (0: 1-ring)")
      ->default_val(3.0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--snapshots", s->snapshots,
                "Also write level<j>/snapshot-<measure>.png, the --color measure (named as segment names them)");
  add_view_options(cmd, s->up, s->view);
  cmd->callback([s] { run_roughness(*s); });
}

}  // namespace rugosa::cli
