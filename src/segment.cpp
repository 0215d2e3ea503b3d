// The segmentation pipeline (Roudet, Dupont & Baskurt, SPIE VCIP 2007, sections 3 and 4.2).

#include <rugosa/errors.hpp>
#include <rugosa/segment.hpp>

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

namespace rugosa {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Segmentation segment(const TriangleMesh& mesh, const SegmentOptions& options) {
  if (options.features.empty()) throw InvalidArgument("segmentation needs at least one feature");
  if (!options.weights.empty() && options.weights.size() != options.features.size())
    throw InvalidArgument(fmt::format("{} weights for {} features", options.weights.size(), options.features.size()));
  Segmentation s;
  auto t0 = std::chrono::steady_clock::now();
  s.hierarchy = recover_hierarchy(mesh);
  s.seconds_hierarchy = seconds_since(t0);
  const int J = s.hierarchy.depth();
  if (J == 0) throw MeshError("0 subdivision levels: " + s.hierarchy.stop_reason);
  std::vector<int> levels = options.levels;
  if (levels.empty())
    for (int j = 0; j < J; ++j) levels.push_back(j);
  for (int j : levels)
    if (j < 0 || j >= J) throw InvalidArgument(fmt::format("level {}: the analysis levels are 0 to {}", j, J - 1));

  t0 = std::chrono::steady_clock::now();
  const WaveletDecomposition d = analyze(s.hierarchy, mesh, options.lifting);
  s.seconds_analysis = seconds_since(t0);
  RoughnessOptions ropt = options.roughness;
  if (ropt.length_scale <= 0) ropt.length_scale = mean_half_edge_length(mesh);

  std::vector<Measure> measures = options.features;
  for (Measure m : options.kept_measures)
    if (std::find(measures.begin(), measures.end(), m) == measures.end()) measures.push_back(m);

  for (int j : levels) {
    LevelSegmentation L;
    L.level = j;
    t0 = std::chrono::steady_clock::now();
    LevelRoughness r = level_roughness(s.hierarchy, mesh, d, j, measures, ropt);
    L.mesh = std::move(r.mesh);
    L.topology = std::move(r.topology);
    L.measures = measures;
    L.measure_values = std::move(r.vertex);
    const Index nv = L.mesh.num_vertices();
    const int dim = static_cast<int>(options.features.size());
    L.features.dimension = dim;
    L.features.values.resize(std::size_t{nv} * dim);
    for (int k = 0; k < dim; ++k) {
      const double w = options.weights.empty() ? 1.0 : options.weights[k];
      for (Index v = 0; v < nv; ++v) L.features.values[std::size_t{v} * dim + k] = w * r.normalized[k][v];
    }
    L.seconds_features = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    L.clustering = kmeans(L.features, options.kmeans);
    L.seconds_kmeans = seconds_since(t0);
    const MeshTopology& topo = L.topology;
    t0 = std::chrono::steady_clock::now();
    L.grown = grow_regions(L.mesh, topo, L.clustering.label, L.features);
    L.seconds_growing = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    L.merged = merge_regions(L.mesh, topo, L.grown, L.features, options.merge);
    L.seconds_merging = seconds_since(t0);
    // Carry to the input: canonical face f of M^J descends from face f >> 2(J - j) of M^j.
    L.labels_on_input.resize(mesh.num_faces());
    const int shift = 2 * (J - j);
    for (Index f = 0; f < mesh.num_faces(); ++f)
      L.labels_on_input[s.hierarchy.face_order[f]] = L.merged.regions.face_region[f >> shift];
    s.levels.push_back(std::move(L));
  }
  return s;
}

}  // namespace rugosa
