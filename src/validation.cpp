// Mesh validation: every check is a linear pass over faces, edges or vertex stars.

#include "half_edges.hpp"
#include "manifold_check.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

namespace rugosa {
namespace {

void note(std::string& first, const std::string& what) {
  if (first.empty()) first = what;
}

std::array<Index, 3> sorted(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

bool is_degenerate(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[2] == t[0]; }

// Number of fans (face sets connected through edges at v) around vertex v.
std::size_t count_fans(Index v, const TriangleMesh& mesh, const MeshTopology& topo, std::vector<Index>& faces,
                       std::vector<Index>& parent) {
  auto star = topo.faces_of(v);
  faces.assign(star.begin(), star.end());
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  parent.resize(faces.size());
  std::iota(parent.begin(), parent.end(), Index{0});
  auto find = [&](Index i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto local = [&](Index f) {
    return static_cast<Index>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin());
  };
  std::size_t sets = faces.size();
  for (Index e : topo.edges_of(v)) {
    if (topo.edge_face_count[e] != 2) continue;
    const Index a = find(local(topo.edge_faces[e][0])), b = find(local(topo.edge_faces[e][1]));
    if (a != b) {
      parent[a] = b;
      --sets;
    }
  }
  (void)mesh;
  return sets;
}

}  // namespace

namespace detail {

bool clearly_manifold(const TriangleMesh& mesh) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  if (nf > kMaxPairedFaces || !proper_faces(mesh.triangles, nv)) return false;
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite()) return false;
  std::vector<Index> twin(std::size_t{3} * nf), corners_at(nv);
  if (any_crowded(pair_half_edges(mesh.triangles, nv, corners_at, twin))) return false;
  return single_oriented_fans(
      3 * nf, nv, corners_at, [&](Index h) { return twin[h]; }, [&](Index h) { return mesh.triangles[h / 3][h % 3]; },
      [&](Index h) {
        __builtin_prefetch(&twin[h - h % 3]);
        __builtin_prefetch(&mesh.triangles[h / 3]);
      });
}

}  // namespace detail

ValidationReport validate(const TriangleMesh& mesh, Index first_index) {
  const Index b = first_index;
  ValidationReport r;
  const Index nv = mesh.num_vertices();
  const Index nf = mesh.num_faces();

  for (Index f = 0; f < nf; ++f)
    for (Index v : mesh.triangles[f])
      if (v >= nv) {
        ++r.out_of_range_indices;
        note(r.first_problem, fmt::format("face {} has vertex index {} but there are {} vertices", f + b, v + b, nv));
      }
  for (Index v = 0; v < nv; ++v)
    if (!mesh.positions[v].allFinite()) {
      ++r.nonfinite_coordinates;
      note(r.first_problem, fmt::format("vertex {} has a non-finite coordinate", v + b));
    }
  if (r.out_of_range_indices > 0) return r;  // no adjacency can be built on bad indices

  const MeshTopology topo = build_topology(mesh);
  r.edges = topo.num_edges();

  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    if (is_degenerate(t)) {
      ++r.degenerate_faces;
      note(r.first_problem, fmt::format("face {} repeats a vertex ({}, {}, {})", f + b, t[0] + b, t[1] + b, t[2] + b));
      continue;
    }
    const Vec3 u = mesh.positions[t[1]] - mesh.positions[t[0]];
    const Vec3 w = mesh.positions[t[2]] - mesh.positions[t[0]];
    if (u.cross(w).squaredNorm() <= 1e-24 * u.squaredNorm() * w.squaredNorm()) ++r.zero_area_faces;
    // A duplicate shares edge 0 with its twin: look only at the faces on that edge.
    const Index e = topo.face_edges[f][0];
    auto same = [&](Index g) { return g != kInvalidIndex && g < f && sorted(mesh.triangles[g]) == sorted(t); };
    bool dup = same(topo.edge_faces[e][0]) || same(topo.edge_faces[e][1]);
    if (!dup && topo.edge_face_count[e] > 2)
      for (const auto& [ee, g] : topo.extra_edge_faces) dup = dup || (ee == e && same(g));
    if (dup) {
      ++r.duplicate_faces;
      note(r.first_problem, fmt::format("face {} uses the same vertices as an earlier face ({}, {}, {})", f + b,
                                        t[0] + b, t[1] + b, t[2] + b));
    }
  }

  for (Index e = 0; e < topo.num_edges(); ++e) {
    if (topo.edge_face_count[e] > 2) {
      ++r.nonmanifold_edges;
      note(r.first_problem, fmt::format("edge ({}, {}) is shared by {} faces", topo.edges[e][0] + b, topo.edges[e][1] + b,
                                        topo.edge_face_count[e]));
    } else if (topo.edge_face_count[e] == 2) {
      // Consistent orientation: the two faces traverse the edge in opposite directions.
      auto forward = [&](Index f) {
        const Triangle& t = mesh.triangles[f];
        for (int k = 0; k < 3; ++k)
          if (topo.face_edges[f][k] == e) return t[k] == topo.edges[e][0];
        return false;
      };
      if (forward(topo.edge_faces[e][0]) == forward(topo.edge_faces[e][1])) ++r.inconsistent_orientation_edges;
    }
  }

  std::vector<Index> scratch_faces, scratch_parent;
  for (Index v = 0; v < nv; ++v) {
    if (topo.faces_of(v).empty()) {
      ++r.isolated_vertices;
      continue;
    }
    if (count_fans(v, mesh, topo, scratch_faces, scratch_parent) > 1) {
      ++r.nonmanifold_vertices;
      note(r.first_problem, fmt::format("vertex {} joins separate fans of faces", v + b));
    }
  }

  const FaceComponents comps = face_components(mesh, topo);
  const auto loops = boundary_loops(mesh, topo);
  r.components = comps.count;
  r.boundary_loops = loops.size();

  // Genus per component from Euler's formula V - E + F = 2 - 2g - b.
  std::vector<long> chi(comps.count, 0), holes(comps.count, 0);
  for (Index f = 0; f < nf; ++f) ++chi[comps.component_of_face[f]];
  for (Index e = 0; e < topo.num_edges(); ++e) --chi[comps.component_of_face[topo.edge_faces[e][0]]];
  for (Index v = 0; v < nv; ++v)
    if (!topo.faces_of(v).empty()) ++chi[comps.component_of_face[topo.faces_of(v)[0]]];
  for (const auto& loop : loops) {
    const Index v = loop[0];
    ++holes[comps.component_of_face[topo.faces_of(v)[0]]];
  }
  for (Index c = 0; c < comps.count; ++c) r.genus += (2 - chi[c] - holes[c]) / 2;
  return r;
}

void require_manifold(const TriangleMesh& mesh, const std::string& source, Index first_index) {
  if (detail::clearly_manifold(mesh)) return;  // the common case, without building a MeshTopology
  const ValidationReport r = validate(mesh, first_index);
  if (!r.manifold()) throw NotManifold(source, r.first_problem, r.repairable());
}

}  // namespace rugosa
