// 1-to-4 triangle split (Loop 1987 connectivity; Lounsbery 1994 uses it for multiresolution analysis).

#include <rugosa/subdivision.hpp>

#include <cassert>

namespace rugosa {

SubdivisionStep subdivide_1to4(const TriangleMesh& coarse, const MeshTopology& topology) {
  return subdivide_1to4(coarse.triangles, coarse.num_vertices(), topology);
}

SubdivisionStep subdivide_1to4(std::span<const Triangle> triangles, Index num_vertices, const MeshTopology& topology) {
  return subdivide_1to4(triangles, num_vertices, topology.face_edges, topology.num_edges());
}

SubdivisionStep subdivide_1to4(std::span<const Triangle> triangles, Index num_vertices,
                               std::span<const std::array<Index, 3>> face_edges, Index num_edges) {
  assert(face_edges.size() == triangles.size());
  SubdivisionStep step;
  step.num_even = num_vertices;
  step.num_odd = num_edges;
  step.triangles.reserve(std::size_t{4} * triangles.size());
  for (Index f = 0; f < triangles.size(); ++f) {
    const Triangle& t = triangles[f];
    // m[k] is the odd vertex on edge k = (t[k], t[k+1]).
    const Index m0 = step.num_even + face_edges[f][0];
    const Index m1 = step.num_even + face_edges[f][1];
    const Index m2 = step.num_even + face_edges[f][2];
    step.triangles.push_back({t[0], m0, m2});
    step.triangles.push_back({m0, t[1], m1});
    step.triangles.push_back({m2, m1, t[2]});
    step.triangles.push_back({m0, m1, m2});
  }
  return step;
}

TriangleMesh subdivide_midpoint(const TriangleMesh& coarse) {
  const MeshTopology topo = build_topology(coarse);
  SubdivisionStep step = subdivide_1to4(coarse, topo);
  TriangleMesh fine;
  fine.positions = coarse.positions;
  fine.positions.reserve(std::size_t{step.num_even} + step.num_odd);
  for (const auto& e : topo.edges) fine.positions.push_back(0.5 * (coarse.positions[e[0]] + coarse.positions[e[1]]));
  fine.triangles = std::move(step.triangles);
  return fine;
}

}  // namespace rugosa
