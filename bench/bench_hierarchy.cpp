// Hierarchy recovery against reading the same file (issue 3): on a >= 1M-face shuffled semi-regular mesh,
// recover_hierarchy must take no longer than rugosa's own OFF reader (ratio <= 1), in linear memory under
// 200 bytes per input face (peak heap during recovery, input mesh excluded).

#include "alloc_counter.hpp"
#include "bench_support.hpp"

#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>

#include <algorithm>
#include <numeric>
#include <random>

namespace {

using namespace rugosa;

TriangleMesh shuffled(const TriangleMesh& m) {
  std::mt19937 rng(42);
  std::vector<Index> perm(m.num_vertices());
  std::iota(perm.begin(), perm.end(), Index{0});
  std::shuffle(perm.begin(), perm.end(), rng);
  TriangleMesh out;
  out.positions.resize(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) out.positions[perm[v]] = m.positions[v];
  out.triangles = m.triangles;
  std::shuffle(out.triangles.begin(), out.triangles.end(), rng);
  for (Triangle& t : out.triangles)
    for (Index& v : t) v = perm[v];
  return out;
}

// Sphere with `levels` levels (20 4^levels faces), shuffled, as an OFF file.
const std::filesystem::path& input(int levels) {
  static std::map<int, std::filesystem::path> files;
  auto& p = files[levels];
  if (p.empty()) {
    p = bench::scratch_dir() / ("shuffled_sphere" + std::to_string(levels) + ".off");
    write_mesh(p, shuffled(make_example(ExampleShape::Sphere, {.levels = levels}).mesh));
  }
  return p;
}

void read_off(benchmark::State& state) {
  const auto& path = input(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    MeshFile f = read_mesh(path);
    benchmark::DoNotOptimize(f.mesh.triangles.data());
  }
  state.counters["faces"] = static_cast<double>(20 << (2 * state.range(0)));
}

// `recover` includes recovery's manifold check (the default); `recover_unchecked` skips its fan walks, as for a
// mesh the caller has validated (HierarchyOptions::check_manifold = false).
void recover_with(benchmark::State& state, bool check_manifold) {
  const TriangleMesh mesh = read_mesh(input(static_cast<int>(state.range(0)))).mesh;
  std::size_t peak = 0;
  int depth = 0;
  for (auto _ : state) {
    bench::reset_heap_peak();
    const std::size_t before = bench::live_heap_bytes();
    SubdivisionHierarchy h = recover_hierarchy(mesh, {.check_manifold = check_manifold});
    peak = bench::peak_heap_bytes() - before;
    depth = h.depth();
    benchmark::DoNotOptimize(h.levels.data());
  }
  if (depth != state.range(0)) state.SkipWithError("wrong depth");
  state.counters["faces"] = static_cast<double>(mesh.num_faces());
  state.counters["peak_bytes_per_face"] = static_cast<double>(peak) / mesh.num_faces();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * mesh.num_faces());
}

BENCHMARK(read_off)->Arg(6)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond)->MinTime(2.0);
void recover(benchmark::State& state) { recover_with(state, true); }
void recover_unchecked(benchmark::State& state) { recover_with(state, false); }
BENCHMARK(recover)->Arg(6)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(recover_unchecked)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"recover/8", "read_off/8", "1.3M faces: recover_hierarchy / read OFF (target <= 1)"},
       {"recover/7", "read_off/7", "328k faces: recover_hierarchy / read OFF"},
       {"recover/8", "recover/7", "linearity: recover 1.3M / 328k faces (4x faces: ~4)"},
       {"recover_unchecked/8", "read_off/8", "1.3M faces: recovery without its manifold check / read OFF"}});
}
