// Recovery of the 1-to-4 subdivision hierarchy of a semi-regular mesh.
//
// Based on:
//   G. Taubin, "Detecting and reconstructing subdivision connectivity", The Visual Computer 18(5-6), 2002
//   (the covering-mesh test: every coarse triangle is a centre face and its three neighbours);
//   the seeded linear-time crawler of the Wavelet Transform Toolkit (WTT, uvic-aurora), described in
//   ../shared/docs/algorithms.md section 3.2 and reimplemented here from that description.
//
// One level down: guess a centre face (one of a face and its three neighbours is one), then crawl. The centre
// faces of a subdivided mesh are found from one another: around an odd vertex (valence 6) the two centre faces
// sit three faces apart. Every neighbour of a centre face is a corner face owned by it. The guess is accepted
// when the centres cover the component exactly (4 faces each), the even (corner apex) and odd (centre) vertices
// partition its vertices, every odd vertex has one parent edge, and the coarse mesh has one edge per odd vertex.

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>
#include <cassert>
#include <fmt/format.h>
#include <numeric>

namespace rugosa {
namespace {

// One level of coarsening, in input vertex ids: coarse face r = (A, B, C) with its children in the finer face
// list (corner at A, at B, at C, centre) and its odd vertices on AB, BC, CA.
struct CoarseLevel {
  std::vector<Triangle> triangles;
  std::vector<std::array<Index, 4>> children;
  std::vector<std::array<Index, 3>> odd;
};

enum Role : std::uint8_t { kUnknown = 0, kCentre = 1, kCorner = 2 };
enum VertexClass : std::uint8_t { kNone = 0, kEven = 1, kOdd = 2 };

class Coarsener {
 public:
  // `component` gives each face's connected component (count `components`).
  Coarsener(const std::vector<Triangle>& tris, Index num_vertices, const MeshTopology& topology,
            const std::vector<Index>& component, Index components)
      : tris_(tris), nv_(num_vertices), topo_(topology), component_(component), components_(components) {}

  // Tries one level down on every component; false (with `reason`) if any component has none.
  bool run(CoarseLevel& out, std::string& reason) {
    const Index nf = static_cast<Index>(tris_.size());
    if (nf == 0 || nf % 4 != 0) {
      reason = fmt::format("{} face{} is not a multiple of 4", nf, nf == 1 ? "" : "s");
      return false;
    }
    boundary_.assign(nv_, false);
    for (Index e = 0; e < topo_.num_edges(); ++e)
      if (topo_.is_boundary_edge(e)) boundary_[topo_.edges[e][0]] = boundary_[topo_.edges[e][1]] = true;
    role_.assign(nf, kUnknown);
    owner_.assign(nf, kInvalidIndex);
    vclass_.assign(nv_, kNone);
    parent_.assign(nv_, {kInvalidIndex, kInvalidIndex});

    std::vector<Index> offsets(components_ + 1, 0), faces(nf);
    for (Index f = 0; f < nf; ++f) ++offsets[component_[f] + 1];
    std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
    {
      std::vector<Index> cursor(offsets.begin(), offsets.end() - 1);
      for (Index f = 0; f < nf; ++f) faces[cursor[component_[f]]++] = f;
    }
    for (Index c = 0; c < components_; ++c) {
      const std::span<const Index> comp(faces.data() + offsets[c], offsets[c + 1] - offsets[c]);
      if (!coarsen_component(comp, out)) {
        reason = explain_failure(comp);
        return false;
      }
    }
    return true;
  }

 private:
  bool regular(Index v) const {
    const Index n = topo_.valence(v);
    return boundary_[v] ? n == 4 : n == 6;
  }

  int corner_of(Index f, Index v) const {
    const Triangle& t = tris_[f];
    return t[0] == v ? 0 : t[1] == v ? 1 : t[2] == v ? 2 : -1;
  }

  // The face `steps` faces further around vertex v from face f, or kInvalidIndex at a boundary.
  Index walk(Index f, Index v, int steps) const {
    Index e = topo_.face_edges[f][corner_of(f, v)];
    for (int s = 0; s < steps; ++s) {
      const auto& ef = topo_.edge_faces[e];
      const Index g = ef[0] == f ? ef[1] : ef[0];
      if (g == kInvalidIndex) return kInvalidIndex;
      const int k = corner_of(g, v);
      const Index a = topo_.face_edges[g][k], b = topo_.face_edges[g][(k + 2) % 3];
      e = a == e ? b : a;
      f = g;
    }
    return f;
  }

  Index apex(Index f, Index a, Index b) const {
    for (Index v : tris_[f])
      if (v != a && v != b) return v;
    return kInvalidIndex;
  }

  bool coarsen_component(std::span<const Index> comp, CoarseLevel& out) {
    if (comp.size() % 4 != 0) return false;
    const Index f0 = comp[0];
    std::array<Index, 4> seeds = {f0, topo_.neighbor_face(f0, 0), topo_.neighbor_face(f0, 1),
                                  topo_.neighbor_face(f0, 2)};
    const std::size_t mark = out.triangles.size();
    for (Index seed : seeds) {
      if (seed == kInvalidIndex) continue;
      if (try_seed(seed, comp, out)) return true;
      // Undo: roles of the component's faces, classes and parents of its vertices, its coarse faces.
      for (Index f : comp) {
        role_[f] = kUnknown;
        owner_[f] = kInvalidIndex;
        for (Index v : tris_[f]) {
          vclass_[v] = kNone;
          parent_[v] = {kInvalidIndex, kInvalidIndex};
        }
      }
      out.triangles.resize(mark);
      out.children.resize(mark);
      out.odd.resize(mark);
    }
    return false;
  }

  bool try_seed(Index seed, std::span<const Index> comp, CoarseLevel& out) {
    std::vector<Index>& queue = queue_;
    queue.clear();
    role_[seed] = kCentre;
    queue.push_back(seed);
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const Index c = queue[qi];
      for (int k = 0; k < 3; ++k) {
        const Index v = tris_[c][k];
        if (!regular(v)) return false;
        const Index g = topo_.neighbor_face(c, k);
        if (g == kInvalidIndex || role_[g] == kCentre) return false;  // a centre face has three corner faces
        if (role_[g] == kCorner && owner_[g] != c) return false;
        role_[g] = kCorner;
        owner_[g] = c;
        const Index h = walk(c, v, 3);  // the centre face on the other side of v's parent edge
        if (h == kInvalidIndex) continue;
        if (role_[h] == kCorner) return false;
        if (role_[h] == kUnknown) {
          role_[h] = kCentre;
          queue.push_back(h);
        }
      }
    }
    if (queue.size() * 4 != comp.size()) return false;

    std::size_t component_vertices = 0, classified = 0;
    for (Index f : comp)
      for (Index v : tris_[f])
        if (vclass_[v] == kNone) {
          vclass_[v] = 3;  // seen
          ++component_vertices;
        }
    auto classify = [&](Index v, VertexClass c) {
      if (vclass_[v] == c) return true;
      if (vclass_[v] != 3) return false;  // both even and odd
      vclass_[v] = c;
      ++classified;
      return true;
    };
    for (Index c : queue) {
      const Index o0 = tris_[c][0], o1 = tris_[c][1], o2 = tris_[c][2];
      const Index g0 = topo_.neighbor_face(c, 0), g1 = topo_.neighbor_face(c, 1), g2 = topo_.neighbor_face(c, 2);
      const Index A = apex(g2, o2, o0), B = apex(g0, o0, o1), C = apex(g1, o1, o2);
      if (A == B || B == C || C == A) return false;
      if (!classify(o0, kOdd) || !classify(o1, kOdd) || !classify(o2, kOdd)) return false;
      if (!classify(A, kEven) || !classify(B, kEven) || !classify(C, kEven)) return false;
      const std::array<Index, 3> odd = {o0, o1, o2};
      const std::array<Index, 3> ends = {A, B, C};
      for (int k = 0; k < 3; ++k) {
        const std::array<Index, 2> p = {std::min(ends[k], ends[(k + 1) % 3]), std::max(ends[k], ends[(k + 1) % 3])};
        auto& have = parent_[odd[k]];
        if (have[0] == kInvalidIndex)
          have = p;
        else if (have != p)
          return false;
      }
      out.triangles.push_back({A, B, C});
      out.children.push_back({g2, g0, g1, c});
      out.odd.push_back(odd);
    }
    if (classified != component_vertices) return false;
    // V_fine = V_coarse + E_coarse: one coarse edge per odd vertex (checked on the coarse topology by the caller).
    return true;
  }

  std::string explain_failure(std::span<const Index> comp) const {
    if (comp.size() % 4 != 0) return fmt::format("a component has {} faces, not a multiple of 4", comp.size());
    for (Index f : comp)
      for (int k = 0; k < 3; ++k) {
        const Index a = tris_[f][k], b = tris_[f][(k + 1) % 3];
        if (a < b && !regular(a) && !regular(b))
          return fmt::format("vertices {} and {} are adjacent and both irregular (valences {} and {})", a, b,
                             topo_.valence(a), topo_.valence(b));
      }
    return "its faces do not group into quadrisected triangles";
  }

  const std::vector<Triangle>& tris_;
  Index nv_;
  const MeshTopology& topo_;
  const std::vector<Index>& component_;
  Index components_;
  std::vector<bool> boundary_;
  std::vector<std::uint8_t> role_;
  std::vector<Index> owner_;
  std::vector<std::uint8_t> vclass_;
  std::vector<std::array<Index, 2>> parent_;
  std::vector<Index> queue_;
};

// Checks the coarse mesh of a step: manifold edges, and exactly one coarse edge per odd vertex.
bool coarse_is_valid(const CoarseLevel& level, const MeshTopology& coarse_topo, Index nv, std::string& reason) {
  for (Index e = 0; e < coarse_topo.num_edges(); ++e)
    if (coarse_topo.edge_face_count[e] > 2) {
      reason = "the coarser mesh would have an edge with more than two faces";
      return false;
    }
  std::vector<bool> seen(nv, false);
  std::size_t odd_count = 0;
  for (const auto& o : level.odd)
    for (Index v : o)
      if (!seen[v]) {
        seen[v] = true;
        ++odd_count;
      }
  if (odd_count != coarse_topo.num_edges()) {
    reason = "the coarser mesh would not have one edge per removed vertex";
    return false;
  }
  return true;
}

// Runs the coarsening steps on `tris` (input vertex ids, adjacency `topo`), fine to coarse; returns them, and
// the reason it stopped. A coarse face belongs to the component of its children.
std::vector<CoarseLevel> coarsen_all(std::vector<Triangle> tris, Index nv, MeshTopology topo,
                                     std::vector<Index> component, Index components, int max_levels,
                                     std::string& reason) {
  std::vector<CoarseLevel> steps;
  reason.clear();
  while (max_levels < 0 || static_cast<int>(steps.size()) < max_levels) {
    CoarseLevel level;
    std::string why;
    if (!Coarsener(tris, nv, topo, component, components).run(level, why)) {
      reason = steps.empty() ? why : "the base mesh is not subdivided: " + why;
      break;
    }
    MeshTopology coarse_topo = build_topology(level.triangles, nv);
    if (!coarse_is_valid(level, coarse_topo, nv, why)) {
      reason = steps.empty() ? why : "the base mesh is not subdivided: " + why;
      break;
    }
    std::vector<Index> coarse_component(level.triangles.size());
    for (std::size_t r = 0; r < coarse_component.size(); ++r) coarse_component[r] = component[level.children[r][3]];
    component = std::move(coarse_component);
    topo = std::move(coarse_topo);
    tris = level.triangles;
    steps.push_back(std::move(level));
  }
  return steps;
}

}  // namespace

SubdivisionHierarchy recover_hierarchy(const TriangleMesh& mesh, const HierarchyOptions& options) {
  const Index nv = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  SubdivisionHierarchy h;
  MeshTopology topo = build_topology(mesh);
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.edge_face_count[e] > 2)
      throw MeshError(fmt::format("edge ({}, {}) has more than two faces", topo.edges[e][0], topo.edges[e][1]));
  FaceComponents comps = face_components(topo);
  const Index input_edges = topo.num_edges();

  // Each component's own depth, when there are several (the whole mesh gets the smallest).
  if (comps.count <= 1) {
    h.component_levels.assign(comps.count, 0);
  } else {
    std::vector<std::vector<Triangle>> parts(comps.count);
    for (Index f = 0; f < nf; ++f) parts[comps.component_of_face[f]].push_back(mesh.triangles[f]);
    for (auto& part : parts) {
      std::string ignored;
      MeshTopology part_topo = build_topology(part, nv);
      std::vector<Index> one(part.size(), 0);
      h.component_levels.push_back(static_cast<int>(
          coarsen_all(std::move(part), nv, std::move(part_topo), std::move(one), 1, -1, ignored).size()));
    }
  }
  std::vector<CoarseLevel> steps = coarsen_all(mesh.triangles, nv, std::move(topo), std::move(comps.component_of_face),
                                               comps.count, options.max_levels, h.stop_reason);
  const int J = static_cast<int>(steps.size());
  if (comps.count == 1) h.component_levels[0] = J;

  // Canonical numbering, from the base up. Level j's faces map to the coarse faces of steps[J - 1 - j].
  h.vertex_rank.assign(nv, kInvalidIndex);
  h.vertex_order.reserve(nv);
  h.levels.resize(J + 1);
  std::vector<Index> canon_to_step;  // canonical face of the current level -> face of its step list
  if (J == 0) {
    canon_to_step.resize(nf);
    std::iota(canon_to_step.begin(), canon_to_step.end(), Index{0});
  }
  // Base vertices in order of first use by the base faces; then isolated vertices at the end of level 0.
  const std::vector<Triangle>& base = J > 0 ? steps[J - 1].triangles : mesh.triangles;
  for (const Triangle& t : base)
    for (Index v : t)
      if (h.vertex_rank[v] == kInvalidIndex) {
        h.vertex_rank[v] = static_cast<Index>(h.vertex_order.size());
        h.vertex_order.push_back(v);
      }
  auto ranked = [&](const Triangle& t) { return Triangle{h.vertex_rank[t[0]], h.vertex_rank[t[1]], h.vertex_rank[t[2]]}; };
  h.levels[0].triangles.reserve(base.size());
  for (const Triangle& t : base) h.levels[0].triangles.push_back(ranked(t));
  if (J > 0) {
    canon_to_step.resize(base.size());
    std::iota(canon_to_step.begin(), canon_to_step.end(), Index{0});
  }

  for (int j = 0; j < J; ++j) {
    HierarchyLevel& level = h.levels[j];
    level.num_vertices = static_cast<Index>(h.vertex_order.size());
    const MeshTopology level_topo = build_topology(level.triangles, level.num_vertices);
    level.edges = level_topo.edges;
    level.num_edges = level_topo.num_edges();
    const CoarseLevel& step = steps[J - 1 - j];
    h.vertex_order.resize(std::size_t{level.num_vertices} + level_topo.num_edges(), kInvalidIndex);
    std::vector<Index> next(std::size_t{4} * level.triangles.size());
    for (Index f = 0; f < level.triangles.size(); ++f) {
      const Index r = canon_to_step[f];
      const Triangle& canon = level.triangles[f];
      const Triangle& rec = step.triangles[r];
      for (int k = 0; k < 3; ++k) {
        // The canonical corner k may be any corner of the recovered triangle (rotation or reflection).
        const Index a = h.vertex_order[canon[k]], b = h.vertex_order[canon[(k + 1) % 3]];
        int slot = -1;
        for (int s = 0; s < 3; ++s) {
          if (rec[s] == a) next[4 * f + k] = step.children[r][s];
          const Index p = rec[s], q = rec[(s + 1) % 3];
          if ((p == a && q == b) || (p == b && q == a)) slot = s;
        }
        assert(slot >= 0);
        const Index odd = step.odd[r][slot];
        const Index id = level.num_vertices + level_topo.face_edges[f][k];
        h.vertex_order[id] = odd;
        h.vertex_rank[odd] = id;
      }
      next[4 * f + 3] = step.children[r][3];
    }
    h.levels[j + 1].triangles = subdivide_1to4(level.triangles, level.num_vertices, level_topo).triangles;
    canon_to_step = std::move(next);
  }
  // Vertices in no face go last, so that every input vertex has a rank.
  for (Index v = 0; v < nv; ++v)
    if (h.vertex_rank[v] == kInvalidIndex) {
      h.vertex_rank[v] = static_cast<Index>(h.vertex_order.size());
      h.vertex_order.push_back(v);
    }
  HierarchyLevel& finest = h.levels[J];
  finest.num_vertices = static_cast<Index>(h.vertex_order.size());
  // E' = 2E + 3F for one 1-to-4 step: no adjacency of the finest level is needed.
  finest.num_edges = J == 0 ? input_edges
                            : 2 * h.levels[J - 1].num_edges + 3 * static_cast<Index>(h.levels[J - 1].triangles.size());
  h.face_order = std::move(canon_to_step);

  // The canonical finest level must be the input's faces (as vertex sets, in the same orientation).
  for (Index f = 0; f < nf; ++f) {
    Triangle a = finest.triangles[f], b = ranked(mesh.triangles[h.face_order[f]]);
    while (a[0] != b[0]) std::rotate(a.begin(), a.begin() + 1, a.end());
    if (a != b && !(a[0] == b[0] && a[1] == b[2] && a[2] == b[1]))
      throw std::logic_error("recover_hierarchy: canonical faces do not match the input");
  }
  return h;
}

std::vector<Vec3> level_ordered_positions(const SubdivisionHierarchy& h, const TriangleMesh& mesh) {
  std::vector<Vec3> p(h.vertex_order.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = mesh.positions[h.vertex_order[i]];
  return p;
}

TriangleMesh level_mesh(const SubdivisionHierarchy& h, const TriangleMesh& mesh, int j) {
  if (j < 0 || j > h.depth())
    throw InvalidArgument(fmt::format("level {} does not exist (the mesh has levels 0 to {})", j, h.depth()));
  TriangleMesh m;
  m.triangles = h.levels[j].triangles;
  m.positions.resize(h.levels[j].num_vertices);
  for (Index i = 0; i < m.num_vertices(); ++i) m.positions[i] = mesh.positions[h.vertex_order[i]];
  return m;
}

}  // namespace rugosa
