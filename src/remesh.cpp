// Semi-regular remeshing: the base mesh, the attempts, the quality report and label transfer (the rounds of
// splitting are in remesh_levels.cpp, the surface queries in remesh_surface.cpp).
//   Lindstrom & Turk, "Fast and memory efficient polygonal simplification", IEEE Vis 1998, and CGAL's
//     Surface_mesh_simplification (the base by edge collapse, shortest edge first; the link condition keeps
//     the topology);
//   Botsch & Kobbelt, "A remeshing approach to multiresolution modeling", SGP 2004 (the base's isotropic
//     relaxation: valence flips and tangential smoothing, projected back onto the input);
//   Cignoni, Rocchini & Scopigno, "Metro: measuring error on simplified surfaces", CGF 1998 (the two-sided
//     sampled distance, as CGAL's approximate_Hausdorff_distance also computes it).

#include "manifold_check.hpp"
#include "parallel.hpp"
#include "remesh_internal.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/remesh.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <unordered_map>

namespace rugosa {
namespace {

using detail::folds;
using detail::kLookAhead;
using detail::kMinCos;
using detail::kMinParallel;
using detail::raw_normal;
using detail::Surface;
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;

Point to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

// A collapse is made only where none of the faces it leaves around its new point turns over (CGAL's
// Bounded_normal_change_filter) and where the new point and the centroids of those faces stay within
// `tolerance` of the input: shortest-edge-first alone would flatten thin parts (an elephant's tusks) that are
// narrower than the base's edges, which no level can bring back. On a curved surface this also keeps the base
// from getting coarser than the tolerance allows (measured better than a tolerance relative to each face's
// size, docs/design.md), and the automatic levels then get fewer.
// Which input vertices each vertex of the decimated mesh stands for: linked lists, merged on every collapse.
struct Represented {
  std::vector<Index> head, next, tail;
  explicit Represented(Index n) : head(n), next(n, kInvalidIndex), tail(n) {
    for (Index v = 0; v < n; ++v) head[v] = tail[v] = v;
  }
  void merge(Index into, Index from) {  // from's list after into's
    if (into == from || head[from] == kInvalidIndex) return;
    if (head[into] == kInvalidIndex) {
      head[into] = head[from], tail[into] = tail[from];
    } else {
      next[tail[into]] = head[from];
      tail[into] = tail[from];
    }
    head[from] = tail[from] = kInvalidIndex;
  }
};

// Input vertex p is near enough to face (a, b, c).
bool faithful_to(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double tolerance) {
  return (detail::closest_on_triangle(p, a, b, c) - p).squaredNorm() <= tolerance * tolerance;
}

template <class Inner>
struct StayNearFilter {
  Inner inner;
  const Surface* surface;
  double tolerance;
  const std::vector<Vec3>* input;
  const std::vector<Index>* face_at;  // per input vertex, a face that uses it
  const Represented* represented;
  template <class Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile,
                                                      boost::optional<typename Profile::Point> op) const {
    op = inner(profile, op);
    if (!op || !std::isfinite(tolerance)) return op;
    const Vec3 q = to_vec(*op);
    // A face of the input at one of the edge's ends: where the closest points are, to start the searches from.
    const Index hint = (*face_at)[profile.v0().idx()];
    if (!near_surface(q, profile, hint)) return {};
    const auto& vpm = profile.vertex_point_map();
    const auto& triangles = profile.triangles();
    thread_local std::vector<std::array<Vec3, 3>> star;
    star.clear();
    auto it = triangles.begin();
    if (profile.left_face_exists()) ++it;
    if (profile.right_face_exists()) ++it;
    for (; it != triangles.end(); ++it) {  // v1 is the vertex placed at op
      const Vec3 a = to_vec(get(vpm, it->v0)), c = to_vec(get(vpm, it->v2));
      if (!near_surface((a + q + c) / 3.0, profile, hint)) return {};
      star.push_back({a, q, c});
    }
    // Every input vertex the two ends stand for must stay near the faces around the new point: a tip flattened
    // one collapse at a time, each near the last, is caught here.
    if (star.empty()) return op;
    for (const auto v : {profile.v0(), profile.v1()})
      for (Index i = represented->head[v.idx()]; i != kInvalidIndex; i = represented->next[i]) {
        const Vec3& p = (*input)[i];
        if ((p - q).squaredNorm() <= tolerance * tolerance) continue;  // q is a corner of every face of the star
        if (std::none_of(star.begin(), star.end(),
                         [&](const auto& t) { return faithful_to(p, t[0], t[1], t[2], tolerance); }))
          return {};
      }
    return op;
  }
  // Within tolerance of the input: first of the input vertices the edge's ends stand for (a few of them: they lie
  // on the input, so one near enough settles it without a search, as it does for most collapses, whose edges
  // are far shorter than the tolerance), then by the closest point.
  template <class Profile>
  bool near_surface(const Vec3& x, const Profile& profile, Index hint) const {
    const double t2 = tolerance * tolerance;
    for (const auto v : {profile.v0(), profile.v1()}) {
      int looked = 0;
      for (Index i = represented->head[v.idx()]; i != kInvalidIndex && looked < 8; i = represented->next[i], ++looked)
        if (((*input)[i] - x).squaredNorm() <= t2) return true;
    }
    return (surface->closest(x, hint).point - x).squaredNorm() <= t2;
  }
};

// Merges the lists of the two ends of each collapsed edge into the survivor's.
struct MergeRepresented : CGAL::Surface_mesh_simplification::Edge_collapse_visitor_base<CGAL::Surface_mesh<Point>> {
  Represented* represented;
  explicit MergeRepresented(Represented* r) : represented(r) {}
  template <class Profile, class Vertex>
  void OnCollapsed(const Profile& profile, Vertex v) {
    represented->merge(static_cast<Index>(v.idx()), static_cast<Index>(profile.v0().idx()));
    represented->merge(static_cast<Index>(v.idx()), static_cast<Index>(profile.v1().idx()));
  }
};

// Topology-preserving edge collapse, shortest edge first at its midpoint, down to about `faces` faces: the
// survivors' edges come out of even length over the whole surface (a quadric cost keeps small triangles where
// the surface bends, which the levels would pass on to the finest one), except where StayNearFilter refuses.
// Edges between two input vertices marked in `keep` (if not empty) are not collapsed and their ends stay where
// they are; `kept` (when given) gets one flag per output vertex: it is a marked input vertex. `points` (when
// given) gets, per output vertex, the input vertices it stands for (Represented).
TriangleMesh decimate(const TriangleMesh& input, const Surface& surface, double tolerance, std::size_t faces,
                      const std::vector<std::uint8_t>& keep = {}, std::vector<std::uint8_t>* kept = nullptr,
                      std::vector<std::vector<Index>>* points = nullptr) {
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  namespace SMS = CGAL::Surface_mesh_simplification;
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vid;
  vid.reserve(input.num_vertices());
  for (const Vec3& p : input.positions) vid.push_back(sm.add_vertex(to_point(p)));
  for (const Triangle& t : input.triangles)
    if (sm.add_face(vid[t[0]], vid[t[1]], vid[t[2]]) == SurfaceMesh::null_face())
      throw MeshError("a face cannot join the surface (inconsistent orientation or non-manifold)");
  Represented represented(input.num_vertices());
  if (faces < input.num_faces()) {
    SMS::Count_stop_predicate<SurfaceMesh> stop(faces * 3 / 2);
    const SMS::Edge_length_cost<SurfaceMesh> cost;
    const SMS::Midpoint_placement<SurfaceMesh> midpoint;
    std::vector<Index> face_at(input.num_vertices(), kInvalidIndex);
    for (Index f = 0; f < input.num_faces(); ++f)
      for (Index v : input.triangles[f]) face_at[v] = f;
    const StayNearFilter<SMS::Bounded_normal_change_filter<>> filter{{}, &surface, tolerance, &input.positions,
                                                                     &face_at, &represented};
    MergeRepresented visitor(&represented);
    if (keep.empty()) {
      SMS::edge_collapse(
          sm, stop, CGAL::parameters::get_cost(cost).get_placement(midpoint).filter(filter).visitor(visitor));
    } else {
      auto constrained = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:kept", false).first;
      for (const auto e : sm.edges()) constrained[e] = keep[sm.vertex(e, 0).idx()] && keep[sm.vertex(e, 1).idx()];
      const SMS::Constrained_placement<SMS::Midpoint_placement<SurfaceMesh>, decltype(constrained)> placement(
          constrained, midpoint);
      SMS::edge_collapse(sm, stop,
                         CGAL::parameters::get_cost(cost)
                             .get_placement(placement)
                             .edge_is_constrained_map(constrained)
                             .filter(filter)
                             .visitor(visitor));
    }
  }
  // The lists go along with their vertices through the garbage collection, which renumbers them.
  auto lists = sm.add_property_map<SurfaceMesh::Vertex_index, std::vector<Index>>("v:points").first;
  if (points)
    for (const auto v : sm.vertices())
      for (Index i = represented.head[v.idx()]; i != kInvalidIndex; i = represented.next[i]) lists[v].push_back(i);
  sm.collect_garbage();
  if (points) {
    points->clear();
    for (const auto v : sm.vertices()) points->push_back(std::move(lists[v]));
  }
  if (kept) {
    // By position: a collapse can leave the other vertex of an edge at a kept vertex's point.
    std::set<std::array<double, 3>> kept_points;
    for (Index v = 0; v < keep.size(); ++v)
      if (keep[v]) kept_points.insert({input.positions[v].x(), input.positions[v].y(), input.positions[v].z()});
    kept->clear();
    for (const auto v : sm.vertices()) {
      const Point& p = sm.point(v);
      kept->push_back(kept_points.count({p.x(), p.y(), p.z()}) > 0);
    }
  }
  TriangleMesh out;
  out.positions.reserve(sm.number_of_vertices());
  for (const auto v : sm.vertices()) out.positions.push_back(to_vec(sm.point(v)));
  for (const auto f : sm.faces()) {
    Triangle t{};
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = static_cast<Index>(v.idx());
    out.triangles.push_back(t);
  }
  return out;
}

// A base face whose plane turns too far from the input's normal where its descendants at midpoints would lie
// (`look_ahead` levels down, at most `levels`) passes that on to them. Flipping or splitting one of its edges
// often removes it.
bool base_face_folds(int levels, int look_ahead, const std::vector<Vec3>& x, const Triangle& t,
                     const Surface& surface) {
  thread_local std::vector<Vec3> points;
  detail::descendant_centroids(x[t[0]], x[t[1]], x[t[2]], std::min(levels, look_ahead), points);
  Index hint = kInvalidIndex;
  for (const Vec3& p : points) {
    const Surface::Hit hit = surface.closest(p, hint);
    if (folds(x, t, surface.normal_at(hit), 0, kMinCos)) return true;
    hint = hit.face;
  }
  return false;
}

// A base mesh under edits that keep it manifold: its directed edges, for the face across an edge.
class BaseEdit {
 public:
  explicit BaseEdit(TriangleMesh& base) : base_(base) {
    for (Index f = 0; f < base_.num_faces(); ++f) insert(f);
  }
  // The face on the other side of a -> b (the one with b -> a), or kInvalidIndex on a boundary.
  Index across(Index a, Index b) const {
    const auto it = half_.find(key(b, a));
    return it == half_.end() ? kInvalidIndex : it->second;
  }
  bool has_edge(Index a, Index b) const { return half_.count(key(a, b)) || half_.count(key(b, a)); }
  static Index third(const Triangle& u, Index a, Index b) {
    for (Index v : u)
      if (v != a && v != b) return v;
    return u[0];
  }
  // Replaces faces f and g, which share an edge, by f_new and g_new (the other diagonal of their quadrilateral).
  void flip(Index f, Index g, const Triangle& f_new, const Triangle& g_new) {
    erase(f);  // both before inserting: the two faces swap the directed edges a -> d and b -> c
    erase(g);
    base_.triangles[f] = f_new;
    base_.triangles[g] = g_new;
    insert(f);
    insert(g);
  }
  // The faces that split() makes of edge k of face f = (a, b, c) and of its other face g = (b, a, d), if any, at
  // new vertex m: (a, m, c), (m, b, c), then (b, m, d), (m, a, d); two or four of them.
  struct Split {
    std::array<Triangle, 4> faces;
    int count = 2;
  };
  Split split_faces(Index f, int k, Index g, Index m) const {
    const Triangle& t = base_.triangles[f];
    const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
    Split s;
    s.faces[0] = {a, m, c};
    s.faces[1] = {m, b, c};
    if (g != kInvalidIndex) {
      const Index d = third(base_.triangles[g], a, b);
      s.faces[2] = {b, m, d};
      s.faces[3] = {m, a, d};
      s.count = 4;
    }
    return s;
  }
  // Splits edge k of face f and its other face g, if any, at new vertex m (the last one), as split_faces() says.
  void split(Index f, int k, Index g) {
    const Split s = split_faces(f, k, g, base_.num_vertices() - 1);
    if (g != kInvalidIndex) {
      replace(g, s.faces[2]);
      add(s.faces[3]);
    }
    replace(f, s.faces[0]);
    add(s.faces[1]);
  }

 private:
  static std::uint64_t key(Index a, Index b) { return (std::uint64_t{a} << 32) | b; }
  void insert(Index f) {
    const Triangle& t = base_.triangles[f];
    for (int k = 0; k < 3; ++k) half_[key(t[k], t[(k + 1) % 3])] = f;
  }
  void erase(Index f) {
    const Triangle& t = base_.triangles[f];
    for (int k = 0; k < 3; ++k) half_.erase(key(t[k], t[(k + 1) % 3]));
  }
  void replace(Index f, const Triangle& t) {
    erase(f);
    base_.triangles[f] = t;
    insert(f);
  }
  void add(const Triangle& t) {
    base_.triangles.push_back(t);
    insert(base_.num_faces() - 1);
  }
  TriangleMesh& base_;
  std::unordered_map<std::uint64_t, Index> half_;  // directed edge a -> b to its face
};

// The longest edge of t, as its index k (from t[k] to t[k + 1]).
int longest_edge(const std::vector<Vec3>& x, const Triangle& t) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if ((x[t[(i + 1) % 3]] - x[t[i]]).squaredNorm() > (x[t[(k + 1) % 3]] - x[t[k]]).squaredNorm()) k = i;
  return k;
}

// The surface point nearest the midpoint of edge k of f, among the input faces facing the way f and g do; on
// a boundary edge (no g), the input's boundary point nearest it.
Vec3 split_point(const TriangleMesh& base, const Surface& surface, Index f, int k, Index g) {
  const Triangle& t = base.triangles[f];
  const Vec3 mid = (base.positions[t[k]] + base.positions[t[(k + 1) % 3]]) / 2.0;
  if (g == kInvalidIndex)
    if (const std::optional<Vec3> rim = surface.closest_on_boundary(mid)) return *rim;
  Vec3 facing = raw_normal(base.positions, t);
  if (g != kInvalidIndex) facing += raw_normal(base.positions, base.triangles[g]);
  return surface.closest_facing(mid, facing).point;
}

// Repairs folding base faces: flips one of their edges where both new faces pass (a flip keeps the genus and the
// manifold; the new edge must not exist yet), else splits their longest edge at the surface point nearest its
// midpoint, which refines the base where a thin part needs it. A few linear passes; splits add at most an eighth
// of the faces.
void repair_folding_base_faces(TriangleMesh& base, const Surface& surface, int levels) {
  BaseEdit edit(base);
  auto bad = [&](const Triangle& t) { return base_face_folds(levels, kLookAhead, base.positions, t, surface); };
  std::size_t splits_left = base.num_faces() / 8;
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (Index f = 0; f < base.num_faces(); ++f) {
      if (!bad(base.triangles[f])) continue;
      bool flipped = false;
      for (int k = 0; k < 3 && !flipped; ++k) {
        const Triangle t = base.triangles[f];
        const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
        const Index g = edit.across(a, b);
        if (g == kInvalidIndex) continue;  // a boundary edge
        const Index d = BaseEdit::third(base.triangles[g], a, b);
        if (d == c || edit.has_edge(c, d)) continue;  // the new edge exists already
        const Triangle f_new{a, d, c}, g_new{d, b, c};
        if (bad(f_new) || bad(g_new)) continue;
        edit.flip(f, g, f_new, g_new);
        flipped = changed = true;
      }
      if (flipped || splits_left == 0) continue;
      // Split the longest edge (a, b) of f = (a, b, c) and of its other face g = (b, a, d), if any.
      const Triangle t = base.triangles[f];
      const int k = longest_edge(base.positions, t);
      const Index a = t[k], b = t[(k + 1) % 3];
      const Index g = edit.across(a, b);
      const BaseEdit::Split after = edit.split_faces(f, k, g, base.num_vertices());
      // Kept only if fewer of the faces fold than before: at the surface point nearest the midpoint, or else at
      // the midpoint (the nearest surface point can lie across a thin part).
      const int before = 1 + (g != kInvalidIndex && bad(base.triangles[g]));
      auto folding_after = [&] {
        return static_cast<int>(std::count_if(after.faces.begin(), after.faces.begin() + after.count, bad));
      };
      base.positions.push_back(split_point(base, surface, f, k, g));
      if (folding_after() >= before) {
        base.positions.back() = (base.positions[a] + base.positions[b]) / 2.0;
        if (folding_after() >= before) {
          base.positions.pop_back();
          continue;
        }
      }
      edit.split(f, k, g);
      --splits_left;
      changed = true;
    }
    if (!changed) break;
  }
}

// The input vertices each base vertex stands for (from the decimation), and the tolerance they were kept
// within: a flip or a move must leave each of them that was within tolerance of the faces it changes within
// tolerance of the faces that replace them.
struct Faithful {
  const std::vector<std::vector<Index>>* points = nullptr;
  const std::vector<Vec3>* input = nullptr;
  double tolerance = 0;
  bool empty() const { return points == nullptr; }
  bool within(Index i, const std::vector<Vec3>& x, const std::vector<Triangle>& faces) const {
    return std::any_of(faces.begin(), faces.end(), [&](const Triangle& t) {
      return faithful_to((*input)[i], x[t[0]], x[t[1]], x[t[2]], tolerance);
    });
  }
  // The points of `vertices` near `before` are near `after` (faces at positions x).
  bool keeps(std::initializer_list<Index> vertices, const std::vector<Triangle>& before,
             const std::vector<Triangle>& after, const std::vector<Vec3>& x) const {
    if (empty()) return true;
    for (Index v : vertices) {
      if (v >= points->size()) continue;  // a vertex the repair added
      for (Index i : (*points)[v])
        if (within(i, x, before) && !within(i, x, after)) return false;
    }
    return true;
  }
  // The points of `vertices` near `faces` (at positions x), into `out`.
  void near(const std::vector<Index>& vertices, const std::vector<Triangle>& faces, const std::vector<Vec3>& x,
            std::vector<Index>& out) const {
    out.clear();
    if (empty()) return;
    for (Index v : vertices)
      if (v < points->size())
        for (Index i : (*points)[v])
          if (within(i, x, faces)) out.push_back(i);
  }
  // Every one of `input_vertices` is near `faces` (at positions x).
  bool all_near(const std::vector<Index>& input_vertices, const std::vector<Triangle>& faces,
                const std::vector<Vec3>& x) const {
    return std::all_of(input_vertices.begin(), input_vertices.end(),
                       [&](Index i) { return within(i, x, faces); });
  }
};

// Isotropic relaxation of the base (Botsch & Kobbelt's loop without its splits and collapses: the decimation set
// the size), a few rounds of: flips that bring the valences nearer 6 (4 on a boundary) where the two faces are
// nearly coplanar (so that a crease stays an edge), then each interior vertex to its neighbours' centroid within
// its tangent plane, back onto the input. A move or a flip that makes a face fold (base_face_folds(), or turn
// from its own normal before) or takes the faces away from input vertices they were faithful to (Faithful) is
// not made. Vertices flagged in `fixed` stay where they are.
void relax_base(TriangleMesh& base, const Surface& surface, int levels, const std::vector<std::uint8_t>& fixed,
                const Faithful& faithful) {
  constexpr int kRounds = 6;
  constexpr double kCoplanar = 0.866;  // flips only between faces within 30 degrees of each other
  auto bad = [&](const Triangle& t) { return base_face_folds(levels, kLookAhead, base.positions, t, surface); };
  std::vector<Vec3>& x = base.positions;
  for (int round = 0; round < kRounds; ++round) {
    const MeshTopology topo = build_topology(base);
    std::vector<int> valence(x.size(), 0);
    std::vector<std::uint8_t> rim(x.size(), 0);
    for (Index e = 0; e < topo.num_edges(); ++e) {
      ++valence[topo.edges[e][0]], ++valence[topo.edges[e][1]];
      if (topo.is_boundary_edge(e)) rim[topo.edges[e][0]] = rim[topo.edges[e][1]] = 1;
    }
    {
      BaseEdit edit(base);
      auto deviation = [&](Index v, int change) { return std::abs(valence[v] + change - (rim[v] ? 4 : 6)); };
      for (Index f = 0; f < base.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
          const Triangle t = base.triangles[f];
          const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
          const Index g = edit.across(a, b);
          if (g == kInvalidIndex) continue;
          const Index d = BaseEdit::third(base.triangles[g], a, b);
          if (d == c || edit.has_edge(c, d) || valence[a] <= 3 || valence[b] <= 3) continue;
          const int before = deviation(a, 0) + deviation(b, 0) + deviation(c, 0) + deviation(d, 0);
          const int after = deviation(a, -1) + deviation(b, -1) + deviation(c, 1) + deviation(d, 1);
          if (after >= before) continue;
          const Vec3 nf = raw_normal(x, t).normalized(), ng = raw_normal(x, base.triangles[g]).normalized();
          if (nf.dot(ng) < kCoplanar) continue;
          const Triangle f_new{a, d, c}, g_new{d, b, c};
          const Vec3 n = nf + ng;
          if (folds(x, f_new, n, 0, 0.5) || folds(x, g_new, n, 0, 0.5) || bad(f_new) || bad(g_new)) continue;
          if (!faithful.keeps({a, b, c, d}, {t, base.triangles[g]}, {f_new, g_new}, x)) continue;
          edit.flip(f, g, f_new, g_new);
          --valence[a], --valence[b], ++valence[c], ++valence[d];
        }
      }
    }
    const MeshTopology flipped = build_topology(base);
    std::vector<Vec3> own;  // the normals of a vertex's faces before it moves
    std::vector<Triangle> around;
    std::vector<Index> ring, near_before;
    for (Index v = 0; v < x.size(); ++v) {
      const auto faces = flipped.faces_of(v);
      if (rim[v] || (!fixed.empty() && fixed[v]) || faces.empty()) continue;
      Vec3 centroid = Vec3::Zero(), normal = Vec3::Zero();
      const auto star = flipped.edges_of(v);
      for (Index e : star) centroid += x[flipped.other_vertex(e, v)];
      centroid /= static_cast<double>(star.size());
      own.clear();
      around.clear();
      for (Index f : faces) {
        own.push_back(raw_normal(x, base.triangles[f]));
        around.push_back(base.triangles[f]);
        normal += own.back();
      }
      if (!(normal.squaredNorm() > 0)) continue;
      normal.normalize();
      const Vec3 before = x[v];
      const Vec3 step = centroid - before;
      const Vec3 target = before + step - step.dot(normal) * normal;
      ring.assign(1, v);
      for (Index e : star) ring.push_back(flipped.other_vertex(e, v));
      faithful.near(ring, around, x, near_before);
      x[v] = surface.closest_facing(target, normal).point;
      bool ok = faithful.all_near(near_before, around, x);
      for (std::size_t i = 0; i < around.size() && ok; ++i)
        ok = !folds(x, around[i], own[i], 0, 0.5) && !bad(around[i]);
      if (!ok) x[v] = before;
    }
  }
}

}  // namespace

namespace {

// A base mesh and, per face, whether it is kept at the input's resolution (see refine_level()).
struct Base {
  TriangleMesh mesh;
  std::vector<std::uint8_t> kept_faces;  // empty when no input vertex is kept
};

// The base mesh of about `base_faces` faces, its vertices on the input, its folding faces repaired. The input's
// edges between two vertices marked in `keep` stay in it; its faces whose corners are all such vertices and which
// do not fold down to the finest level (input faces do not) are flagged.
Base make_base(const TriangleMesh& input, const Surface& surface, double tolerance, double decimation_tolerance,
               std::size_t base_faces, int levels, const std::vector<std::uint8_t>& keep = {}) {
  std::vector<std::uint8_t> kept;
  std::vector<std::vector<Index>> points;
  Base result{decimate(input, surface, decimation_tolerance, base_faces, keep, &kept, &points), {}};
  TriangleMesh& base = result.mesh;
  // Base vertices onto the input (kept ones are on it), unless that folds one of their faces.
  {
    std::vector<Vec3>& x = base.positions;
    const std::vector<Vec3> before = x;
    std::vector<Vec3> reference(base.num_faces());
    for (Index f = 0; f < base.num_faces(); ++f) reference[f] = raw_normal(before, base.triangles[f]);
    const std::vector<Vec3> facing = vertex_normals(base);
    // Boundary vertices onto the input's boundary, so that its holes and rims keep their shape.
    const MeshTopology topo = build_topology(base);
    std::vector<std::uint8_t> on_boundary(x.size(), 0);
    for (Index e = 0; e < topo.num_edges(); ++e)
      if (topo.is_boundary_edge(e)) on_boundary[topo.edges[e][0]] = on_boundary[topo.edges[e][1]] = 1;
    for (Index v = 0; v < x.size(); ++v) {
      if (kept[v]) continue;
      const std::optional<Vec3> rim = on_boundary[v] ? surface.closest_on_boundary(x[v]) : std::nullopt;
      x[v] = rim ? *rim : surface.closest_facing(x[v], facing[v]).point;
    }
    for (int pass = 0; pass < 4; ++pass) {
      bool changed = false;
      for (Index f = 0; f < base.num_faces(); ++f)
        if (folds(x, base.triangles[f], reference[f], 0.0))
          for (Index v : base.triangles[f])
            if (x[v] != before[v]) x[v] = before[v], changed = true;
      if (!changed) break;
    }
  }
  relax_base(base, surface, levels, kept, {&points, &input.positions, tolerance});
  repair_folding_base_faces(base, surface, levels);
  if (!keep.empty()) {
    kept.resize(base.num_vertices(), 0);  // the repair's new vertices are not input vertices
    result.kept_faces.assign(base.num_faces(), 0);
    for (Index f = 0; f < base.num_faces(); ++f) {
      const Triangle& t = base.triangles[f];
      result.kept_faces[f] = kept[t[0]] && kept[t[1]] && kept[t[2]] &&
                             !base_face_folds(levels, levels, base.positions, t, surface);
    }
  }
  return result;
}

// The levels over `base`, and their quality (with the flipped faces listed in `flipped`, when given).
RemeshResult refine_base(const TriangleMesh& input, const Surface& surface, Base base, const RemeshOptions& options,
                         std::vector<Index>* flipped) {
  auto progress = [&](double f) {
    if (options.progress) options.progress(std::clamp(f, 0.0, 1.0));
  };
  RemeshResult r;
  r.base = std::move(base.mesh);
  TriangleMesh current = r.base;
  for (int level = 0; level < options.levels; ++level) {
    detail::refine_level(current, surface, level, options, base.kept_faces, r);
    progress(0.3 + 0.6 * (level + 1) / options.levels);
  }
  r.mesh = std::move(current);
  if (options.measure_quality) r.quality = detail::remesh_quality(input, r.mesh, flipped);
  progress(1);
  return r;
}

// RemeshResult::tangential_percent of the level-ordered `positions` over hierarchy `h`: the analysis with
// `predict` (no update), each coefficient against its edge's normal at its level.
double tangential_share(const SubdivisionHierarchy& h, std::span<const Vec3> positions, Prediction predict) {
  const int levels = h.depth();
  const LiftingTransform transform(h, {.predict = predict});
  const WaveletDecomposition d = transform.analyze(positions);
  double tangential = 0, total = 0;
  for (int j = 0; j < levels; ++j) {
    const HierarchyLevel& level = h.levels[j];
    const std::vector<Vec3>& x = d.approximations[j];
    std::vector<Vec3> edge_normal(level.edges.size(), Vec3::Zero());
    for (Index f = 0; f < level.triangles.size(); ++f)
      for (Index e : level.face_edges[f]) edge_normal[e] += raw_normal(x, level.triangles[f]).normalized();
    for (Index e = 0; e < level.edges.size(); ++e) {
      const Vec3& c = d.coefficients[j][e];
      Vec3 n = edge_normal[e];
      const double length = c.norm();
      total += length;
      if (n.squaredNorm() > 0) {
        n.normalize();
        tangential += (c - c.dot(n) * n).norm();
      } else {
        tangential += length;
      }
    }
  }
  // Details that are all zero up to rounding (a base that is the input itself, split at its edges' midpoints on
  // it) have no direction to speak of.
  double edges = 0;
  for (const auto& [a, b] : h.levels[0].edges) edges += (positions[a] - positions[b]).norm();
  const double level_edges = edges * static_cast<double>(std::size_t{1} << levels);  // about their total length
  return total > 1e-9 * level_edges ? 100 * tangential / total : 0.0;
}

// The most base faces whose output fits options.max_faces.
std::size_t largest_base(const RemeshOptions& options) { return options.max_faces >> (2 * options.levels); }

// The largest base size to ask for that keeps the output within options.max_faces, with room for the base
// repair's splits (at most a quarter more faces).
std::size_t fitting_base(const RemeshOptions& options) {
  return std::max<std::size_t>(1, largest_base(options) * 4 / 5);
}

// One remeshing over a base mesh of about `base_faces` faces (the input kept where `keep` says), at
// options.levels; with `target` (output faces wanted, 0: none), fewer levels where the base came out larger
// than asked, so that the output stays within twice the target (and within options.max_faces), down to one.
// A base that would make more than options.max_faces output faces is refused (InvalidArgument), or, with
// `too_large_ok`, gives an empty result.
RemeshResult remesh_once(const TriangleMesh& input, const Surface& surface, std::size_t base_faces,
                         RemeshOptions options, std::vector<Index>* flipped,
                         const std::vector<std::uint8_t>& keep = {}, bool too_large_ok = false,
                         std::size_t target = 0) {
  if (options.progress) options.progress(0);
  // The decimation stays within half the Hausdorff target of the input (a quarter of 1% without a target).
  // A base size the caller gave is met whatever the distance (the quality report tells it); the relaxation
  // keeps within the tolerance all the same.
  const double percent = options.max_hausdorff_percent > 0 ? options.max_hausdorff_percent : 0.5;
  const double tolerance = 0.5 * percent / 100 * surface.diagonal();
  constexpr double kAnyDistance = std::numeric_limits<double>::infinity();
  Base base = make_base(input, surface, tolerance, options.base_faces > 0 ? kAnyDistance : tolerance, base_faces,
                        options.levels, keep);
  if (target > 0) {
    const int asked = options.levels;
    while (options.levels > 1 && ((std::size_t{base.mesh.num_faces()} << (2 * options.levels)) > 2 * target ||
                                  base.mesh.num_faces() > largest_base(options)))
      --options.levels;
    // The decimation stopped short of the size asked for (it keeps thin parts and tips): with fewer levels, a
    // base of the size they need, so that the output is not left at a fraction of the target.
    const std::size_t wanted = target >> (2 * options.levels);
    if (options.levels < asked && wanted > base.mesh.num_faces() + base.mesh.num_faces() / 4)
      base = make_base(input, surface, tolerance, tolerance, wanted, options.levels, keep);
    // A base coarser than asked (an input smaller than the base wanted: no decimation refines): more levels.
    auto output_at = [&](int levels) { return std::size_t{base.mesh.num_faces()} << (2 * levels); };
    while (options.levels < 8 && output_at(options.levels + 1) <= std::min(2 * target, options.max_faces))
      ++options.levels;
  }
  // A base the distance tolerance keeps too fine for max_faces: without the tolerance.
  if (base.mesh.num_faces() > largest_base(options) && options.base_faces == 0)
    base = make_base(input, surface, tolerance, kAnyDistance, std::min(base_faces, fitting_base(options)),
                     options.levels, keep);
  if (base.mesh.num_faces() > largest_base(options)) {
    if (too_large_ok) return {};
    throw InvalidArgument(fmt::format(
        "the base mesh came out with {} faces (the decimation keeps every component, and the repair of folding "
        "faces may split some), which at {} levels would give {} faces, more than the limit of {} (max_faces): "
        "ask for fewer levels or a higher limit",
        base.mesh.num_faces(), options.levels, std::size_t{base.mesh.num_faces()} << (2 * options.levels),
        options.max_faces));
  }
  if (options.progress) options.progress(0.3);
  RemeshResult r = refine_base(input, surface, std::move(base), options, flipped);
  r.levels = options.levels;
  r.tangential_percent = tangential_share(hierarchy_from_base(r.base.triangles, r.base.num_vertices(), r.levels),
                                          r.mesh.positions, options.predict);
  return r;
}

// Input vertices within radius[i] of points[i], for any i, and the corners of the input face nearest each point:
// a walk over the input's faces from that one, through the faces that have a vertex within the radius.
std::vector<std::uint8_t> vertices_near(const TriangleMesh& input, const Surface& surface,
                                        const std::vector<Vec3>& points, const std::vector<double>& radius) {
  const MeshTopology topo = build_topology(input.triangles, input.num_vertices());
  std::vector<std::uint8_t> near(input.num_vertices(), 0);
  std::vector<Index> seen(input.num_faces(), kInvalidIndex), stack;
  for (Index i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const double r2 = radius[i] * radius[i];
    const Index start = surface.closest(p).face;
    seen[start] = i;
    stack.assign(1, start);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      bool inside = f == start;  // the face nearest the point counts whole, however small the radius
      for (Index v : input.triangles[f])
        if (f == start || (input.positions[v] - p).squaredNorm() <= r2) near[v] = 1, inside = true;
      if (!inside) continue;
      for (int k = 0; k < 3; ++k)
        if (const Index g = topo.neighbor_face(f, k); g != kInvalidIndex && seen[g] != i) {
          seen[g] = i;
          stack.push_back(g);
        }
    }
  }
  return near;
}

// While faces are flipped: the input is kept (not decimated) around the base faces they descend from, within
// each one's circumradius of its centroid and of its corners, and the remeshing starts again, the kept faces on
// top of the base size. An input face passes the fold test at any depth (its descendants' centroids at midpoints
// lie on it), and the descendants of kept base faces are checked down to the finest level (refine_level()), so
// none of them is left folding; what can still fold lies around the kept regions, which grow from round to
// round. A round that keeps no new vertex is the last; the result with the fewest flipped faces is kept.
void unfold(const TriangleMesh& input, const Surface& surface, std::size_t base_faces, const RemeshOptions& options,
            RemeshResult& r, std::vector<Index> last) {
  std::vector<std::uint8_t> keep(input.num_vertices(), 0);
  RemeshResult latest_result;
  const RemeshResult* latest = &r;
  std::size_t best = last.size();
  const double first_max = r.quality.max_percent;
  for (int round = 0; round < options.unfold_rounds && !last.empty(); ++round) {
    std::vector<Index> parents;  // canonical numbering: face f descends from base face f >> 2 levels
    for (Index f : last) parents.push_back(f >> (2 * options.levels));
    parents.erase(std::unique(parents.begin(), parents.end()), parents.end());
    std::vector<Vec3> centres;
    std::vector<double> radii;
    for (Index b : parents) {
      const Triangle& t = latest->base.triangles[b];
      const auto& x = latest->base.positions;
      const Vec3 c = (x[t[0]] + x[t[1]] + x[t[2]]) / 3.0;
      centres.push_back(c);
      radii.push_back(std::max({(x[t[0]] - c).norm(), (x[t[1]] - c).norm(), (x[t[2]] - c).norm()}));
    }
    // And around each of its corners, as far: a base face over a thin part can have its centroid nearest to the
    // part's other side, where the kept input never reaches the face; its corners were moved onto the input.
    for (std::size_t i = 0, n = parents.size(); i < n; ++i) {
      const double radius = radii[i];
      for (Index v : latest->base.triangles[parents[i]]) {
        centres.push_back(latest->base.positions[v]);
        radii.push_back(radius);
      }
    }
    // Where the input is kept there already (what folds is then around it), twice and four times as far.
    bool grew = false;
    for (int scale = 1; scale <= 4 && !grew; scale *= 2) {
      const std::vector<std::uint8_t> near = vertices_near(input, surface, centres, radii);
      for (Index v = 0; v < keep.size(); ++v)
        if (near[v] && !keep[v]) keep[v] = 1, grew = true;
      for (double& radius : radii) radius *= 2;
    }
    // The kept input faces come on top of the base size, so that the rest is not decimated further; where the
    // output would not fit options.max_faces, the rest is decimated a little further, up to half the base.
    std::size_t kept_faces = 0;
    for (const Triangle& t : input.triangles) kept_faces += keep[t[0]] && keep[t[1]] && keep[t[2]];
    if (!grew) break;
    std::size_t target = base_faces + kept_faces;
    if (target > fitting_base(options)) {
      target = fitting_base(options);
      if (2 * kept_faces > target) break;
    }
    if (options.restarted)
      options.restarted(fmt::format("{} {} flipped: again with the input kept around {} (round {})", last.size(),
                                    last.size() == 1 ? "face is" : "faces are", last.size() == 1 ? "it" : "them",
                                    round + 1));
    std::vector<Index> next_flipped;
    latest_result = remesh_once(input, surface, target, options, &next_flipped, keep, true);
    if (latest_result.mesh.num_faces() == 0) break;  // the kept faces did not decimate to fit max_faces
    latest = &latest_result;
    last = std::move(next_flipped);
    // Fewer flipped faces, and within the distance target or at most a quarter farther than before.
    const double allowed = std::max(options.max_hausdorff_percent, 1.25 * first_max);
    if (last.size() < best && latest_result.quality.max_percent <= allowed) {
      best = last.size();
      latest_result.attempts = r.attempts;
      latest_result.unfolded = round + 1;
      r = std::move(latest_result);
      latest = &r;
    }
  }
}

// The distances, cross products and quadrics of the remeshing overflow for coordinates far beyond 2^200 (a
// cube of side 1e200 crashed: its NaN points had no closest face) and underflow far below 2^-200.
void require_remeshable_size(const TriangleMesh& input) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Triangle& t : input.triangles)
    for (Index v : t) lo = lo.cwiseMin(input.positions[v]), hi = hi.cwiseMax(input.positions[v]);
  const double diagonal = (hi - lo).stableNorm(), lowest = std::ldexp(1.0, -200), highest = std::ldexp(1.0, 200);
  if (!(diagonal >= lowest && diagonal <= highest))
    throw MeshError(
        fmt::format("bounding-box diagonal {:.3g}: remeshing needs it between {:.2g} and {:.2g} "
                    "(scale the mesh)",
                    diagonal, lowest, highest));
}

// RemeshQuality::edge_length_ratio.
double edge_length_ratio(const TriangleMesh& mesh) {
  const EdgeNumbering numbering = number_edges(mesh.triangles, mesh.num_vertices());
  std::vector<double> sum(mesh.num_vertices(), 0);
  std::vector<int> count(mesh.num_vertices(), 0);
  for (const auto& [a, b] : numbering.edges) {
    const double l = (mesh.positions[a] - mesh.positions[b]).norm();
    sum[a] += l, sum[b] += l, ++count[a], ++count[b];
  }
  std::vector<double> local;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (count[v] > 0) local.push_back(sum[v] / count[v]);
  if (local.empty()) return 0;
  const std::size_t n = local.size(), low = n / 20, high = std::min(n - 1, n - 1 - n / 20);
  std::nth_element(local.begin(), local.begin() + static_cast<std::ptrdiff_t>(low), local.end());
  const double p5 = local[low];
  std::nth_element(local.begin(), local.begin() + static_cast<std::ptrdiff_t>(high), local.end());
  return p5 > 0 ? local[high] / p5 : std::numeric_limits<double>::infinity();
}

// The faces of a manifold mesh turned so that every interior edge is traversed both ways (each component keeps
// the orientation of its first face), as CGAL's Surface_mesh needs: false for a mesh no orientation fits (a
// Moebius strip), which is then left as it is.
bool orient_consistently(TriangleMesh& mesh) {
  const MeshTopology topo = build_topology(mesh.triangles, mesh.num_vertices());
  auto forward = [&](Index f, Index e) {  // f traverses edge e from its first end to its second (as turned now)
    const Triangle& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
      if (t[k] == topo.edges[e][0] && t[(k + 1) % 3] == topo.edges[e][1]) return true;
    return false;
  };
  std::vector<std::uint8_t> seen(mesh.num_faces(), 0);
  std::vector<Index> stack;
  for (Index start = 0; start < mesh.num_faces(); ++start) {
    if (seen[start]) continue;
    seen[start] = 1;
    stack.assign(1, start);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (Index e : topo.face_edges[f]) {
        const Index g = topo.edge_faces[e][0] == f ? topo.edge_faces[e][1] : topo.edge_faces[e][0];
        if (g == kInvalidIndex || g == f) continue;
        const bool consistent = forward(f, e) != forward(g, e);
        if (seen[g]) {
          if (!consistent) return false;
          continue;
        }
        if (!consistent) std::swap(mesh.triangles[g][1], mesh.triangles[g][2]);
        seen[g] = 1;
        stack.push_back(g);
      }
    }
  }
  return true;
}

void require_no_far_outliers(const TriangleMesh& input) {
  const std::vector<Index> far = far_outliers(input);
  if (far.empty()) return;
  const Vec3& p = input.positions[far[0]];
  throw MeshError(fmt::format("vertex {} at ({:.3g}, {:.3g}, {:.3g}) lies more than 100 times the size of the rest "
                              "of the mesh away from it{}: an outlier (drop it with --drop-outliers, or fix the file)",
                              far[0], p.x(), p.y(), p.z(),
                              far.size() > 1 ? fmt::format(", with {} more", far.size() - 1) : ""));
}

}  // namespace

void check_remesh_input(const TriangleMesh& input) {
  if (input.num_faces() == 0) throw MeshError("no faces to remesh");
  require_manifold(input, "the mesh to remesh");
  require_no_far_outliers(input);
  require_remeshable_size(input);
  // A mesh whose every edge pairs two opposite half-edges is oriented; any other is turned where it can be.
  if (!detail::clearly_manifold(input)) {
    TriangleMesh copy = input;
    if (!orient_consistently(copy)) throw MeshError("not orientable: no orientation of the faces agrees along every edge");
  }
}

double tangential_percent(const TriangleMesh& mesh, Prediction predict) {
  const SubdivisionHierarchy h = recover_hierarchy(mesh);
  if (h.depth() == 0) return 0;
  std::vector<Vec3> ordered(h.vertex_order.size());
  for (Index v = 0; v < ordered.size(); ++v) ordered[v] = mesh.positions[h.vertex_order[v]];
  return tangential_share(h, ordered, predict);
}

std::vector<Index> far_outliers(const TriangleMesh& mesh) {
  std::vector<std::uint8_t> used(mesh.num_vertices(), 0);
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) used[v] = 1;
  std::vector<Index> vertices;
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (used[v]) vertices.push_back(v);
  if (vertices.empty()) return {};
  // The box of the bulk: the 1st to the 99th percentile of each coordinate (all of them below 100 vertices).
  Vec3 lo, hi;
  std::vector<double> c(vertices.size());
  const std::size_t n = c.size(), low = (n - 1) / 100, high = n - 1 - low;
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < n; ++i) c[i] = mesh.positions[vertices[i]][k];
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(low), c.end());
    lo[k] = c[low];
    std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(high), c.end());
    hi[k] = c[high];
  }
  const double reach = 100 * (hi - lo).stableNorm();
  std::vector<Index> far;
  if (!(reach > 0) || !std::isfinite(reach)) return far;
  for (Index v : vertices) {
    const Vec3& p = mesh.positions[v];
    const Vec3 outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    if (!(outside.stableNorm() <= reach)) far.push_back(v);
  }
  return far;
}

TriangleMesh without_vertices(const TriangleMesh& mesh, const std::vector<Index>& vertices) {
  std::vector<std::uint8_t> drop(mesh.num_vertices(), 0);
  for (Index v : vertices) drop.at(v) = 1;
  std::vector<Index> renumber(mesh.num_vertices(), kInvalidIndex);
  TriangleMesh out;
  for (const Triangle& t : mesh.triangles) {
    if (drop[t[0]] || drop[t[1]] || drop[t[2]]) continue;
    Triangle u{};
    for (int k = 0; k < 3; ++k) {
      if (renumber[t[k]] == kInvalidIndex) {
        renumber[t[k]] = static_cast<Index>(out.positions.size());
        out.positions.push_back(mesh.positions[t[k]]);
      }
      u[k] = renumber[t[k]];
    }
    out.triangles.push_back(u);
  }
  return out;
}

std::vector<std::string> RemeshResult::missed_targets(const RemeshTargets& targets) const {
  std::vector<std::string> missed;
  const bool measured = quality.diagonal > 0;
  if (measured && quality.max_percent > targets.max_percent)
    missed.push_back(fmt::format("Hausdorff distance {:.3g}% of the diagonal, above {:g}%", quality.max_percent,
                                 targets.max_percent));
  if (measured && quality.rms_percent > targets.rms_percent)
    missed.push_back(fmt::format("RMS distance {:.3g}% of the diagonal, above {:g}%", quality.rms_percent,
                                 targets.rms_percent));
  if (measured && quality.flipped_faces > 0)
    missed.push_back(fmt::format("{} flipped face{}", quality.flipped_faces, quality.flipped_faces == 1 ? "" : "s"));
  if (measured && quality.degenerate_faces > 0)
    missed.push_back(fmt::format("{} degenerate face{}", quality.degenerate_faces,
                                 quality.degenerate_faces == 1 ? "" : "s"));
  if (quality.edge_length_ratio > targets.edge_length_ratio)
    missed.push_back(fmt::format("edge lengths vary {:.3g}x (95th over 5th percentile), above {:g}x",
                                 quality.edge_length_ratio, targets.edge_length_ratio));
  if (targets.faces > 0 && (2 * std::size_t{mesh.num_faces()} < targets.faces || mesh.num_faces() > 2 * targets.faces))
    missed.push_back(fmt::format("{} faces, {:.2g}x the {} asked for, outside 0.5x to 2x", mesh.num_faces(),
                                 static_cast<double>(mesh.num_faces()) / static_cast<double>(targets.faces),
                                 targets.faces));
  if (tangential_percent > targets.tangential_percent)
    missed.push_back(fmt::format("details {:.3g}% tangential, above {:g}%", tangential_percent,
                                 targets.tangential_percent));
  return missed;
}

RemeshResult remesh(const TriangleMesh& input_mesh, const RemeshOptions& options) {
  if (options.levels < 0 || options.levels > 8)
    throw InvalidArgument(fmt::format("remeshing levels must be 1 to 8 (or 0: automatic), not {}", options.levels));
  if (options.max_attempts < 1) throw InvalidArgument("remeshing needs at least one attempt");
  if (options.unfold_rounds < 0)
    throw InvalidArgument(fmt::format("unfolding rounds must be 0 or more, not {}", options.unfold_rounds));
  if (options.max_faces < 1 || options.max_faces > kMaxRemeshFaces)
    throw InvalidArgument(fmt::format("the remeshing's face limit must be 1 to {}, not {}", kMaxRemeshFaces,
                                      options.max_faces));
  if (options.faces > options.max_faces)
    throw InvalidArgument(fmt::format("{} faces asked for, more than the limit of {} (max_faces)", options.faces,
                                      options.max_faces));
  if (options.levels > 0 && options.base_faces > largest_base(options))
    throw InvalidArgument(fmt::format("a base mesh of {} faces at {} levels would give more than the limit of {} "
                                      "faces (max_faces): ask for fewer base faces or levels, or a higher limit",
                                      options.base_faces, options.levels, options.max_faces));
  if (input_mesh.num_faces() == 0) throw MeshError("no faces to remesh");
  if (options.check_manifold) {
    require_manifold(input_mesh, "the mesh to remesh");
    require_no_far_outliers(input_mesh);
  }
  require_remeshable_size(input_mesh);
  // Faces listed in any orientation (a shuffled file) are turned to agree; the output follows them.
  std::optional<TriangleMesh> oriented;
  if (!detail::clearly_manifold(input_mesh)) {  // oriented when it is (its half-edges pair up in opposite ways)
    oriented = input_mesh;
    if (!orient_consistently(*oriented)) throw MeshError("not orientable: no orientation of the faces agrees along every edge");
  }
  const TriangleMesh& input = oriented ? *oriented : input_mesh;
  const Surface surface(input, true, true);
  std::vector<Index> flipped;
  auto levels_within = [&](std::size_t base, std::size_t most) {  // the most levels (1..8) that keep base within
    int levels = 1;
    while (levels < 8 && (base << (2 * (levels + 1))) <= most) ++levels;
    return levels;
  };
  RemeshOptions o = options;
  if (options.base_faces > 0) {
    const std::size_t target = options.faces > 0 ? options.faces : input.num_faces();
    if (o.levels == 0)
      o.levels = levels_within(options.base_faces, std::min(2 * target, options.max_faces));
    if (options.base_faces > largest_base(o))
      throw InvalidArgument(fmt::format("a base mesh of {} faces would give more than the limit of {} faces "
                                        "(max_faces) even at one level",
                                        options.base_faces, options.max_faces));
    RemeshResult r = remesh_once(input, surface, options.base_faces, o, &flipped);
    o.levels = r.levels;
    unfold(input, surface, options.base_faces, o, r, std::move(flipped));
    return r;
  }
  // Automatic base: as many faces as asked for at the finest level, over as many levels as leave the base at
  // least kMinAutomaticBaseFaces. A base too coarse for thin parts (an elephant's tusks, a dragon's claws)
  // leaves them out or spans them with faces far from the surface: then one level fewer over a base four times
  // as fine, which keeps the output's size.
  const std::size_t target = std::min(options.faces > 0 ? options.faces : std::size_t{input.num_faces()},
                                      options.max_faces);
  const bool automatic_levels = o.levels == 0;
  if (automatic_levels) {
    o.levels = 1;
    while (o.levels < 4 && (target >> (2 * (o.levels + 1))) >= kMinAutomaticBaseFaces) ++o.levels;
  }
  auto base_for = [&](int levels) { return std::max<std::size_t>(4, target >> (2 * levels)); };
  RemeshResult best = remesh_once(input, surface, base_for(o.levels), o, &flipped, {}, false,
                                  automatic_levels ? target : 0);
  int tried = best.levels;  // the levels of the last attempt
  for (int attempt = 2; attempt <= options.max_attempts && options.measure_quality && automatic_levels &&
                        options.max_hausdorff_percent > 0;
       ++attempt) {
    if (best.quality.max_percent <= options.max_hausdorff_percent || tried <= 1) break;
    o.levels = tried - 1;
    if (options.restarted)
      options.restarted(fmt::format("the Hausdorff distance, {:.3g}% of the diagonal, is above the target of "
                                    "{:g}%: again with a base four times as fine, {} (attempt {})",
                                    best.quality.max_percent, options.max_hausdorff_percent,
                                    o.levels == 1 ? std::string("one level") : fmt::format("{} levels", o.levels),
                                    attempt));
    std::vector<Index> next_flipped;
    RemeshResult next = remesh_once(input, surface, base_for(o.levels), o, &next_flipped, {}, false,
                                    automatic_levels ? target : 0);
    next.attempts = attempt;
    const bool finer = next.levels < tried;
    tried = next.levels;
    if (next.quality.max_percent < best.quality.max_percent) {
      best = std::move(next);
      flipped = std::move(next_flipped);
    } else {
      best.attempts = attempt;
    }
    if (!finer) break;  // the base could not get finer: no later attempt can
  }
  o.levels = best.levels;
  unfold(input, surface, best.base.num_faces(), o, best, std::move(flipped));
  return best;
}

RemeshQuality remesh_quality(const TriangleMesh& input, const TriangleMesh& output) {
  return detail::remesh_quality(input, output, nullptr);
}

RemeshQuality detail::remesh_quality(const TriangleMesh& input, const TriangleMesh& output,
                                     std::vector<Index>* flipped_faces) {
  RemeshQuality q;
  // The surfaces are their faces: a vertex no face uses is neither sampled nor in the box (CGAL's
  // cube-ouvert.off has one a quarter of the diagonal away from the rest, which no remeshing can cover).
  auto used_vertices = [](const TriangleMesh& m) {
    std::vector<std::uint8_t> used(m.num_vertices(), 0);
    for (const Triangle& t : m.triangles)
      for (Index v : t) used[v] = 1;
    return used;
  };
  const std::vector<std::uint8_t> input_used = used_vertices(input), output_used = used_vertices(output);
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (Index v = 0; v < input.num_vertices(); ++v)
    if (input_used[v]) lo = lo.cwiseMin(input.positions[v]), hi = hi.cwiseMax(input.positions[v]);
  q.diagonal = input.num_faces() > 0 ? (hi - lo).norm() : 0.0;
  const Surface in(input, false, true), out(output);
  double sum2 = 0;
  std::size_t count = 0;
  // Sample i < #V is vertex i; then two per face: its centroid and the midpoint of its first edge. The surface
  // normal nearest each centroid is kept in `centroid_normals` when given (the flipped-face test reuses it).
  auto sample = [&](const TriangleMesh& from, const std::vector<std::uint8_t>& used, const Surface& to,
                    double& worst, std::vector<Vec3>* centroid_normals) {
    if (centroid_normals) centroid_normals->resize(from.num_faces());
    const std::size_t nv = from.num_vertices(), n = nv + 2 * std::size_t{from.num_faces()};
    std::array<double, 2> part_worst{0, 0}, part_sum2{0, 0};
    std::array<std::size_t, 2> part_count{0, 0};
    detail::for_two_halves(n, kMinParallel, [&](std::size_t first, std::size_t last) {
      const int part = first == 0 ? 0 : 1;
      Index hint = kInvalidIndex;  // consecutive samples are mostly near each other
      for (std::size_t i = first; i < last; ++i) {
        Vec3 p;
        if (i < nv) {
          if (!used[i]) continue;
          p = from.positions[i];
        } else {
          const Triangle& t = from.triangles[(i - nv) / 2];
          const Vec3 &a = from.positions[t[0]], &b = from.positions[t[1]], &c = from.positions[t[2]];
          p = (i - nv) % 2 == 0 ? Vec3((a + b + c) / 3.0) : Vec3((a + b) / 2.0);
        }
        const Surface::Hit hit = to.closest(p, hint);
        hint = hit.face;
        const double d = (hit.point - p).norm();
        if (centroid_normals && i >= nv && (i - nv) % 2 == 0) (*centroid_normals)[(i - nv) / 2] = to.normal_at(hit);
        part_worst[part] = std::max(part_worst[part], d);
        part_sum2[part] += d * d;
        ++part_count[part];
      }
    });
    worst = std::max({worst, part_worst[0], part_worst[1]});
    sum2 += part_sum2[0] + part_sum2[1];
    count += part_count[0] + part_count[1];
  };
  double to_out = 0, to_in = 0;
  std::vector<Vec3> nearest_input_normal;
  sample(input, input_used, out, to_out, nullptr);
  sample(output, output_used, in, to_in, &nearest_input_normal);
  const double pc = q.diagonal > 0 ? 100.0 / q.diagonal : 0.0;
  q.input_to_output_max_percent = to_out * pc;
  q.output_to_input_max_percent = to_in * pc;
  q.max_percent = std::max(to_out, to_in) * pc;
  q.rms_percent = count ? std::sqrt(sum2 / static_cast<double>(count)) * pc : 0.0;

  double mean_area = 0;
  for (Index f = 0; f < output.num_faces(); ++f) mean_area += face_area(output, f);
  mean_area /= std::max<Index>(1, output.num_faces());
  enum : std::uint8_t { kGood, kDegenerate, kFlipped };
  std::vector<std::uint8_t> kind(output.num_faces());
  detail::for_two_halves(output.num_faces(), kMinParallel, [&](std::size_t first, std::size_t last) {
    for (std::size_t f = first; f < last; ++f) {
      const Vec3 n = raw_normal(output.positions, output.triangles[f]);
      if (n.norm() / 2 <= 1e-12 * mean_area) kind[f] = kDegenerate;
      else if (n.dot(nearest_input_normal[f]) < 0) kind[f] = kFlipped;  // at the centroid's nearest point
      else kind[f] = kGood;
    }
  });
  q.edge_length_ratio = edge_length_ratio(output);
  q.degenerate_faces = static_cast<std::size_t>(std::count(kind.begin(), kind.end(), kDegenerate));
  q.flipped_faces = static_cast<std::size_t>(std::count(kind.begin(), kind.end(), kFlipped));
  if (flipped_faces) {
    flipped_faces->clear();
    for (Index f = 0; f < output.num_faces(); ++f)
      if (kind[f] == kFlipped) flipped_faces->push_back(f);
  }
  return q;
}

std::vector<int> transfer_face_labels(const TriangleMesh& from, const std::vector<int>& from_labels,
                                      const TriangleMesh& to) {
  if (from_labels.size() != from.num_faces())
    throw InvalidArgument(fmt::format("{} labels for {} faces", from_labels.size(), from.num_faces()));
  if (from.num_faces() == 0) throw InvalidArgument("no faces to take labels from");
  const Surface surface(from);
  std::vector<int> out(to.num_faces());
  for (Index f = 0; f < to.num_faces(); ++f) {
    const Triangle& t = to.triangles[f];
    const Vec3 c = (to.positions[t[0]] + to.positions[t[1]] + to.positions[t[2]]) / 3.0;
    out[f] = from_labels[surface.closest(c).face];
  }
  return out;
}

}  // namespace rugosa
