// Remeshing (issue 7): remeshing a ~100k-face mesh to 4 levels must take less time than CGAL's
// isotropic_remeshing producing about the same number of faces (ratio CGAL / rugosa >= 1, same run), and the
// Hausdorff distances of rugosa's quality report are cross-checked with CGAL's approximate_Hausdorff_distance.
// Inputs: CGAL's demo meshes (scripts/fetch-cgal-data.sh), the two nearest to 100k faces for the times, and the
// issue's four (elephant, armadillo, bunny00, ChineseDragon-10kv) for the quality targets at 4 levels: Hausdorff
// max <= 0.5% and RMS <= 0.1% of the diagonal, no flipped and no degenerate face (`targets_met` = 1).

#include "bench_support.hpp"

#include <rugosa/io.hpp>
#include <rugosa/remesh.hpp>

#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

namespace {

using namespace rugosa;
using Kernel = CGAL::Simple_cartesian<double>;
using Surface = CGAL::Surface_mesh<Kernel::Point_3>;
namespace PMP = CGAL::Polygon_mesh_processing;

const char* const kMeshes[] = {"bunny00.off", "refined_elephant.off"};  // 75,408 and 88,928 faces

std::filesystem::path data_path(const char* name) {
  const char* env = std::getenv("RUGOSA_CGAL_DATA");
  return std::filesystem::path(env ? env : RUGOSA_CGAL_DATA) / "meshes" / name;
}

const char* const kQualityMeshes[] = {"elephant.off", "armadillo.off", "bunny00.off", "ChineseDragon-10kv.off"};

const TriangleMesh& input(const char* name) {
  static std::map<std::string, TriangleMesh> meshes;
  auto& m = meshes[name];
  if (m.triangles.empty()) m = read_mesh(data_path(name)).mesh;
  return m;
}
const TriangleMesh& input(int i) { return input(kMeshes[i]); }

Surface to_surface(const TriangleMesh& m) {
  Surface s;
  std::vector<Surface::Vertex_index> v;
  v.reserve(m.num_vertices());
  for (const Vec3& p : m.positions) v.push_back(s.add_vertex({p.x(), p.y(), p.z()}));
  for (const Triangle& t : m.triangles) s.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return s;
}

double area(const TriangleMesh& m) {
  double a = 0;
  for (Index f = 0; f < m.num_faces(); ++f) a += face_area(m, f);
  return a;
}

std::map<int, std::size_t> rugosa_faces;  // output faces of rugosa's remeshing, the target of CGAL's

// rugosa's quality report of `r` as counters, next to CGAL's sampled one-sided Hausdorff distances (4 samples per
// face of the sampled mesh, plus its vertices).
void quality_counters(benchmark::State& state, const TriangleMesh& in, const RemeshResult& r) {
  const Surface a = to_surface(in), b = to_surface(r.mesh);
  const auto [lo, hi] = bounding_box(in);
  const double d = (hi - lo).norm();
  const double in_to_out = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(
      a, b, CGAL::parameters::number_of_points_on_faces(4 * in.num_faces()));
  const double out_to_in = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(
      b, a, CGAL::parameters::number_of_points_on_faces(4 * r.mesh.num_faces()));
  state.counters["input_faces"] = static_cast<double>(in.num_faces());
  state.counters["output_faces"] = static_cast<double>(r.mesh.num_faces());
  state.counters["rugosa_max_pct"] = r.quality.max_percent;
  state.counters["rugosa_in_to_out_pct"] = r.quality.input_to_output_max_percent;
  state.counters["rugosa_out_to_in_pct"] = r.quality.output_to_input_max_percent;
  state.counters["cgal_in_to_out_pct"] = 100 * in_to_out / d;
  state.counters["cgal_out_to_in_pct"] = 100 * out_to_in / d;
  state.counters["rugosa_rms_pct"] = r.quality.rms_percent;
  state.counters["flipped"] = static_cast<double>(r.quality.flipped_faces);
  state.counters["degenerate"] = static_cast<double>(r.quality.degenerate_faces);
}

void rugosa_remesh(benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  const TriangleMesh& in = input(i);
  RemeshResult r;
  for (auto _ : state) r = remesh(in);  // the defaults a user gets: 4 levels, base of input faces / 16
  rugosa_faces[i] = r.mesh.num_faces();
  quality_counters(state, in, r);
  state.counters["faces_per_s"] = benchmark::Counter(static_cast<double>(r.mesh.num_faces()), benchmark::Counter::kIsRate);
}

// The quality targets at 4 levels on its four meshes, with the defaults.
void quality_at_4_levels(benchmark::State& state) {
  const char* name = kQualityMeshes[state.range(0)];
  const TriangleMesh& in = input(name);
  RemeshResult r;
  for (auto _ : state) r = remesh(in);
  quality_counters(state, in, r);
  state.counters["unfolding_round"] = r.unfolded;
  state.counters["targets_met"] = r.quality.max_percent <= 0.5 && r.quality.rms_percent <= 0.1 &&
                                  r.quality.flipped_faces == 0 && r.quality.degenerate_faces == 0;
  state.SetLabel(name);
}

// The remeshing alone, without the quality report that rugosa_remesh includes (CGAL's remeshing makes none).
void rugosa_remesh_without_report(benchmark::State& state) {
  const TriangleMesh& in = input(static_cast<int>(state.range(0)));
  RemeshResult r;
  for (auto _ : state) r = remesh(in, {.measure_quality = false});
  state.counters["output_faces"] = static_cast<double>(r.mesh.num_faces());
}

// CGAL's isotropic remeshing with its defaults (one iteration), at the edge length that gives about as many
// faces as rugosa's output: for near-equilateral triangles, faces = area / (sqrt(3) / 4 L^2), corrected by one
// calibration run.
void cgal_isotropic_remeshing(benchmark::State& state) {
  const int i = static_cast<int>(state.range(0));
  const TriangleMesh& in = input(i);
  const std::size_t target = rugosa_faces.count(i) ? rugosa_faces[i] : 16 * in.num_faces();
  double length = std::sqrt(4 * area(in) / (std::sqrt(3.0) * static_cast<double>(target)));
  {  // Calibration, not timed: CGAL splits above 4/3 L and collapses below 4/5 L, which makes about 20% more faces.
    Surface s = to_surface(in);
    PMP::isotropic_remeshing(s.faces(), length, s);
    length *= std::sqrt(static_cast<double>(s.number_of_faces()) / static_cast<double>(target));
  }
  std::size_t faces = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Surface s = to_surface(in);
    state.ResumeTiming();
    PMP::isotropic_remeshing(s.faces(), length, s);
    faces = s.number_of_faces();
  }
  state.counters["target_faces"] = static_cast<double>(target);
  state.counters["output_faces"] = static_cast<double>(faces);
  state.counters["faces_per_s"] = benchmark::Counter(static_cast<double>(faces), benchmark::Counter::kIsRate);
}

BENCHMARK(rugosa_remesh)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(rugosa_remesh_without_report)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(cgal_isotropic_remeshing)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(quality_at_4_levels)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"cgal_isotropic_remeshing/0", "rugosa_remesh/0", "bunny00: CGAL isotropic_remeshing / rugosa remesh (>= 1)"},
       {"cgal_isotropic_remeshing/1", "rugosa_remesh/1",
        "refined_elephant: CGAL isotropic_remeshing / rugosa remesh (>= 1)"},
       {"cgal_isotropic_remeshing/0", "rugosa_remesh_without_report/0",
        "bunny00: CGAL isotropic_remeshing / rugosa remesh without its quality report"},
       {"cgal_isotropic_remeshing/1", "rugosa_remesh_without_report/1",
        "refined_elephant: CGAL isotropic_remeshing / rugosa remesh without its quality report"}});
}
