// The whole segmentation (issue 6): `segment` on semi-regular meshes of 82k to 5.2M faces (time should grow
// linearly: 4x faces, at most 4.5x time), against CGAL's Surface_mesh_segmentation (sdf_values plus
// segmentation_from_sdf_values, default parameters) on a >= 300k-face mesh (target: >= 100x faster), with peak
// heap reported per face. `rugosa_segment` runs the library call in memory; `rugosa_segment_cli` the whole
// `rugosa segment FILE -o DIR` command in a fresh process (file in, files out), with the child's CPU time.

#include "alloc_counter.hpp"
#include "bench_support.hpp"

#include <rugosa/examples.hpp>
#include <rugosa/segment.hpp>

#ifdef RUGOSA_HAVE_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/mesh_segmentation.h>
#endif

#include <rugosa/io.hpp>

#include <cstdlib>
#include <map>
#include <string>
#include <sys/resource.h>

namespace {

using namespace rugosa;

const TriangleMesh& sphere(int levels) {
  static std::map<int, TriangleMesh> cache;
  auto& m = cache[levels];
  if (m.triangles.empty()) m = make_example(ExampleShape::Sphere, {.levels = levels}).mesh;
  return m;
}

void rugosa_segment(benchmark::State& state) {
  const TriangleMesh& m = sphere(static_cast<int>(state.range(0)));
  std::size_t peak = 0;
  for (auto _ : state) {
    bench::reset_heap_peak();
    const std::size_t before = bench::live_heap_bytes();
    Segmentation s = segment(m, {});
    peak = bench::peak_heap_bytes() - before;
    benchmark::DoNotOptimize(s.levels.data());
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["peak_MiB"] = static_cast<double>(peak) / (1 << 20);
}
BENCHMARK(rugosa_segment)->Arg(6)->Arg(7)->Arg(8)->Arg(9)->Unit(benchmark::kMillisecond)->MinWarmUpTime(1.0)->MinTime(2.0);

// The command a user runs, on a binary PLY file written by rugosa; the output folder is removed between runs
// (not timed). Counters: the child's user and system CPU seconds per run (system time is mostly first-touch
// page faults, see docs/benchmarks.md).
void rugosa_segment_cli(benchmark::State& state) {
  const int levels = static_cast<int>(state.range(0));
  const auto in = bench::scratch_dir() / ("sphere" + std::to_string(levels) + ".ply");
  const auto out = bench::scratch_dir() / ("segment" + std::to_string(levels));
  if (!std::filesystem::exists(in)) write_mesh(in, sphere(levels));
  const std::string command = std::string(RUGOSA_CLI) + " segment " + in.string() + " -o " + out.string() + " > /dev/null 2>&1";
  rusage before{}, after{};
  double user = 0, system = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(out);
    ::getrusage(RUSAGE_CHILDREN, &before);
    state.ResumeTiming();
    if (std::system(command.c_str()) != 0) state.SkipWithError("rugosa segment failed");
    state.PauseTiming();
    ::getrusage(RUSAGE_CHILDREN, &after);
    auto seconds = [](const timeval& a, const timeval& b) { return (b.tv_sec - a.tv_sec) + 1e-6 * (b.tv_usec - a.tv_usec); };
    user += seconds(before.ru_utime, after.ru_utime);
    system += seconds(before.ru_stime, after.ru_stime);
    state.ResumeTiming();
  }
  state.counters["faces"] = static_cast<double>(sphere(levels).num_faces());
  state.counters["child_user_s"] = benchmark::Counter(user, benchmark::Counter::kAvgIterations);
  state.counters["child_sys_s"] = benchmark::Counter(system, benchmark::Counter::kAvgIterations);
}
BENCHMARK(rugosa_segment_cli)->Arg(7)->Arg(8)->Arg(9)->Unit(benchmark::kMillisecond)->UseRealTime()->MinWarmUpTime(1.0)->MinTime(2.0)
    ->Repetitions(5)->ReportAggregatesOnly(true);  // the median of five: this VM drifts by 30% over minutes

#ifdef RUGOSA_HAVE_CGAL
void cgal_sdf_segmentation(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  const TriangleMesh& m = sphere(static_cast<int>(state.range(0)));
  Mesh sm;
  std::vector<Mesh::Vertex_index> vh;
  for (const Vec3& p : m.positions) vh.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const Triangle& t : m.triangles) sm.add_face(vh[t[0]], vh[t[1]], vh[t[2]]);
  std::size_t peak = 0;
  for (auto _ : state) {
    bench::reset_heap_peak();
    const std::size_t before = bench::live_heap_bytes();
    auto sdf = sm.add_property_map<Mesh::Face_index, double>("f:sdf").first;
    auto seg = sm.add_property_map<Mesh::Face_index, std::size_t>("f:sid").first;
    CGAL::sdf_values(sm, sdf);
    const std::size_t n = CGAL::segmentation_from_sdf_values(sm, sdf, seg);
    benchmark::DoNotOptimize(n);
    sm.remove_property_map(sdf);
    sm.remove_property_map(seg);
    peak = bench::peak_heap_bytes() - before;
  }
  state.counters["faces"] = static_cast<double>(m.num_faces());
  state.counters["peak_MiB"] = static_cast<double>(peak) / (1 << 20);  // the Surface_mesh itself excluded
}
BENCHMARK(cgal_sdf_segmentation)->Arg(7)->Unit(benchmark::kMillisecond)->Iterations(1);
#endif

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"cgal_sdf_segmentation/7", "rugosa_segment/7", "328k faces: CGAL sdf segmentation / rugosa segment (>= 100)"},
       {"cgal_sdf_segmentation/7", "rugosa_segment_cli/7", "328k faces: CGAL sdf segmentation / whole command"},
       {"rugosa_segment/8", "rugosa_segment/7", "linearity 1.3M / 328k faces (4x faces: <= 4.5)"},
       {"rugosa_segment/9", "rugosa_segment/8", "linearity 5.2M / 1.3M faces (4x faces: <= 4.5)"},
       {"rugosa_segment_cli/8", "rugosa_segment_cli/7", "whole command, 1.3M / 328k faces (<= 4.5)"},
       {"rugosa_segment_cli/9", "rugosa_segment_cli/8", "whole command, 5.2M / 1.3M faces (<= 4.5)"}});
}
