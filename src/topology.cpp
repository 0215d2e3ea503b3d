// Linear-time adjacency of an indexed triangle mesh. Edges are found by bucketing half-edges on their
// smaller endpoint (a counting sort), so no hash map and no global sort is needed.

#include <rugosa/errors.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>
#include <cassert>
#include <fmt/format.h>
#include <numeric>

namespace rugosa {
namespace {

struct HalfEdgeKey {
  Index hi;      // larger endpoint
  Index corner;  // 3 f + k
};

void sort_bucket(HalfEdgeKey* first, HalfEdgeKey* last) {
  auto less = [](const HalfEdgeKey& a, const HalfEdgeKey& b) {
    return a.hi != b.hi ? a.hi < b.hi : a.corner < b.corner;
  };
  if (last - first < 2) return;  // also an empty bucket of an empty array (first == nullptr)
  if (last - first > 16) {
    std::sort(first, last, less);
    return;
  }
  for (HalfEdgeKey* i = first + 1; i < last; ++i) {  // buckets hold ~3 entries: insertion sort
    HalfEdgeKey key = *i;
    HalfEdgeKey* j = i;
    for (; j > first && less(key, *(j - 1)); --j) *j = *(j - 1);
    *j = key;
  }
}

// Compressed adjacency lists from (owner, item) pairs given by `for_each(emit)`.
// `items` null: the offsets alone.
template <typename ForEach>
void build_csr(Index num_owners, ForEach for_each, std::vector<Index>& offsets, std::vector<Index>* items) {
  offsets.assign(std::size_t{num_owners} + 1, 0);
  for_each([&](Index owner, Index) { ++offsets[owner + 1]; });
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  if (!items) return;
  items->resize(offsets.back());
  std::vector<Index> cursor(offsets.begin(), offsets.end() - 1);
  for_each([&](Index owner, Index item) { (*items)[cursor[owner]++] = item; });
}

// Numbers the edges of `triangles` in the order of their smaller endpoint, then the larger one, calling
// new_edge(lo, hi) for each edge and half_edge(f, k) for the half-edges on it, right after their edge.
template <typename NewEdge, typename HalfEdge>
void bucket_edges(std::span<const Triangle> triangles, Index nv, NewEdge new_edge, HalfEdge half_edge) {
  const Index nf = static_cast<Index>(triangles.size());
  std::vector<Index> offsets(std::size_t{nv} + 1, 0);
  for (const Triangle& t : triangles)
    for (int k = 0; k < 3; ++k) {
      assert(t[k] < nv);
      ++offsets[std::min(t[k], t[(k + 1) % 3]) + 1];
    }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<HalfEdgeKey> keys(std::size_t{3} * nf);
  {
    std::vector<Index> cursor(offsets.begin(), offsets.end() - 1);
    for (Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = triangles[f][k], b = triangles[f][(k + 1) % 3];
        keys[cursor[std::min(a, b)]++] = {std::max(a, b), 3 * f + static_cast<Index>(k)};
      }
  }
  for (Index v = 0; v < nv; ++v) {
    HalfEdgeKey* first = keys.data() + offsets[v];
    HalfEdgeKey* last = keys.data() + offsets[v + 1];
    sort_bucket(first, last);
    for (HalfEdgeKey* it = first; it != last; ++it) {
      if (it == first || it->hi != (it - 1)->hi) new_edge(v, it->hi);
      half_edge(it->corner / 3, static_cast<int>(it->corner % 3));
    }
  }
}

}  // namespace

MeshTopology build_topology(const TriangleMesh& mesh) { return build_topology(mesh.triangles, mesh.num_vertices()); }

EdgeNumbering number_edges(std::span<const Triangle> triangles, Index nv) {
  EdgeNumbering out;
  out.face_edges.resize(triangles.size());
  out.edges.reserve(std::size_t{3} * triangles.size() / 2 + 1);
  Index count = 0;
  bucket_edges(
      triangles, nv,
      [&](Index lo, Index hi) {
        out.edges.push_back({lo, hi});
        count = 0;
      },
      [&](Index f, int k) {
        out.face_edges[f][k] = static_cast<Index>(out.edges.size() - 1);
        out.max_faces_per_edge = std::max(out.max_faces_per_edge, ++count);
      });
  return out;
}

namespace {
// The vertex rings of `topo`, whose edges are numbered; without `lists`, the edge offsets alone.
void build_rings(MeshTopology& topo, std::span<const Triangle> triangles, Index nv, bool lists = true) {
  const Index nf = static_cast<Index>(triangles.size());
  build_csr(
      nv,
      [&](auto emit) {
        for (Index e = 0; e < topo.num_edges(); ++e) {
          emit(topo.edges[e][0], e);
          if (topo.edges[e][1] != topo.edges[e][0]) emit(topo.edges[e][1], e);
        }
      },
      topo.vertex_edge_offsets, lists ? &topo.vertex_edges : nullptr);
  if (!lists) return;
  build_csr(
      nv,
      [&](auto emit) {
        for (Index f = 0; f < nf; ++f)
          for (int k = 0; k < 3; ++k) emit(triangles[f][k], f);
      },
      topo.vertex_face_offsets, &topo.vertex_faces);
}

// Records face f on edge e, after the faces already there.
void add_edge_face(MeshTopology& topo, Index e, Index f) {
  Index& count = topo.edge_face_count[e];
  if (count < 2)
    topo.edge_faces[e][count] = f;
  else
    topo.extra_edge_faces.push_back({e, f});
  ++count;
}
}  // namespace

MeshTopology build_topology(std::span<const Triangle> triangles, Index nv) {
  const Index nf = static_cast<Index>(triangles.size());
  MeshTopology topo;
  topo.face_edges.resize(nf);
  topo.edges.reserve(std::size_t{3} * nf / 2 + 1);
  topo.edge_faces.reserve(topo.edges.capacity());
  topo.edge_face_count.reserve(topo.edges.capacity());
  bucket_edges(
      triangles, nv,
      [&](Index lo, Index hi) {
        topo.edges.push_back({lo, hi});
        topo.edge_faces.push_back({kInvalidIndex, kInvalidIndex});
        topo.edge_face_count.push_back(0);
      },
      [&](Index f, int k) {
        const Index e = static_cast<Index>(topo.edges.size() - 1);
        topo.face_edges[f][k] = e;
        add_edge_face(topo, e, f);
      });
  build_rings(topo, triangles, nv);
  return topo;
}

MeshTopology build_topology(std::span<const Triangle> triangles, Index nv, std::span<const std::array<Index, 2>> edges,
                            std::span<const std::array<Index, 3>> face_edges, bool vertex_rings) {
  // The cheap checks of the numbering's shape (that it is the numbering of these triangles is the caller's word).
  if (face_edges.size() != triangles.size())
    throw InvalidArgument(fmt::format("{} face-edge rows for {} triangles", face_edges.size(), triangles.size()));
  for (const auto& [a, b] : edges)
    if (a >= nv || b >= nv) throw InvalidArgument(fmt::format("edge {{{}, {}}} past the {} vertices", a, b, nv));
  for (const auto& row : face_edges)
    for (Index e : row)
      if (e >= edges.size()) throw InvalidArgument(fmt::format("face edge {} past the {} edges", e, edges.size()));
  const Index nf = static_cast<Index>(triangles.size());
  MeshTopology topo;
  topo.edges.assign(edges.begin(), edges.end());
  topo.face_edges.assign(face_edges.begin(), face_edges.end());
  topo.edge_faces.assign(edges.size(), {kInvalidIndex, kInvalidIndex});
  topo.edge_face_count.assign(edges.size(), 0);
  // Faces in order, then their edges in order: each edge meets its half-edges in the order the bucket sort of
  // build_topology() puts them (by corner 3 f + k).
  for (Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      add_edge_face(topo, face_edges[f][k], f);
    }
  std::sort(topo.extra_edge_faces.begin(), topo.extra_edge_faces.end());  // in edge order, as build_topology()'s
  build_rings(topo, triangles, nv, vertex_rings);
  return topo;
}

std::vector<std::vector<Index>> boundary_loops(const TriangleMesh& mesh, const MeshTopology& topo) {
  // Boundary half-edges a -> b in the direction of their face, bucketed by a.
  std::vector<Index> offsets, targets;
  build_csr(
      mesh.num_vertices(),
      [&](auto emit) {
        for (Index e = 0; e < topo.num_edges(); ++e) {
          if (!topo.is_boundary_edge(e)) continue;
          const Index f = topo.edge_faces[e][0];
          const Triangle& t = mesh.triangles[f];
          for (int k = 0; k < 3; ++k)
            if (topo.face_edges[f][k] == e) {
              emit(t[k], t[(k + 1) % 3]);
              break;
            }
        }
      },
      offsets, &targets);
  std::vector<bool> used(targets.size(), false);
  std::vector<std::vector<Index>> loops;
  for (Index start = 0; start < mesh.num_vertices(); ++start) {
    for (Index h = offsets[start]; h < offsets[start + 1]; ++h) {
      if (used[h]) continue;
      std::vector<Index> loop;
      Index v = start, cur = h;
      while (true) {
        used[cur] = true;
        loop.push_back(v);
        v = targets[cur];
        if (v == start) break;
        Index next = kInvalidIndex;
        for (Index g = offsets[v]; g < offsets[v + 1]; ++g)
          if (!used[g]) {
            next = g;
            break;
          }
        if (next == kInvalidIndex) break;  // open chain through a non-manifold vertex
        cur = next;
      }
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

FaceComponents face_components(const TriangleMesh& mesh, const MeshTopology& topo) {
  assert(mesh.num_faces() == topo.face_edges.size());
  (void)mesh;
  return face_components(topo);
}

FaceComponents face_components(const MeshTopology& topo) {
  // Union-find over the edges in edge order: sequential reads of the adjacency, random access only to the
  // parent array (4 bytes a face), which beats a breadth-first walk on large shuffled meshes.
  const Index nf = static_cast<Index>(topo.face_edges.size());
  std::vector<Index> parent(nf);
  std::iota(parent.begin(), parent.end(), Index{0});
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto unite = [&](Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the smallest face of its set
  };
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.edge_faces[e][1] != kInvalidIndex) unite(topo.edge_faces[e][0], topo.edge_faces[e][1]);
  for (const auto& [e, f] : topo.extra_edge_faces) unite(topo.edge_faces[e][0], f);
  FaceComponents result;
  result.component_of_face.assign(nf, kInvalidIndex);
  for (Index f = 0; f < nf; ++f) {  // numbered in order of first face: roots come before their members
    const Index r = find(f);
    if (r == f) result.component_of_face[f] = result.count++;
    result.component_of_face[f] = result.component_of_face[r];
  }
  return result;
}

}  // namespace rugosa
