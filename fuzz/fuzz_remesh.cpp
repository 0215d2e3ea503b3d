// Fuzz target for the remeshing (libFuzzer), the part of rugosa that meets users' irregular meshes. The first
// byte picks the levels (1 or 2), the base size (automatic or 4 to 64 faces) and where the mesh comes from:
// an OFF file of at most 300 faces (the rest of the input), or a fixed irregular mesh (a cube, or the
// built-in patch with a hole) with its coordinates taken from the rest of the input as raw doubles
// (non-finite ones as 0), so that valid connectivity meets any geometry. rugosa::Error is an answer; anything
// else is a bug. A remeshing that returns must be semi-regular with the asked levels (recover_hierarchy()
// finds them), keep the input's genus, components and boundary loops, and have finite positions.

#include "fuzz_support.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/remesh.hpp>
#include <rugosa/validation.hpp>

#include <cstdint>
#include <string_view>

namespace {

using namespace rugosa;
using fuzz::check;

// A cube of 12 triangles (irregular: valences 4 and 5), and the example patch with a hole (its two central
// faces removed, so one more boundary loop).
TriangleMesh cube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}
TriangleMesh holed_patch() {
  TriangleMesh m = make_example(ExampleShape::Patch, {.levels = 0}).mesh;
  m.triangles.erase(m.triangles.begin() + 14, m.triangles.begin() + 16);
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t selector = data[0];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  const int source = selector % 3;  // 0: OFF, 1: cube, 2: patch with a hole
  TriangleMesh mesh;
  if (source == 0) {
    try {
      mesh = read_mesh_from_memory(bytes, "fuzz", {.format = MeshFormat::Off}).mesh;
    } catch (const InputError&) {
      return 0;
    }
    if (mesh.num_faces() > 300 || mesh.num_vertices() > 300) return 0;
  } else {
    static const TriangleMesh shapes[] = {cube(), holed_patch()};
    mesh = shapes[source - 1];
    if (!fuzz::positions_from_bytes(mesh, bytes)) return 0;
  }
  RemeshOptions options;
  options.levels = 1 + (selector / 3) % 2;
  const int base = (selector / 6) % 5;  // 0: automatic; else 4, 8, 16, 64 faces
  options.base_faces = base == 0 ? 0 : std::size_t{1} << (base == 4 ? 6 : base + 1);
  options.max_attempts = 2;
  options.unfold_rounds = 2;
  try {
    const RemeshResult r = remesh(mesh, options);
    for (const Vec3& p : r.mesh.positions) check(p.allFinite(), "a remeshed position is not finite");
    check(recover_hierarchy(r.mesh).depth() >= options.levels, "the remeshed mesh lacks the asked levels");
    const ValidationReport in = validate(mesh), out = validate(r.mesh);
    check(in.genus == out.genus, "the genus changed");
    check(in.components == out.components, "the components changed");
    check(in.boundary_loops == out.boundary_loops, "the boundaries changed");
  } catch (const Error&) {
  }
  return 0;
}
