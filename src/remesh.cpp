// Semi-regular remeshing: the base mesh, the attempts, the quality report and label transfer (the rounds of
// splitting are in remesh_levels.cpp, the surface queries in remesh_surface.cpp).
//   Garland & Heckbert, "Surface simplification using quadric error metrics", SIGGRAPH 1997 (the base mesh, by
//     CGAL's Surface_mesh_simplification, which keeps the topology through the link condition);
//   Cignoni, Rocchini & Scopigno, "Metro: measuring error on simplified surfaces", CGF 1998 (the two-sided
//     sampled distance, as CGAL's approximate_Hausdorff_distance also computes it).

#include "parallel.hpp"
#include "remesh_internal.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/remesh.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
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

// Topology-preserving quadric edge collapse down to about `faces` faces. Edges between two input vertices marked
// in `keep` (if not empty) are not collapsed and their ends stay where they are; `kept` (when given) gets one flag
// per output vertex: it is a marked input vertex.
TriangleMesh decimate(const TriangleMesh& input, std::size_t faces, const std::vector<std::uint8_t>& keep = {},
                      std::vector<std::uint8_t>* kept = nullptr) {
  using SurfaceMesh = CGAL::Surface_mesh<Point>;
  namespace SMS = CGAL::Surface_mesh_simplification;
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vid;
  vid.reserve(input.num_vertices());
  for (const Vec3& p : input.positions) vid.push_back(sm.add_vertex(to_point(p)));
  for (const Triangle& t : input.triangles)
    if (sm.add_face(vid[t[0]], vid[t[1]], vid[t[2]]) == SurfaceMesh::null_face())
      throw MeshError("a face cannot join the surface (inconsistent orientation or non-manifold)");
  if (faces < input.num_faces()) {
    SMS::Count_stop_predicate<SurfaceMesh> stop(faces * 3 / 2);
    SMS::GarlandHeckbert_plane_policies<SurfaceMesh, K> policies(sm);
    if (keep.empty()) {
      SMS::edge_collapse(sm, stop,
                         CGAL::parameters::get_cost(policies.get_cost())
                             .get_placement(policies.get_placement())
                             .filter(SMS::Bounded_normal_change_filter<>()));
    } else {
      auto constrained = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:kept", false).first;
      for (const auto e : sm.edges()) constrained[e] = keep[sm.vertex(e, 0).idx()] && keep[sm.vertex(e, 1).idx()];
      using Placement = std::remove_cvref_t<decltype(policies.get_placement())>;
      const SMS::Constrained_placement<Placement, decltype(constrained)> placement(constrained,
                                                                                   policies.get_placement());
      SMS::edge_collapse(sm, stop,
                         CGAL::parameters::get_cost(policies.get_cost())
                             .get_placement(placement)
                             .edge_is_constrained_map(constrained)
                             .filter(SMS::Bounded_normal_change_filter<>()));
    }
  }
  sm.collect_garbage();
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
Base make_base(const TriangleMesh& input, const Surface& surface, std::size_t base_faces, int levels,
               const std::vector<std::uint8_t>& keep = {}) {
  std::vector<std::uint8_t> kept;
  Base result{decimate(input, base_faces, keep, &kept), {}};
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

// The most base faces whose output fits options.max_faces.
std::size_t largest_base(const RemeshOptions& options) { return options.max_faces >> (2 * options.levels); }

// The largest base size to ask for that keeps the output within options.max_faces, with room for the base
// repair's splits (at most a quarter more faces).
std::size_t fitting_base(const RemeshOptions& options) {
  return std::max<std::size_t>(1, largest_base(options) * 4 / 5);
}

// One remeshing over a base mesh of about `base_faces` faces (the input kept where `keep` says).
// A base that would make more than options.max_faces output faces is refused (InvalidArgument), or, with
// `too_large_ok`, gives an empty result.
RemeshResult remesh_once(const TriangleMesh& input, const Surface& surface, std::size_t base_faces,
                         const RemeshOptions& options, std::vector<Index>* flipped,
                         const std::vector<std::uint8_t>& keep = {}, bool too_large_ok = false) {
  if (options.progress) options.progress(0);
  Base base = make_base(input, surface, base_faces, options.levels, keep);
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
  return refine_base(input, surface, std::move(base), options, flipped);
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

}  // namespace

void check_remesh_input(const TriangleMesh& input) {
  if (input.num_faces() == 0) throw MeshError("no faces to remesh");
  require_manifold(input, "the mesh to remesh");
  require_remeshable_size(input);
}

RemeshResult remesh(const TriangleMesh& input, const RemeshOptions& options) {
  if (options.levels < 1 || options.levels > 8)
    throw InvalidArgument(fmt::format("remeshing levels must be 1 to 8, not {}", options.levels));
  if (options.max_attempts < 1) throw InvalidArgument("remeshing needs at least one attempt");
  if (options.unfold_rounds < 0)
    throw InvalidArgument(fmt::format("unfolding rounds must be 0 or more, not {}", options.unfold_rounds));
  if (options.max_faces < 1 || options.max_faces > kMaxRemeshFaces)
    throw InvalidArgument(fmt::format("the remeshing's face limit must be 1 to {}, not {}", kMaxRemeshFaces,
                                      options.max_faces));
  if (options.base_faces > largest_base(options))
    throw InvalidArgument(fmt::format("a base mesh of {} faces at {} levels would give more than the limit of {} "
                                      "faces (max_faces): ask for fewer base faces or levels, or a higher limit",
                                      options.base_faces, options.levels, options.max_faces));
  if (input.num_faces() == 0) throw MeshError("no faces to remesh");
  if (options.check_manifold) require_manifold(input, "the mesh to remesh");
  require_remeshable_size(input);
  const Surface surface(input, true, true);
  std::vector<Index> flipped;
  if (options.base_faces > 0) {
    RemeshResult r = remesh_once(input, surface, options.base_faces, options, &flipped);
    unfold(input, surface, options.base_faces, options, r, std::move(flipped));
    return r;
  }
  // Automatic base: a base too coarse for thin parts (an elephant's tusks, a dragon's claws) leaves them out, or
  // spans them with faces far from the surface. A finer base fixes both, but each doubling doubles the output, so
  // it stops as soon as the target is met.
  // Growth stops at a quarter of the input's faces, and before the output would pass max_faces, so that a large
  // scan does not grow out of memory (and starts where the output fits).
  std::size_t base_faces = std::min(std::max<std::size_t>(64, input.num_faces() / 16), fitting_base(options));
  const std::size_t largest = std::max<std::size_t>(base_faces, input.num_faces() / 4);
  RemeshResult best = remesh_once(input, surface, base_faces, options, &flipped);
  std::size_t best_base_faces = base_faces;
  for (int attempt = 2; attempt <= options.max_attempts && options.measure_quality; ++attempt) {
    if (best.quality.max_percent <= options.max_hausdorff_percent || 2 * base_faces > largest ||
        2 * base_faces > fitting_base(options))
      break;
    base_faces *= 2;
    if (options.restarted)
      options.restarted(fmt::format("the Hausdorff distance is above the target: again with a base twice as fine "
                                    "(attempt {})", attempt));
    std::vector<Index> next_flipped;
    RemeshResult next = remesh_once(input, surface, base_faces, options, &next_flipped);
    next.attempts = attempt;
    if (next.quality.max_percent < best.quality.max_percent) {
      best = std::move(next);
      best_base_faces = base_faces;
      flipped = std::move(next_flipped);
    } else {
      best.attempts = attempt;
    }
  }
  unfold(input, surface, best_base_faces, options, best, std::move(flipped));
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
