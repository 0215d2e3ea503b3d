// Subcommands of the wavelet analysis: analyze, synthesize, filter.

#include "commands.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/output_folder.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/validation.hpp>
#include <rugosa/wavelet_io.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <numeric>
#include <nlohmann/json.hpp>

namespace rugosa::cli {
namespace {

struct LiftingSettings {
  std::string predict = "midpoint", update = "none", order = "pu";
  bool normalize = false, triangulate = false;
  int max_levels = -1;
  LiftingOptions options() const {
    return {.predict = parse_prediction(predict), .update = parse_update(update), .order = parse_order(order),
            .normalize = normalize};
  }
};

void add_lifting_options(CLI::App* cmd, LiftingSettings& s) {
  add_triangulate_flag(cmd, s.triangulate);
  cmd->add_option("--predict", s.predict, "Prediction: midpoint, butterfly, zorin or compact")
      ->check(CLI::IsMember({"midpoint", "butterfly", "zorin", "compact"}))
      ->default_val("midpoint");
  cmd->add_option("--update", s.update, "Update: none, mean or lsq (lsq with midpoint only)")
      ->check(CLI::IsMember({"none", "mean", "lsq"}))
      ->default_val("none");
  cmd->add_option("--order", s.order, "pu (predict then update) or up")->check(CLI::IsMember({"pu", "up"}))->default_val("pu");
  cmd->add_flag("--normalize", s.normalize, "Scale each level's coefficients to a normalised basis");
  cmd->add_option("--levels", s.max_levels, "Analyse at most this many levels")->check(CLI::PositiveNumber);
}

// Reads a mesh that the wavelet commands can use, with its hierarchy. \throw InputError / MeshError.
struct Input {
  MeshFile file;
  SubdivisionHierarchy hierarchy;
};
Input load_semi_regular(const std::string& path, int max_levels, bool triangulate) {
  Input in{read_mesh(path, {.triangulate = triangulate}), {}};
  const ValidationReport r = validate(in.file.mesh, first_index_of(in.file.format));
  if (!r.manifold()) throw NotManifold(path, r.first_problem, r.repairable());
  if (r.isolated_vertices > 0)
    throw MeshError(fmt::format("{}: {} isolated vertices (in no face); remove them first", path, r.isolated_vertices));
  in.hierarchy = recover_hierarchy(in.file.mesh, {.max_levels = max_levels, .check_manifold = false});
  if (in.hierarchy.depth() == 0) throw no_levels_error(path, in.file.mesh, in.hierarchy);
  return in;
}

nlohmann::ordered_json level_stats(const std::vector<Vec3>& c) {
  std::vector<double> norms(c.size());
  double energy = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    norms[i] = c[i].norm();
    energy += c[i].squaredNorm();
  }
  std::sort(norms.begin(), norms.end());
  const double sum = std::accumulate(norms.begin(), norms.end(), 0.0);
  const std::size_t n = norms.size();
  const double median = n == 0 ? 0 : (n % 2 ? norms[n / 2] : 0.5 * (norms[n / 2 - 1] + norms[n / 2]));
  return {{"coefficients", n}, {"mean_norm", n ? sum / n : 0.0}, {"median_norm", median},
          {"max_norm", n ? norms.back() : 0.0}, {"energy", energy}};
}

struct AnalyzeSettings {
  std::string mesh, dir;
  bool overwrite = false;
  LiftingSettings lifting;
};

void run_analyze(const AnalyzeSettings& s) {
  prepare_output_folder(s.dir, s.overwrite);
  const LiftingOptions options = s.lifting.options();
  const Input in = load_semi_regular(s.mesh, s.lifting.max_levels, s.lifting.triangulate);
  const LiftingTransform t(in.hierarchy, options);
  const std::vector<Vec3> x = level_ordered_positions(in.hierarchy, in.file.mesh);
  const WaveletDecomposition d = t.analyze(x);
  // What synthesis gives back: every vertex bit for bit, but for coordinates that no double coefficient
  // rebuilds (docs/design.md, "Lifting").
  const std::vector<Vec3> y = t.synthesize(d);
  std::size_t exact = 0;
  double max_error = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    exact += y[i] == x[i];
    max_error = std::max(max_error, (y[i] - x[i]).cwiseAbs().maxCoeff());
  }
  nlohmann::ordered_json summary;
  summary["input"] = s.mesh;
  summary["lifting"] = {{"predict", s.lifting.predict}, {"update", s.lifting.update}, {"order", s.lifting.order},
                        {"normalize", s.lifting.normalize}};
  summary["subdivision_levels"] = in.hierarchy.depth();
  summary["bbox_diagonal"] = bounding_box(in.file.mesh).diagonal();
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (int j = 0; j < in.hierarchy.depth(); ++j) {
    nlohmann::ordered_json l = {{"level", j},
                                {"vertices", in.hierarchy.levels[j].num_vertices},
                                {"faces", in.hierarchy.levels[j].triangles.size()}};
    l.update(level_stats(d.coefficients[j]));
    levels.push_back(l);
  }
  summary["levels"] = levels;
  summary["reconstruction"] = {
      {"vertices", x.size()}, {"bit_for_bit", exact}, {"max_coordinate_error", max_error}};
  save_decomposition(s.dir, in.hierarchy, in.file.mesh, d, options);
  write_file_atomic(std::filesystem::path(s.dir) / "summary.json", summary.dump(2) + "\n");
  record_output_file(s.dir, "summary.json");
  fmt::print("{}: {}, {}; wrote {}/ (base.ply, coefficients-*.ply, summary.json)\n", s.mesh,
             count_of(in.hierarchy.depth(), "level"), count_of(d.base.size(), "base vertex"), s.dir);
  for (const auto& l : levels)
    fmt::print("  level {}: {} coefficients, mean norm {:.4g}, max {:.4g}\n", l["level"].get<int>(),
               l["coefficients"].get<std::size_t>(), l["mean_norm"].get<double>(), l["max_norm"].get<double>());
  if (exact == x.size())
    fmt::print("  synthesis gives back all {} bit for bit\n", count_of(x.size(), "vertex"));
  else
    fmt::print(
        "  synthesis gives back {} of {} vertices bit for bit, the others within {:.3g} a coordinate\n",
        exact, x.size(), max_error);
}

struct SynthesizeSettings {
  std::string dir, output;
};

void run_synthesize(const SynthesizeSettings& s) {
  prepare_mesh_output(s.output);
  const StoredDecomposition stored = load_decomposition(s.dir);
  const TriangleMesh m = synthesize_mesh(stored);
  write_mesh(s.output, m);
  fmt::print("wrote {} ({}, {})\n", s.output, count_of(m.num_vertices(), "vertex"),
             count_of(m.num_faces(), "face"));
}

struct FilterSettings {
  std::string mesh, output;
  double keep = -1, threshold = -1;
  LiftingSettings lifting;
};

void run_filter(const FilterSettings& s) {
  if ((s.keep < 0) == (s.threshold < 0)) throw InvalidArgument("filter needs exactly one of --keep and --threshold");
  prepare_mesh_output(s.output);
  const LiftingOptions options = s.lifting.options();
  const Input in = load_semi_regular(s.mesh, s.lifting.max_levels, s.lifting.triangulate);
  const LiftingTransform t(in.hierarchy, options);
  const std::vector<Vec3> x = level_ordered_positions(in.hierarchy, in.file.mesh);
  WaveletDecomposition d = t.analyze(x);
  std::vector<double> norms;
  for (const auto& level : d.coefficients)
    for (const Vec3& c : level) norms.push_back(c.norm());
  double cut = s.threshold;
  if (s.keep >= 0) {
    const std::size_t k = static_cast<std::size_t>(std::llround(s.keep * static_cast<double>(norms.size())));
    std::vector<double> sorted = norms;
    std::sort(sorted.begin(), sorted.end(), std::greater<>());
    cut = k == 0 ? INFINITY : sorted[std::min(k, sorted.size()) - 1];
  }
  // With --keep, ties at the cut are broken by level order so that exactly the asked count survives.
  const std::size_t limit =
      s.keep >= 0 ? static_cast<std::size_t>(std::llround(s.keep * static_cast<double>(norms.size()))) : norms.size();
  std::size_t kept = 0;
  for (auto& level : d.coefficients)
    for (Vec3& c : level) {
      if (c.norm() >= cut && kept < limit)
        ++kept;
      else
        c = Vec3::Zero();
    }
  const std::vector<Vec3> y = t.synthesize(d);
  double max_err = 0, sq = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double e = (y[i] - x[i]).norm();
    max_err = std::max(max_err, e);
    sq += e * e;
  }
  const double diag = bounding_box(in.file.mesh).diagonal();
  write_mesh(s.output, input_order_mesh(in.hierarchy, in.file.mesh.triangles, y));
  fmt::print("kept {} of {} coefficients ({:.1f}%); error max {:.4g}% and RMS {:.4g}% of the bounding-box diagonal; "
             "wrote {}\n",
             kept, norms.size(), 100.0 * kept / std::max<std::size_t>(norms.size(), 1), 100 * max_err / diag,
             100 * std::sqrt(sq / y.size()) / diag, s.output);
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto s = std::make_shared<AnalyzeSettings>();
  CLI::App* cmd = app.add_subcommand("analyze", "Wavelet decomposition of a semi-regular mesh into a folder");
  cmd->add_option("mesh", s->mesh, "Semi-regular mesh")->required();
  cmd->add_option("-o,--output", s->dir, "Output folder")->required();
  add_overwrite_flag(cmd, s->overwrite);
  add_lifting_options(cmd, s->lifting);
  cmd->callback([s] { run_analyze(*s); });
}

void add_synthesize_command(CLI::App& app) {
  auto s = std::make_shared<SynthesizeSettings>();
  CLI::App* cmd = app.add_subcommand("synthesize", "Rebuild the mesh from a folder written by analyze");
  cmd->add_option("dir", s->dir, "Folder written by rugosa analyze")->required();
  cmd->add_option("-o,--output", s->output, "Output mesh")->required();
  cmd->callback([s] { run_synthesize(*s); });
}

void add_filter_command(CLI::App& app) {
  auto s = std::make_shared<FilterSettings>();
  CLI::App* cmd = app.add_subcommand(
      "filter", "Keep only the largest wavelet coefficients and rebuild (compression, denoising)");
  cmd->add_option("mesh", s->mesh, "Semi-regular mesh")->required();
  cmd->add_option("-o,--output", s->output, "Output mesh")->required();
  cmd->add_option("--keep", s->keep, "Fraction of coefficients to keep, largest first (0..1)")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--threshold", s->threshold, "Keep coefficients whose norm is at least this (mesh units)")
      ->check(CLI::NonNegativeNumber);
  add_lifting_options(cmd, s->lifting);
  cmd->callback([s] { run_filter(*s); });
}

}  // namespace rugosa::cli
