// Lifting analysis (issue 4): all levels of a >= 1M-face semi-regular mesh, against OpenMesh's
// ModifiedButterflyT producing the same number of faces (target: >= 20x faster), and against a plain streaming
// pass over the same vertex data (the memory-bandwidth bound; aim: within 5x). Memory of coefficients plus
// hierarchy against the input mesh (target: under 2x) is reported as counters.

#include "alloc_counter.hpp"
#include "bench_support.hpp"

#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>

#ifdef RUGOSA_HAVE_OPENMESH
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>
#endif

namespace {

using namespace rugosa;
constexpr int kLevels = 8;  // 20 4^8 = 1,310,720 faces over the icosahedron

struct Data {
  TriangleMesh mesh;
  SubdivisionHierarchy hierarchy;
  std::vector<Vec3> positions;  // level ordered
};
const Data& data() {
  static const Data d = [] {
    Data x;
    x.mesh = make_example(ExampleShape::Sphere, {.levels = kLevels}).mesh;
    x.hierarchy = recover_hierarchy(x.mesh);
    x.positions = level_ordered_positions(x.hierarchy, x.mesh);
    return x;
  }();
  return d;
}

void analysis(benchmark::State& state, Prediction p) {
  const Data& d = data();
  const LiftingTransform t(d.hierarchy, {.predict = p});
  std::size_t peak = 0;
  for (auto _ : state) {
    bench::reset_heap_peak();
    const std::size_t before = bench::live_heap_bytes();
    WaveletDecomposition w = t.analyze(d.positions);
    peak = bench::peak_heap_bytes() - before;
    benchmark::DoNotOptimize(w.base.data());
  }
  // Sizes (exact): coefficients and hierarchy, against the input mesh in memory.
  std::size_t coefficients = 0, hierarchy = 0;
  for (const auto& level : d.hierarchy.levels) {
    hierarchy += level.triangles.size() * sizeof(Triangle) + level.edges.size() * sizeof(level.edges[0]);
  }
  hierarchy += (d.hierarchy.vertex_order.size() + d.hierarchy.vertex_rank.size() + d.hierarchy.face_order.size()) *
               sizeof(Index);
  for (int j = 0; j < d.hierarchy.depth(); ++j) coefficients += d.hierarchy.levels[j].edges.size() * sizeof(Vec3);
  const double input = static_cast<double>(d.mesh.positions.size() * sizeof(Vec3) + d.mesh.triangles.size() * sizeof(Triangle));
  state.counters["faces"] = static_cast<double>(d.mesh.num_faces());
  state.counters["coef+hier/input"] = static_cast<double>(coefficients + hierarchy) / input;
  state.counters["coef/input"] = static_cast<double>(coefficients) / input;
  state.counters["analyze_peak/input"] = static_cast<double>(peak) / input;
}
BENCHMARK_CAPTURE(analysis, midpoint, Prediction::Midpoint)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(analysis, butterfly, Prediction::Butterfly)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(analysis, zorin, Prediction::Zorin)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void transform_setup(benchmark::State& state) {
  for (auto _ : state) {
    LiftingTransform t(data().hierarchy, {.predict = Prediction::Zorin});
    benchmark::DoNotOptimize(&t);
  }
}
BENCHMARK(transform_setup)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void synthesis(benchmark::State& state) {
  const Data& d = data();
  const LiftingTransform t(d.hierarchy, {.predict = Prediction::Zorin});
  const WaveletDecomposition w = t.analyze(d.positions);
  for (auto _ : state) {
    std::vector<Vec3> x = t.synthesize(w);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(synthesis)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The bandwidth bound: one pass that reads every vertex position and writes it out again.
void stream(benchmark::State& state) {
  const Data& d = data();
  std::vector<Vec3> out(d.positions.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = 0.5 * d.positions[i];
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(stream)->Unit(benchmark::kMillisecond)->MinTime(2.0);

#ifdef RUGOSA_HAVE_OPENMESH
void openmesh_modified_butterfly(benchmark::State& state) {
  const Data& d = data();
  using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
  for (auto _ : state) {
    state.PauseTiming();
    Mesh m;
    std::vector<Mesh::VertexHandle> vh;
    for (Index v = 0; v < d.hierarchy.levels[0].num_vertices; ++v) {
      const Vec3& p = d.positions[v];
      vh.push_back(m.add_vertex(Mesh::Point(float(p.x()), float(p.y()), float(p.z()))));
    }
    for (const Triangle& t : d.hierarchy.levels[0].triangles) m.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
    state.ResumeTiming();
    OpenMesh::Subdivider::Uniform::ModifiedButterflyT<Mesh> butterfly;
    butterfly.attach(m);
    butterfly(kLevels);
    butterfly.detach();
    if (m.n_faces() != d.mesh.num_faces()) state.SkipWithError("OpenMesh made a different face count");
    benchmark::DoNotOptimize(m.n_faces());
  }
}
BENCHMARK(openmesh_modified_butterfly)->Unit(benchmark::kMillisecond)->MinTime(2.0);
#endif

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"openmesh_modified_butterfly", "analysis/zorin", "OpenMesh ModifiedButterfly / rugosa Zorin analysis (>= 20)"},
       {"openmesh_modified_butterfly", "analysis/midpoint", "OpenMesh ModifiedButterfly / rugosa midpoint analysis"},
       {"analysis/zorin", "stream", "rugosa Zorin analysis / streaming pass (aim <= 5)"},
       {"analysis/midpoint", "stream", "rugosa midpoint analysis / streaming pass"},
       {"synthesis", "stream", "rugosa Zorin synthesis / streaming pass"}});
}
