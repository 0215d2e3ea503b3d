// Roughness measures: all wavelet measures of all levels of a >= 1M-face mesh must cost at most twice the
// analysis itself (ratio <= 2); 1-ring curvature tensors at least 10x faster than CGAL's
// Monge_via_jet_fitting over 2-rings on the same mesh.

#include "bench_support.hpp"

#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/roughness.hpp>

#ifdef RUGOSA_HAVE_CGAL
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>
#endif

namespace {

using namespace rugosa;

struct Data {
  TriangleMesh mesh;
  SubdivisionHierarchy hierarchy;
  std::vector<Vec3> positions;
  WaveletDecomposition decomposition;
  std::vector<MeshTopology> topology;  // of M^0 .. M^{J-1}
  std::vector<TriangleMesh> levels;
  double scale = 0;
};
const Data& data() {
  static const Data d = [] {
    Data x;
    x.mesh = make_example(ExampleShape::Sphere, {.levels = 8}).mesh;
    x.hierarchy = recover_hierarchy(x.mesh);
    x.positions = level_ordered_positions(x.hierarchy, x.mesh);
    x.decomposition = LiftingTransform(x.hierarchy).analyze(x.positions);
    for (int j = 0; j < x.hierarchy.depth(); ++j) {
      TriangleMesh m{x.decomposition.approximations[j], x.hierarchy.levels[j].triangles};
      x.topology.push_back(build_topology(m));
      x.levels.push_back(std::move(m));
    }
    x.scale = mean_half_edge_length(x.mesh);
    return x;
  }();
  return d;
}

void analysis(benchmark::State& state) {
  const Data& d = data();
  const LiftingTransform t(d.hierarchy);
  for (auto _ : state) benchmark::DoNotOptimize(t.analyze(d.positions).base.data());
  state.counters["faces"] = static_cast<double>(d.mesh.num_faces());
}
BENCHMARK(analysis)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The four wavelet measures on the edges of every level, per vertex, normalised, as level_roughness() makes them
// (level adjacency given, as the analysis is given its hierarchy).
void wavelet_measures_all_levels(benchmark::State& state) {
  const Data& d = data();
  for (auto _ : state) {
    for (int j = 0; j < d.hierarchy.depth(); ++j) {
      const WaveletEdgeMeasures w =
          wavelet_edge_measures(d.levels[j], d.topology[j], d.decomposition.coefficients[j], d.scale);
      const std::span<const double> edge[] = {w.norm, w.log_norm, w.angle_half, w.angle_full};
      const std::vector<std::vector<double>> vertex = edge_to_vertex_means(d.topology[j], edge);
      benchmark::DoNotOptimize(normalize_each_min_max(vertex).front().data());
    }
  }
}
BENCHMARK(wavelet_measures_all_levels)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same with the default coefficient scale (CoefficientScale::Local): each coefficient rescaled to its level's
// mean edge length first, as level_roughness() does by default.
void wavelet_measures_all_levels_local_scale(benchmark::State& state) {
  const Data& d = data();
  for (auto _ : state) {
    for (int j = 0; j < d.hierarchy.depth(); ++j) {
      const std::vector<Vec3> scaled =
          locally_scaled_coefficients(d.levels[j], d.topology[j], d.decomposition.coefficients[j]);
      const WaveletEdgeMeasures w = wavelet_edge_measures(d.levels[j], d.topology[j], scaled, d.scale);
      const std::span<const double> edge[] = {w.norm, w.log_norm, w.angle_half, w.angle_full};
      const std::vector<std::vector<double>> vertex = edge_to_vertex_means(d.topology[j], edge);
      benchmark::DoNotOptimize(normalize_each_min_max(vertex).front().data());
    }
  }
}
BENCHMARK(wavelet_measures_all_levels_local_scale)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Curvature on the finest analysis level (327,680 faces).
const TriangleMesh& curvature_mesh() { return data().levels.back(); }

void curvature_one_ring(benchmark::State& state) {
  const Data& d = data();
  for (auto _ : state)
    benchmark::DoNotOptimize(curvature_tensors(curvature_mesh(), d.topology.back(), {.radius = 0}).kmin.data());
  state.counters["vertices"] = static_cast<double>(curvature_mesh().num_vertices());
}
BENCHMARK(curvature_one_ring)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void curvature_ball3(benchmark::State& state) {
  const Data& d = data();
  for (auto _ : state)
    benchmark::DoNotOptimize(curvature_tensors(curvature_mesh(), d.topology.back(), {.radius = 3}).kmin.data());
}
BENCHMARK(curvature_ball3)->Unit(benchmark::kMillisecond)->MinTime(2.0);

#ifdef RUGOSA_HAVE_CGAL
void cgal_monge_jet_fitting_2ring(benchmark::State& state) {
  using K = CGAL::Simple_cartesian<double>;
  using Fitting = CGAL::Monge_via_jet_fitting<K>;
  const Data& d = data();
  const TriangleMesh& m = curvature_mesh();
  const MeshTopology& t = d.topology.back();
  std::vector<K::Point_3> pts;
  std::vector<Index> mark(m.num_vertices(), kInvalidIndex);
  double checksum = 0;
  for (auto _ : state) {
    for (Index v = 0; v < m.num_vertices(); ++v) {
      pts.clear();
      auto push = [&](Index w) {
        if (mark[w] == v) return;
        mark[w] = v;
        pts.emplace_back(m.positions[w].x(), m.positions[w].y(), m.positions[w].z());
      };
      push(v);
      for (Index e : t.edges_of(v)) {
        const Index w = t.other_vertex(e, v);
        push(w);
        for (Index e2 : t.edges_of(w)) push(t.other_vertex(e2, w));
      }
      Fitting fitter;
      const Fitting::Monge_form f = fitter(pts.begin(), pts.end(), 2, 2);
      checksum += f.principal_curvatures(0);
    }
  }
  benchmark::DoNotOptimize(checksum);
}
BENCHMARK(cgal_monge_jet_fitting_2ring)->Unit(benchmark::kMillisecond)->MinTime(2.0);
#endif

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"wavelet_measures_all_levels", "analysis", "wavelet measures (all levels, paper scale) / analysis (target <= 2)"},
       {"wavelet_measures_all_levels_local_scale", "analysis",
        "wavelet measures (all levels, local scale: the default) / analysis (target <= 2)"},
       {"libm_atan2_log1p", "rugosa_atan2_log1p", "glibc atan2 + log1p / rugosa's (one thread, SSE2)"},
       {"cgal_monge_jet_fitting_2ring", "curvature_one_ring", "CGAL jet fitting (2-ring) / rugosa 1-ring tensors (>= 10)"},
       {"cgal_monge_jet_fitting_2ring", "curvature_ball3", "CGAL jet fitting (2-ring) / rugosa ball-3 tensors"}});
}
