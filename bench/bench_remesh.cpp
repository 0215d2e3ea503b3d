// Remeshing: rugosa's remesh with the defaults a user gets (an output of about the input's size) against CGAL's
// isotropic_remeshing producing the same number of faces (ratio CGAL / rugosa, same run; the target is >= 5 on
// scans of a million faces), and the Hausdorff distances of rugosa's quality report cross-checked with CGAL's
// approximate_Hausdorff_distance. Inputs: CGAL's demo meshes (scripts/fetch-cgal-data.sh), the two nearest to
// 100k faces, and a scan-like mesh of 1.16M faces (CGAL's isotropic remeshing of armadillo.off, made by
// make_scan_like into RUGOSA_SCAN_MESH; scripts/bench.sh makes it); then the quality targets with the defaults
// on four demo meshes (`targets_met` = 1: none of RemeshResult::missed_targets()).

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

// 75,408 and 88,928 faces, and the scan-like mesh (not a demo mesh: see data_path()).
const char* const kMeshes[] = {"bunny00.off", "refined_elephant.off", "scan-like"};

std::filesystem::path data_path(const char* name) {
  if (std::string(name) == "scan-like") {
    const char* scan = std::getenv("RUGOSA_SCAN_MESH");
    if (!scan) throw std::runtime_error("set RUGOSA_SCAN_MESH to the output of make_scan_like (scripts/bench.sh)");
    return scan;
  }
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
  for (auto _ : state) r = remesh(in);  // the defaults a user gets
  rugosa_faces[i] = r.mesh.num_faces();
  quality_counters(state, in, r);
  state.counters["faces_per_s"] = benchmark::Counter(static_cast<double>(r.mesh.num_faces()), benchmark::Counter::kIsRate);
}

// The quality targets on four demo meshes, with the defaults.
void quality_with_defaults(benchmark::State& state) {
  const char* name = kQualityMeshes[state.range(0)];
  const TriangleMesh& in = input(name);
  RemeshResult r;
  for (auto _ : state) r = remesh(in);
  quality_counters(state, in, r);
  state.counters["levels"] = r.levels;
  state.counters["edge_length_ratio"] = r.quality.edge_length_ratio;
  state.counters["tangential_pct"] = r.tangential_percent;
  state.counters["targets_met"] = r.missed_targets().empty();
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

BENCHMARK(rugosa_remesh)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(rugosa_remesh_without_report)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(cgal_isotropic_remeshing)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(quality_with_defaults)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"cgal_isotropic_remeshing/0", "rugosa_remesh/0", "bunny00: CGAL isotropic_remeshing / rugosa remesh"},
       {"cgal_isotropic_remeshing/1", "rugosa_remesh/1", "refined_elephant: CGAL isotropic_remeshing / rugosa remesh"},
       {"cgal_isotropic_remeshing/2", "rugosa_remesh/2",
        "scan-like 1.16M faces: CGAL isotropic_remeshing / rugosa remesh (>= 5)"},
       {"cgal_isotropic_remeshing/2", "rugosa_remesh_without_report/2",
        "scan-like 1.16M faces: CGAL isotropic_remeshing / rugosa remesh without its quality report"},
       {"cgal_isotropic_remeshing/0", "rugosa_remesh_without_report/0",
        "bunny00: CGAL isotropic_remeshing / rugosa remesh without its quality report"},
       {"cgal_isotropic_remeshing/1", "rugosa_remesh_without_report/1",
        "refined_elephant: CGAL isotropic_remeshing / rugosa remesh without its quality report"}});
}
