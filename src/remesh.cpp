// Semi-regular remeshing.
//   Garland & Heckbert, "Surface simplification using quadric error metrics", SIGGRAPH 1997 (the base mesh, by
//     CGAL's Surface_mesh_simplification, which keeps the topology through the link condition);
//   Guskov, Vidimce, Sweldens & Schroeder, "Normal meshes", SIGGRAPH 2000 (new vertices found along the normal
//     from a subdivision prediction, with the closest point as a fallback);
//   Zorin, Schroeder & Sweldens, "Interpolating subdivision for meshes with arbitrary topology", SIGGRAPH 1996
//     (the prediction, rugosa's Prediction::Zorin).
// The quality measure samples both surfaces like CGAL's approximate_Hausdorff_distance and Metro.

#include "closest_point.hpp"
#include "parallel.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/remesh.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <unordered_map>

namespace rugosa {
namespace {

constexpr std::size_t kMinParallel = 1 << 14;  // surface queries: a thread pays for itself from here
// A new face must make less than about 84 degrees with the input's normal, not just 90: the children of a face at
// their edges' midpoints lie in its plane, and their nearest input normals differ a little from its own.
constexpr double kMinCos = 0.1;
// How many levels below a face its descendants at midpoints are checked (4^3 = 64 points at most per face).
constexpr int kLookAhead = 1;
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Soup = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Soup::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

// A surface for closest points (rugosa's BVH), and optionally rays (CGAL's AABB tree) and normals.
class Surface {
 public:
  // `with_rays`: also prepare along(); `with_normals`: also prepare normal_at().
  explicit Surface(const TriangleMesh& mesh, bool with_rays = false, bool with_normals = false)
      : mesh_(mesh), nearest_(mesh) {
    if (with_rays) {
      soup_.reserve(mesh.num_faces());
      for (const Triangle& t : mesh.triangles)
        soup_.emplace_back(to_point(mesh.positions[t[0]]), to_point(mesh.positions[t[1]]),
                           to_point(mesh.positions[t[2]]));
      tree_.insert(soup_.begin(), soup_.end());
      tree_.build();
    }
    if (with_normals) prepare_normals();
  }

  struct Hit {
    Vec3 point;
    Index face;
  };
  // `hint`: a face likely near p, such as the previous query's (only for speed).
  Hit closest(const Vec3& p, Index hint = kInvalidIndex) const {
    const detail::ClosestPointTree::Result r = nearest_.closest(p, hint);
    return {r.point, r.face};
  }
  // The closest point among the faces that face the way of `facing` (so that a thin part's far side is not
  // taken), or the closest point when none does or facing is zero.
  Hit closest_facing(const Vec3& p, const Vec3& facing, Index hint = kInvalidIndex) const {
    const Hit any = closest(p, hint);
    if (!(face_normal(mesh_, any.face).dot(facing) < 0)) return any;  // the usual case: no second search
    const detail::ClosestPointTree::Result r = nearest_.closest_facing(p, facing, any.face);
    return r.face != kInvalidIndex ? Hit{r.point, r.face} : any;
  }

  // The nearest crossing of the line p + t n, |t| <= reach, where the surface faces the same way as n.
  std::optional<Vec3> along(const Vec3& p, const Vec3& n, double reach) const {
    std::optional<Vec3> best;
    double best_t = reach;
    for (const double s : {1.0, -1.0}) {
      const K::Ray_3 ray(to_point(p), K::Vector_3(s * n.x(), s * n.y(), s * n.z()));
      const auto hit = tree_.first_intersection(ray);
      if (!hit) continue;
      const Point* q = boost::get<Point>(&hit->first);
      if (!q) continue;
      const Vec3 x = to_vec(*q);
      const double t = (x - p).norm();
      const Index f = static_cast<Index>(hit->second - soup_.begin());
      if (t <= best_t && face_normal(mesh_, f).dot(n) > 0) {
        best_t = t;
        best = x;
      }
    }
    return best;
  }
  const TriangleMesh& mesh() const { return mesh_; }

  // The surface's normal at a closest point: the face's normal inside it, and on an edge or at a vertex, where the
  // face is one of several equally near, the angle-weighted pseudo-normal of that edge or vertex (Baerentzen &
  // Aanaes), which does not depend on which of them the query returned. \pre constructed with_normals
  Vec3 normal_at(const Hit& hit) const {
    const Triangle& t = mesh_.triangles[hit.face];
    const Vec3 &a = mesh_.positions[t[0]], &b = mesh_.positions[t[1]], &c = mesh_.positions[t[2]];
    const Vec3 u = b - a, v = c - a, w = hit.point - a;
    const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), wu = w.dot(u), wv = w.dot(v);
    const double det = uu * vv - uv * uv;
    if (!(det > 0)) return face_normals_[hit.face];
    const double l1 = (vv * wu - uv * wv) / det, l2 = (uu * wv - uv * wu) / det;
    const std::array<double, 3> bary{1 - l1 - l2, l1, l2};
    constexpr double kOn = 1e-9;  // a barycentric coordinate this small puts the point on the opposite edge
    int zeros = 0, last_zero = 0, last_other = 0;
    for (int i = 0; i < 3; ++i) (bary[i] < kOn ? (++zeros, last_zero) : last_other) = i;
    if (zeros == 0) return face_normals_[hit.face];
    if (zeros == 1) return edge_normals_[face_edges_[hit.face][(last_zero + 1) % 3]];
    return vertex_normals_[t[last_other]];
  }

 private:
  void prepare_normals() {
    const Index nf = mesh_.num_faces();
    face_normals_.resize(nf);
    vertex_normals_.assign(mesh_.num_vertices(), Vec3::Zero());
    for (Index f = 0; f < nf; ++f) {
      const Triangle& t = mesh_.triangles[f];
      face_normals_[f] = face_normal(mesh_, f);
      for (int k = 0; k < 3; ++k) {
        const Vec3 e1 = mesh_.positions[t[(k + 1) % 3]] - mesh_.positions[t[k]];
        const Vec3 e2 = mesh_.positions[t[(k + 2) % 3]] - mesh_.positions[t[k]];
        vertex_normals_[t[k]] += std::atan2(e1.cross(e2).norm(), e1.dot(e2)) * face_normals_[f];
      }
    }
    for (Vec3& n : vertex_normals_) n.normalize();
    const EdgeNumbering numbering = number_edges(mesh_.triangles, mesh_.num_vertices());
    face_edges_ = numbering.face_edges;
    edge_normals_.assign(numbering.edges.size(), Vec3::Zero());
    for (Index f = 0; f < nf; ++f)
      for (Index e : face_edges_[f]) edge_normals_[e] += face_normals_[f];
    for (Vec3& n : edge_normals_) n.normalize();
  }

  const TriangleMesh& mesh_;
  detail::ClosestPointTree nearest_;
  Soup soup_;
  Tree tree_;
  std::vector<Vec3> face_normals_, edge_normals_, vertex_normals_;
  std::vector<std::array<Index, 3>> face_edges_;
};

// Topology-preserving quadric edge collapse down to about `faces` faces.
TriangleMesh decimate(const TriangleMesh& input, std::size_t faces) {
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
    SMS::edge_collapse(sm, stop,
                       CGAL::parameters::get_cost(policies.get_cost())
                           .get_placement(policies.get_placement())
                           .filter(SMS::Bounded_normal_change_filter<>()));
  }
  sm.collect_garbage();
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

Vec3 raw_normal(const std::vector<Vec3>& x, const Triangle& t) {
  return (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
}

// Where a new vertex goes, from the most faithful to the safest (RemeshResult::new_vertices counts them).
enum class Placement : int { AlongNormal, Closest, Relaxed, Quarter, Half, Prediction, Midpoint };

// A face "folds" when its normal turns by more than 90 degrees from `reference` or its area vanishes.
bool folds(const std::vector<Vec3>& x, const Triangle& t, const Vec3& reference, double min_area2,
           double min_cos = 0) {
  const Vec3 n = raw_normal(x, t);
  return n.dot(reference) <= min_cos * n.norm() * reference.norm() || n.squaredNorm() <= min_area2;
}

// The centroids of the 4^depth faces that `depth` rounds of 1-to-4 splitting at edge midpoints make of (a, b, c):
// where its descendants lie if all their new vertices fall back to midpoints.
void descendant_centroids(const Vec3& a, const Vec3& b, const Vec3& c, int depth, std::vector<Vec3>& out) {
  out.clear();
  auto split = [&](auto&& self, const Vec3& p, const Vec3& q, const Vec3& r, int d) -> void {
    if (d == 0) {
      out.push_back((p + q + r) / 3.0);
      return;
    }
    const Vec3 pq = (p + q) / 2.0, qr = (q + r) / 2.0, rp = (r + p) / 2.0;
    self(self, p, pq, rp, d - 1);
    self(self, pq, q, qr, d - 1);
    self(self, rp, qr, r, d - 1);
    self(self, pq, qr, rp, d - 1);
  };
  split(split, a, b, c, depth);
}

// A base face whose plane turns too far from the input's normal where its descendants at midpoints would lie
// (kLookAhead levels down) passes that on to them. Flipping or splitting one of its edges often removes it.
bool base_face_folds(int levels, const std::vector<Vec3>& x, const Triangle& t, const Surface& surface) {
  thread_local std::vector<Vec3> points;
  descendant_centroids(x[t[0]], x[t[1]], x[t[2]], std::min(levels, kLookAhead), points);
  Index hint = kInvalidIndex;
  for (const Vec3& p : points) {
    const Surface::Hit hit = surface.closest(p, hint);
    if (folds(x, t, surface.normal_at(hit), 0, kMinCos)) return true;
    hint = hit.face;
  }
  return false;
}

// Repairs folding base faces: flips one of their edges where both new faces pass (a flip keeps the genus and the
// manifold; the new edge must not exist yet), else splits their longest edge at the surface point nearest its
// midpoint, which refines the base where a thin part needs it. A few linear passes; splits add at most an eighth
// of the faces.
void repair_folding_base_faces(TriangleMesh& base, const Surface& surface, int levels) {
  auto key = [](Index a, Index b) { return (std::uint64_t{a} << 32) | b; };
  std::unordered_map<std::uint64_t, Index> half;  // directed edge a -> b to its face
  auto insert = [&](Index f) {
    const Triangle& t = base.triangles[f];
    for (int k = 0; k < 3; ++k) half[key(t[k], t[(k + 1) % 3])] = f;
  };
  auto erase = [&](Index f) {
    const Triangle& t = base.triangles[f];
    for (int k = 0; k < 3; ++k) half.erase(key(t[k], t[(k + 1) % 3]));
  };
  auto replace = [&](Index f, const Triangle& t) {
    erase(f);
    base.triangles[f] = t;
    insert(f);
  };
  auto add = [&](const Triangle& t) {
    base.triangles.push_back(t);
    insert(base.num_faces() - 1);
  };
  auto third = [](const Triangle& u, Index a, Index b) {
    for (Index v : u)
      if (v != a && v != b) return v;
    return u[0];
  };
  for (Index f = 0; f < base.num_faces(); ++f) insert(f);
  std::size_t splits_left = base.num_faces() / 8;
  for (int pass = 0; pass < 8; ++pass) {
    bool changed = false;
    for (Index f = 0; f < base.num_faces(); ++f) {
      if (!base_face_folds(levels, base.positions, base.triangles[f], surface)) continue;
      bool flipped = false;
      for (int k = 0; k < 3 && !flipped; ++k) {
        const Triangle t = base.triangles[f];
        const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
        const auto other = half.find(key(b, a));
        if (other == half.end()) continue;  // a boundary edge
        const Index g = other->second;
        const Index d = third(base.triangles[g], a, b);
        if (d == c || half.count(key(c, d)) || half.count(key(d, c))) continue;  // the new edge exists already
        const Triangle f_new{a, d, c}, g_new{d, b, c};
        if (base_face_folds(levels, base.positions, f_new, surface) || base_face_folds(levels, base.positions, g_new, surface))
          continue;
        erase(f);  // both before inserting: the two faces swap the directed edges a -> d and b -> c
        erase(g);
        base.triangles[f] = f_new;
        base.triangles[g] = g_new;
        insert(f);
        insert(g);
        flipped = changed = true;
      }
      if (flipped || splits_left == 0) continue;
      // Split the longest edge (a, b) of f = (a, b, c) and of its other face g = (b, a, d), if any.
      const Triangle t = base.triangles[f];
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if ((base.positions[t[(i + 1) % 3]] - base.positions[t[i]]).squaredNorm() >
            (base.positions[t[(k + 1) % 3]] - base.positions[t[k]]).squaredNorm())
          k = i;
      const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const auto other = half.find(key(b, a));
      const Index g = other != half.end() ? other->second : kInvalidIndex;
      const Index d = g != kInvalidIndex ? third(base.triangles[g], a, b) : kInvalidIndex;
      const Index m = base.num_vertices();
      // Kept only if fewer of the faces fold than before: at the surface point nearest the midpoint, or else at
      // the midpoint (the nearest surface point can lie across a thin part).
      const int before = 1 + (g != kInvalidIndex && base_face_folds(levels, base.positions, base.triangles[g], surface));
      auto folding_after = [&] {
        int n = base_face_folds(levels, base.positions, {a, m, c}, surface) + base_face_folds(levels, base.positions, {m, b, c}, surface);
        if (g != kInvalidIndex)
          n += base_face_folds(levels, base.positions, {b, m, d}, surface) + base_face_folds(levels, base.positions, {m, a, d}, surface);
        return n;
      };
      const Vec3 mid = (base.positions[a] + base.positions[b]) / 2.0;
      Vec3 facing = raw_normal(base.positions, t);
      if (g != kInvalidIndex) facing += raw_normal(base.positions, base.triangles[g]);
      base.positions.push_back(surface.closest_facing(mid, facing).point);
      if (folding_after() >= before) {
        base.positions.back() = mid;
        if (folding_after() >= before) {
          base.positions.pop_back();
          continue;
        }
      }
      if (g != kInvalidIndex) {
        replace(g, {b, m, d});
        add({m, a, d});
      }
      replace(f, {a, m, c});
      add({m, b, c});
      --splits_left;
      changed = true;
    }
    if (!changed) break;
  }
}

}  // namespace

namespace {

// One remeshing over a base mesh of about `base_faces` faces.
RemeshResult remesh_once(const TriangleMesh& input, const Surface& surface, std::size_t base_faces,
                         const RemeshOptions& options) {
  auto progress = [&](double f) {
    if (options.progress) options.progress(std::clamp(f, 0.0, 1.0));
  };
  RemeshResult r;
  progress(0);
  r.base = decimate(input, base_faces);
  progress(0.3);

  // Base vertices onto the input, unless that folds one of their faces.
  {
    std::vector<Vec3>& x = r.base.positions;
    const std::vector<Vec3> before = x;
    std::vector<Vec3> reference(r.base.num_faces());
    for (Index f = 0; f < r.base.num_faces(); ++f) reference[f] = raw_normal(before, r.base.triangles[f]);
    std::vector<Vec3> vertex_normals(x.size(), Vec3::Zero());
    for (Index f = 0; f < r.base.num_faces(); ++f)
      for (Index v : r.base.triangles[f]) vertex_normals[v] += reference[f];
    for (Index v = 0; v < x.size(); ++v) x[v] = surface.closest_facing(x[v], vertex_normals[v]).point;
    for (int pass = 0; pass < 4; ++pass) {
      bool changed = false;
      for (Index f = 0; f < r.base.num_faces(); ++f)
        if (folds(x, r.base.triangles[f], reference[f], 0.0))
          for (Index v : r.base.triangles[f])
            if (x[v] != before[v]) x[v] = before[v], changed = true;
      if (!changed) break;
    }
  }
  repair_folding_base_faces(r.base, surface, options.levels);

  TriangleMesh current = r.base;
  const LiftingOptions prediction{.predict = Prediction::Zorin};
  for (int level = 0; level < options.levels; ++level) {
    const SubdivisionHierarchy h = hierarchy_from_base(current.triangles, current.num_vertices(), 1);
    const LiftingTransform transform(h, prediction);
    WaveletDecomposition d;
    d.base = current.positions;
    d.coefficients = {std::vector<Vec3>(h.levels[0].edges.size(), Vec3::Zero())};
    std::vector<Vec3> x = transform.synthesize(d);
    const std::vector<Vec3> predicted = x;
    const Index nv = current.num_vertices();
    const auto& edges = h.levels[0].edges;
    const auto& fine = h.levels[1].triangles;
    const double reach = 0.5 * mean_half_edge_length(current);

    // Each new vertex along the normal of its edge (the mean of its two faces' normals in M^level), else at the
    // closest point.
    const MeshTopology topo = build_topology(current.triangles, nv);
    std::vector<Vec3> closest(edges.size()), edge_normal(edges.size());
    std::vector<Placement> placement(edges.size(), Placement::AlongNormal);
    detail::for_two_halves(edges.size(), kMinParallel, [&](std::size_t first, std::size_t last) {
      Index hint = kInvalidIndex;  // consecutive edges are mostly near each other
      for (std::size_t e = first; e < last; ++e) {
        Vec3 n = Vec3::Zero();
        for (Index f : topo.edge_faces[e])
          if (f != kInvalidIndex) n += raw_normal(current.positions, current.triangles[f]).normalized();
        const Vec3 p = predicted[nv + e];
        edge_normal[e] = n;
        const Surface::Hit near = surface.closest_facing(p, n, hint);
        hint = near.face;
        closest[e] = near.point;
        const auto hit = n.squaredNorm() > 0 ? surface.along(p, n.normalized(), reach) : std::nullopt;
        x[nv + e] = hit ? *hit : closest[e];
        placement[e] = hit ? Placement::AlongNormal : Placement::Closest;
      }
    });
    double mean_area2 = 0;
    for (const Triangle& t : fine) mean_area2 += raw_normal(predicted, t).squaredNorm();
    const double min_area2 = 1e-24 * mean_area2 / std::max<std::size_t>(1, fine.size());
    // A face folds when it turns more than about 84 degrees (kMinCos) from the input's normal at the point nearest
    // its centroid (the quality report counts it as flipped beyond 90), or has no area.
    // Below the finest level a face is checked at the centroids its descendants would have at their edges'
    // midpoints, where they lie in its plane (the last placement they can fall back to), up to kLookAhead levels.
    const int depth = std::min(options.levels - 1 - level, kLookAhead);
    const std::size_t samples = std::size_t{1} << (2 * depth);
    std::vector<Vec3> reference(samples * fine.size());
    auto refresh = [&](Index f, Index hint = kInvalidIndex) {
      thread_local std::vector<Vec3> points;
      const Triangle& t = fine[f];
      descendant_centroids(x[t[0]], x[t[1]], x[t[2]], depth, points);
      for (std::size_t k = 0; k < samples; ++k) {
        const Surface::Hit hit = surface.closest(points[k], hint);
        reference[samples * f + k] = surface.normal_at(hit);
        hint = hit.face;
      }
      return hint;
    };
    auto face_folds = [&](Index f) {
      for (std::size_t k = 0; k < samples; ++k)
        if (folds(x, fine[f], reference[samples * f + k], min_area2, kMinCos)) return true;
      return false;
    };
    detail::for_two_halves(fine.size(), kMinParallel, [&](std::size_t first, std::size_t last) {
      Index hint = kInvalidIndex;  // siblings are neighbours
      for (std::size_t f = first; f < last; ++f) hint = refresh(static_cast<Index>(f), hint);
    });
    std::vector<Index> work;
    for (Index f = 0; f < fine.size(); ++f)
      if (face_folds(f)) work.push_back(f);
    // The new vertices of a folding face step back, one placement per round, until no face folds: to the closest
    // point, to the surface point nearest their neighbours' centroid (boundary vertices skip this), a quarter and
    // half the way from there to the prediction, the prediction, and their edge's midpoint. A face whose new
    // vertices are all at midpoints lies in its parent's plane, so it folds only where its parent does. Each
    // vertex steps back at most six times.
    const MeshTopology fine_topo = build_topology(fine, static_cast<Index>(x.size()));
    auto on_boundary = [&](Index v) {
      const auto star = fine_topo.edges_of(v);
      return std::any_of(star.begin(), star.end(), [&](Index e) { return fine_topo.is_boundary_edge(e); });
    };
    std::vector<int> moved_in(edges.size(), -1);
    std::vector<Index> moved;
    for (int round = 0; !work.empty(); ++round) {
      moved.clear();
      for (Index f : work) {
        if (!face_folds(f)) continue;
        for (Index v : fine[f]) {
          const Index e = v - nv;
          if (v < nv || placement[e] == Placement::Midpoint || moved_in[e] == round) continue;
          moved_in[e] = round;
          placement[e] = static_cast<Placement>(static_cast<int>(placement[e]) + 1);
          if (placement[e] == Placement::Relaxed && on_boundary(v)) placement[e] = Placement::Quarter;
          switch (placement[e]) {
            case Placement::Closest: x[v] = closest[e]; break;
            case Placement::Relaxed: {
              Vec3 c = Vec3::Zero();
              const auto star = fine_topo.edges_of(v);
              for (Index s : star) c += x[fine_topo.other_vertex(s, v)];
              x[v] = closest[e] = surface.closest_facing(c / static_cast<double>(star.size()), edge_normal[e]).point;
              break;
            }
            case Placement::Quarter: x[v] = 0.75 * closest[e] + 0.25 * predicted[v]; break;
            case Placement::Half: x[v] = 0.5 * closest[e] + 0.5 * predicted[v]; break;
            case Placement::Prediction: x[v] = predicted[v]; break;
            default: x[v] = (x[edges[e][0]] + x[edges[e][1]]) / 2.0; break;
          }
          moved.push_back(v);
        }
      }
      work.clear();
      for (Index v : moved)
        for (Index s : fine_topo.edges_of(v))
          for (Index g : fine_topo.edge_faces[s])
            if (g != kInvalidIndex) work.push_back(g);
      std::sort(work.begin(), work.end());
      work.erase(std::unique(work.begin(), work.end()), work.end());
      for (Index g : work) refresh(g);
    }
    // Neighbours settle after a vertex stepped back, so a surface point that folded then may not any more: each
    // vertex left off the surface takes its last surface point again where none of its faces folds there.
    std::vector<Index> around;
    auto faces_around = [&](Index v) {
      around.clear();
      for (Index s : fine_topo.edges_of(v))
        for (Index g : fine_topo.edge_faces[s])
          if (g != kInvalidIndex && std::find(around.begin(), around.end(), g) == around.end()) around.push_back(g);
    };
    for (int pass = 0; pass < 2; ++pass) {
      for (Index e = 0; e < edges.size(); ++e) {
        if (placement[e] < Placement::Quarter) continue;
        const Index v = nv + e;
        const Vec3 before = x[v];
        x[v] = closest[e];
        faces_around(v);
        for (Index g : around) refresh(g);
        if (std::none_of(around.begin(), around.end(), [&](Index g) { return face_folds(g); })) {
          placement[e] = on_boundary(v) ? Placement::Closest : Placement::Relaxed;
          continue;
        }
        x[v] = before;
        for (Index g : around) refresh(g);
      }
    }
    // At the finest level nothing descends from a face any more, and any vertex may move (the hierarchy is in the
    // connectivity): a vertex of a face that still folds goes to the surface point nearest its neighbours'
    // centroid, or to that centroid, where fewer of its faces fold there. Boundary vertices stay.
    if (level + 1 == options.levels) {
      for (int pass = 0; pass < 8; ++pass) {
        std::vector<Index> stuck;
        for (Index f = 0; f < fine.size(); ++f)
          if (face_folds(f)) stuck.insert(stuck.end(), fine[f].begin(), fine[f].end());
        std::sort(stuck.begin(), stuck.end());
        stuck.erase(std::unique(stuck.begin(), stuck.end()), stuck.end());
        bool changed = false;
        for (Index v : stuck) {
          if (on_boundary(v)) continue;
          faces_around(v);
          auto folding = [&] {
            return std::count_if(around.begin(), around.end(), [&](Index g) { return face_folds(g); });
          };
          const auto before_count = folding();
          if (before_count == 0) continue;
          const Vec3 before = x[v];
          Vec3 c = Vec3::Zero();
          const auto star = fine_topo.edges_of(v);
          for (Index e : star) c += x[fine_topo.other_vertex(e, v)];
          c /= static_cast<double>(star.size());
          Vec3 facing = Vec3::Zero();  // the input's normals where v's faces are
          for (Index g : around) facing += reference[samples * g];
          bool better = false;
          for (const Vec3& candidate : {surface.closest_facing(c, facing).point, c}) {  // on the surface first
            x[v] = candidate;
            for (Index g : around) refresh(g);
            if ((better = folding() < before_count)) break;
          }
          if (better) {
            changed = true;
            continue;
          }
          x[v] = before;
          for (Index g : around) refresh(g);
        }
        if (!changed) break;
      }
    }
    for (const Placement p : placement) {
      switch (p) {
        case Placement::AlongNormal: ++r.along_normal; break;
        case Placement::Closest: ++r.closest_point; break;
        case Placement::Relaxed: ++r.relaxed; break;
        case Placement::Quarter:
        case Placement::Half:
        case Placement::Prediction: ++r.kept_prediction; break;
        case Placement::Midpoint: ++r.midpoint; break;
      }
    }
    current.positions = std::move(x);
    current.triangles = fine;
    progress(0.3 + 0.6 * (level + 1) / options.levels);
  }
  r.mesh = std::move(current);
  if (options.measure_quality) r.quality = remesh_quality(input, r.mesh);
  progress(1);
  return r;
}

}  // namespace

RemeshResult remesh(const TriangleMesh& input, const RemeshOptions& options) {
  if (options.levels < 1 || options.levels > 8)
    throw InvalidArgument(fmt::format("remeshing levels must be 1 to 8, not {}", options.levels));
  if (options.max_attempts < 1) throw InvalidArgument("remeshing needs at least one attempt");
  if (input.num_faces() == 0) throw MeshError("no faces to remesh");
  require_manifold(input, "the mesh to remesh");
  const Surface surface(input, true, true);
  if (options.base_faces > 0) return remesh_once(input, surface, options.base_faces, options);
  // Automatic base: a base too coarse for thin parts (an elephant's tusks, a dragon's claws) leaves them out, or
  // spans them with faces far from the surface. A finer base fixes both, but each doubling doubles the output, so
  // it stops as soon as the target is met.
  // Growth stops at a quarter of the input's faces, and before the output would pass 8M faces (about 1 GB), so
  // that a large scan does not grow out of memory.
  std::size_t base_faces = std::max<std::size_t>(64, input.num_faces() / 16);
  const std::size_t largest = std::max<std::size_t>(base_faces, input.num_faces() / 4);
  const std::size_t largest_output = std::size_t{1} << 23;
  RemeshResult best = remesh_once(input, surface, base_faces, options);
  for (int attempt = 2; attempt <= options.max_attempts && options.measure_quality; ++attempt) {
    if (best.quality.max_percent <= options.max_hausdorff_percent || 2 * base_faces > largest ||
        (2 * base_faces << (2 * options.levels)) > largest_output)
      break;
    base_faces *= 2;
    RemeshResult next = remesh_once(input, surface, base_faces, options);
    next.attempts = attempt;
    if (next.quality.max_percent < best.quality.max_percent) best = std::move(next);
    else best.attempts = attempt;
  }
  return best;
}

RemeshQuality remesh_quality(const TriangleMesh& input, const TriangleMesh& output) {
  RemeshQuality q;
  const auto [lo, hi] = bounding_box(input);
  q.diagonal = (hi - lo).norm();
  const Surface in(input, false, true), out(output);
  double sum2 = 0;
  std::size_t count = 0;
  // Sample i < #V is vertex i; then two per face: its centroid and the midpoint of its first edge. The surface
  // normal nearest each centroid is kept in `centroid_normals` when given (the flipped-face test reuses it).
  auto sample = [&](const TriangleMesh& from, const Surface& to, double& worst, std::vector<Vec3>* centroid_normals) {
    if (centroid_normals) centroid_normals->resize(from.num_faces());
    const std::size_t nv = from.num_vertices(), n = nv + 2 * std::size_t{from.num_faces()};
    std::array<double, 2> part_worst{0, 0}, part_sum2{0, 0};
    detail::for_two_halves(n, kMinParallel, [&](std::size_t first, std::size_t last) {
      const int part = first == 0 ? 0 : 1;
      Index hint = kInvalidIndex;  // consecutive samples are mostly near each other
      for (std::size_t i = first; i < last; ++i) {
        Vec3 p;
        if (i < nv) {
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
      }
    });
    worst = std::max({worst, part_worst[0], part_worst[1]});
    sum2 += part_sum2[0] + part_sum2[1];
    count += n;
  };
  double to_out = 0, to_in = 0;
  std::vector<Vec3> nearest_input_normal;
  sample(input, out, to_out, nullptr);
  sample(output, in, to_in, &nearest_input_normal);
  const double pc = q.diagonal > 0 ? 100.0 / q.diagonal : 0.0;
  q.input_to_output_max_percent = to_out * pc;
  q.output_to_input_max_percent = to_in * pc;
  q.max_percent = std::max(to_out, to_in) * pc;
  q.rms_percent = count ? std::sqrt(sum2 / static_cast<double>(count)) * pc : 0.0;

  double mean_area = 0;
  for (Index f = 0; f < output.num_faces(); ++f) mean_area += face_area(output, f);
  mean_area /= std::max<Index>(1, output.num_faces());
  std::array<std::size_t, 2> degenerate{0, 0}, flipped{0, 0};
  detail::for_two_halves(output.num_faces(), kMinParallel, [&](std::size_t first, std::size_t last) {
    const int part = first == 0 ? 0 : 1;
    for (std::size_t f = first; f < last; ++f) {
      const Triangle& t = output.triangles[f];
      const Vec3 n = raw_normal(output.positions, t);
      if (n.norm() / 2 <= 1e-12 * mean_area) {
        ++degenerate[part];
        continue;
      }
      if (n.dot(nearest_input_normal[f]) < 0) ++flipped[part];  // at the centroid's nearest point
    }
  });
  q.degenerate_faces = degenerate[0] + degenerate[1];
  q.flipped_faces = flipped[0] + flipped[1];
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
