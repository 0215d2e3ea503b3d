// Fuzz target for the mesh readers (libFuzzer). The first byte picks the format (or detection from the
// content) and the read options; the rest is the file. A reader must either return a mesh whose every index
// is in range and whose every coordinate is finite, or throw InputError: any other outcome (a crash, a
// sanitizer report, another exception, a hang, an allocation past libFuzzer's -rss_limit_mb) is a bug. A mesh
// that reads back is also written as binary float64 PLY and as OFF and read again: both must give the same
// mesh, bit for bit.

#include "fuzz_support.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace {

using namespace rugosa;

using fuzz::check;

void check_round_trip(const TriangleMesh& mesh, MeshFormat format, bool binary) {
  const std::string bytes =
      encode_mesh(mesh, format, {}, {.binary = binary, .precision = Precision::Float64});
  const MeshFile again = read_mesh_from_memory(bytes, "round trip", {.format = format});
  check(again.mesh.triangles == mesh.triangles, "the faces changed in a round trip");
  check(again.mesh.positions == mesh.positions, "the positions changed in a round trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t selector = data[0];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  ReadOptions options;
  switch (selector % 5) {
    case 0:
      options.format = MeshFormat::Off;
      break;
    case 1:
      options.format = MeshFormat::Ply;
      break;
    case 2:
      options.format = MeshFormat::Obj;
      break;
    case 3:
      options.format = MeshFormat::Stl;
      break;
    default:
      break;  // from the content
  }
  options.triangulate = (selector / 5) % 2 == 1;
  options.attributes = (selector / 10) % 2 == 1;
  MeshFile file;
  try {
    file = read_mesh_from_memory(bytes, "fuzz", options);
  } catch (const InputError&) {
    return 0;
  }
  const TriangleMesh& mesh = file.mesh;
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) check(v < mesh.num_vertices(), "a vertex index is out of range");
  for (const Vec3& p : mesh.positions) check(p.allFinite(), "a coordinate is not finite");
  const auto sizes_match = [](const auto& list, std::size_t n) {
    for (const auto& signal : list) check(signal.values.size() == n, "an attribute has the wrong length");
  };
  const MeshAttributes& a = file.attributes;
  check(a.vertex_colors.empty() || a.vertex_colors.size() == mesh.positions.size(), "vertex colours' length");
  check(a.face_colors.empty() || a.face_colors.size() == mesh.triangles.size(), "face colours' length");
  sizes_match(a.vertex_scalars, mesh.positions.size());
  sizes_match(a.vertex_integers, mesh.positions.size());
  sizes_match(a.face_scalars, mesh.triangles.size());
  sizes_match(a.face_integers, mesh.triangles.size());
  check_round_trip(mesh, MeshFormat::Ply, true);
  check_round_trip(mesh, MeshFormat::Off, false);
  return 0;
}
