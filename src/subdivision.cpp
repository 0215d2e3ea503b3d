// 1-to-4 triangle split (Loop 1987 connectivity; Lounsbery 1994 uses it for multiresolution analysis).

#include "parallel.hpp"

#include <rugosa/subdivision.hpp>

#include <cassert>
#include <utility>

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
  step.triangles.resize(std::size_t{4} * triangles.size());
  Triangle* out = step.triangles.data();
  detail::for_two_halves(triangles.size(), std::size_t{1} << 16, [&](std::size_t first, std::size_t last) {
    for (std::size_t f = first; f < last; ++f) {
      const Triangle& t = triangles[f];
      // m[k] is the odd vertex on edge k = (t[k], t[k+1]).
      const Index m0 = num_vertices + face_edges[f][0];
      const Index m1 = num_vertices + face_edges[f][1];
      const Index m2 = num_vertices + face_edges[f][2];
      out[4 * f] = {t[0], m0, m2};
      out[4 * f + 1] = {m0, t[1], m1};
      out[4 * f + 2] = {m2, m1, t[2]};
      out[4 * f + 3] = {m0, m1, m2};
    }
  });
  return step;
}

// The fine edges in number_edges()' order (smaller endpoint, then larger), with the fine vertex numbers of
// subdivide_1to4 (even v < #V, odd #V + e): first, for each even vertex v, the halves (v, #V + e) of its coarse
// edges e by increasing e; then, for each coarse edge a, the edges (#V + a, #V + b) to the odd vertices b > a of
// the faces on a, by increasing b. Walking the coarse edges in their order visits each vertex's edges in that order,
// so one cursor per vertex places the halves. A coarse edge with more than two faces, or two faces that share two
// edges (a fine edge then has four faces), takes number_edges() on the fine triangles instead.
EdgeNumbering number_subdivided_edges(std::span<const Triangle> triangles, Index num_vertices,
                                      std::span<const std::array<Index, 2>> edges,
                                      std::span<const std::array<Index, 3>> face_edges) {
  assert(face_edges.size() == triangles.size());
  const Index nf = static_cast<Index>(triangles.size());
  const Index ne = static_cast<Index>(edges.size());
  const Index nv = num_vertices;
  auto fallback = [&] {
    return number_edges(subdivide_1to4(triangles, nv, face_edges, ne).triangles, nv + ne);
  };
  std::vector<std::array<Index, 2>> faces_on(ne, {kInvalidIndex, kInvalidIndex});
  for (Index f = 0; f < nf; ++f)
    for (Index e : face_edges[f]) {
      auto& on = faces_on[e];
      if (on[0] == kInvalidIndex)
        on[0] = f;
      else if (on[1] == kInvalidIndex)
        on[1] = f;
      else
        return fallback();
    }
  EdgeNumbering out;
  out.edges.resize(std::size_t{2} * ne + std::size_t{3} * nf);
  out.face_edges.resize(std::size_t{4} * nf);
  out.max_faces_per_edge = nf > 0 ? 2 : 0;
  // Halves of the coarse edges: half[e] = {at edges[e][0], at edges[e][1]}.
  std::vector<Index> cursor(std::size_t{nv} + 1, 0);
  for (const auto& e : edges) {
    ++cursor[e[0] + 1];
    ++cursor[e[1] + 1];
  }
  for (Index v = 0; v < nv; ++v) cursor[v + 1] += cursor[v];
  std::vector<std::array<Index, 2>> half(ne);
  for (Index e = 0; e < ne; ++e)
    for (int s = 0; s < 2; ++s) {
      half[e][s] = cursor[edges[e][s]]++;
      out.edges[half[e][s]] = {edges[e][s], nv + e};
    }
  // Inner edges: inner[f][k] joins the odd vertices of face f's edges k and k + 1.
  std::vector<std::array<Index, 3>> inner(nf);
  Index next = 2 * ne;
  for (Index a = 0; a < ne; ++a) {
    struct Mate {
      Index edge, face;
      int slot;
    };
    std::array<Mate, 4> mates;
    int n = 0;
    for (Index f : faces_on[a]) {
      if (f == kInvalidIndex) continue;
      const auto& fe = face_edges[f];
      const int k = fe[0] == a ? 0 : fe[1] == a ? 1 : 2;
      // The odd vertices of edges k + 1 and k + 2: joined to a's by inner edges k and k + 2.
      if (fe[(k + 1) % 3] > a) mates[n++] = {fe[(k + 1) % 3], f, k};
      if (fe[(k + 2) % 3] > a) mates[n++] = {fe[(k + 2) % 3], f, (k + 2) % 3};
    }
    for (int i = 1; i < n; ++i)
      for (int j = i; j > 0 && mates[j].edge < mates[j - 1].edge; --j) std::swap(mates[j], mates[j - 1]);
    for (int i = 0; i < n; ++i) {
      if (i > 0 && mates[i].edge == mates[i - 1].edge) return fallback();
      inner[mates[i].face][mates[i].slot] = next;
      out.edges[next++] = {nv + a, nv + mates[i].edge};
    }
  }
  assert(next == out.edges.size());
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = triangles[f];
    const auto& e = face_edges[f];
    auto at = [&](int k, Index v) { return half[e[k]][edges[e[k]][0] == v ? 0 : 1]; };
    const auto& in = inner[f];
    // The faces of subdivide_1to4: {t0, m0, m2}, {m0, t1, m1}, {m2, m1, t2}, {m0, m1, m2}.
    out.face_edges[4 * f] = {at(0, t[0]), in[2], at(2, t[0])};
    out.face_edges[4 * f + 1] = {at(0, t[1]), at(1, t[1]), in[0]};
    out.face_edges[4 * f + 2] = {in[1], at(1, t[2]), at(2, t[2])};
    out.face_edges[4 * f + 3] = {in[0], in[1], in[2]};
  }
  return out;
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
