// Mesh reading throughput: rugosa's readers against OpenMesh 9's read_mesh on the same >= 1M-face files.
// Target (issue 2): rugosa at least 10x OpenMesh's throughput on OFF and binary PLY.

#include "bench_support.hpp"

#include <rugosa/examples.hpp>
#include <rugosa/io.hpp>
#include <rugosa/topology.hpp>

#ifdef RUGOSA_HAVE_OPENMESH
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#endif

namespace {

using namespace rugosa;

// A 1,310,720-face sphere (8 levels over the icosahedron), written once as OFF and binary PLY.
const std::filesystem::path& input(MeshFormat format) {
  static const auto files = [] {
    const Example ex = make_example(ExampleShape::Sphere, {.levels = 8, .seed = 1});
    const auto off = bench::scratch_dir() / "sphere8.off";
    const auto ply = bench::scratch_dir() / "sphere8.ply";
    write_mesh(off, ex.mesh);
    WriteOptions single;
    single.precision = Precision::Float32;  // the usual binary PLY of scanners and remeshers
    write_mesh(ply, ex.mesh, {}, single);
    return std::pair{off, ply};
  }();
  return format == MeshFormat::Off ? files.first : files.second;
}

void read_rugosa(benchmark::State& state, MeshFormat format) {
  const auto& path = input(format);
  std::size_t faces = 0;
  for (auto _ : state) {
    MeshFile f = read_mesh(path);
    faces = f.mesh.num_faces();
    benchmark::DoNotOptimize(f.mesh.positions.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * faces));
  state.counters["faces"] = static_cast<double>(faces);
}

void read_rugosa_with_topology(benchmark::State& state, MeshFormat format) {
  const auto& path = input(format);
  for (auto _ : state) {
    MeshFile f = read_mesh(path);
    MeshTopology t = build_topology(f.mesh);
    benchmark::DoNotOptimize(t.edges.data());
  }
}

#ifdef RUGOSA_HAVE_OPENMESH
void read_openmesh(benchmark::State& state, MeshFormat format) {
  const auto& path = input(format);
  std::size_t faces = 0;
  for (auto _ : state) {
    OpenMesh::TriMesh_ArrayKernelT<> mesh;
    OpenMesh::IO::Options opt;
    if (format == MeshFormat::Ply) opt += OpenMesh::IO::Options::Binary;
    if (!OpenMesh::IO::read_mesh(mesh, path.string(), opt)) state.SkipWithError("OpenMesh could not read the file");
    faces = mesh.n_faces();
    benchmark::DoNotOptimize(faces);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * faces));
  state.counters["faces"] = static_cast<double>(faces);
}
BENCHMARK_CAPTURE(read_openmesh, off, MeshFormat::Off)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(read_openmesh, ply, MeshFormat::Ply)->Unit(benchmark::kMillisecond)->MinTime(2.0);
#endif

BENCHMARK_CAPTURE(read_rugosa, off, MeshFormat::Off)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(read_rugosa, ply, MeshFormat::Ply)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(read_rugosa_with_topology, off, MeshFormat::Off)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK_CAPTURE(read_rugosa_with_topology, ply, MeshFormat::Ply)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  return rugosa::bench::run_with_ratios(
      argc, argv,
      {{"read_openmesh/off", "read_rugosa/off", "OFF: OpenMesh time / rugosa time (target >= 10)"},
       {"read_openmesh/ply", "read_rugosa/ply", "binary PLY: OpenMesh time / rugosa time (target >= 10)"},
       {"read_openmesh/off", "read_rugosa_with_topology/off", "OFF: OpenMesh time / rugosa read+adjacency"},
       {"read_openmesh/ply", "read_rugosa_with_topology/ply", "binary PLY: OpenMesh time / rugosa read+adjacency"}});
}
