// The input surface of the remesher: closest points (rugosa's BVH), rays (CGAL's AABB tree), normals.
//   Baerentzen & Aanaes, "Signed distance computation using the angle weighted pseudonormal", IEEE TVCG 2005
//     (the normal at a closest point on an edge or a vertex).

#include "remesh_internal.hpp"

#include <rugosa/topology.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <limits>

namespace rugosa::detail {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Soup = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Soup::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

Point to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 to_vec(const Point& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace

struct Surface::Rays {
  Soup soup;
  Tree tree;
};

Surface::Surface(const TriangleMesh& mesh, bool with_rays, bool with_normals) : mesh_(mesh), nearest_(mesh) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) lo = lo.cwiseMin(mesh.positions[v]), hi = hi.cwiseMax(mesh.positions[v]);
  diagonal_ = mesh.num_faces() > 0 ? (hi - lo).norm() : 0.0;
  if (with_rays) {
    rays_ = std::make_unique<Rays>();
    rays_->soup.reserve(mesh.num_faces());
    for (const Triangle& t : mesh.triangles)
      rays_->soup.emplace_back(to_point(mesh.positions[t[0]]), to_point(mesh.positions[t[1]]),
                               to_point(mesh.positions[t[2]]));
    rays_->tree.insert(rays_->soup.begin(), rays_->soup.end());
    rays_->tree.build();
  }
  if (with_normals) prepare_normals();
}

Surface::~Surface() = default;

Surface::Hit Surface::closest_facing(const Vec3& p, const Vec3& facing, Index hint) const {
  const Hit any = closest(p, hint);
  if (!(nearest_.raw_normal(any.face).dot(facing) < 0)) return any;  // the usual case: no second search
  const ClosestPointTree::Result r = nearest_.closest_facing(p, facing, any.face);
  return r.face != kInvalidIndex ? Hit{r.point, r.face} : any;
}

std::optional<Vec3> Surface::along(const Vec3& p, const Vec3& n, double reach) const {
  std::optional<Vec3> best;
  double best_t = reach;
  for (const double s : {1.0, -1.0}) {
    const K::Ray_3 ray(to_point(p), K::Vector_3(s * n.x(), s * n.y(), s * n.z()));
    // CGAL's ray-triangle test assumes that a triangle is not flat and that its predicates, here in plain
    // doubles, agree with one another; where rounding has them disagree (nearly flat faces, large
    // coordinates: a cube of side 1e20) it fails with CGAL_error. No hit then: the caller falls back to the
    // closest point.
    decltype(rays_->tree.first_intersection(ray)) hit;
    try {
      hit = rays_->tree.first_intersection(ray);
    } catch (const CGAL::Failure_exception&) {
      continue;
    }
    if (!hit) continue;
    const Point* q = boost::get<Point>(&hit->first);
    if (!q) continue;
    const Vec3 x = to_vec(*q);
    const double t = (x - p).norm();
    const Index f = static_cast<Index>(hit->second - rays_->soup.begin());
    if (t <= best_t && face_normal(mesh_, f).dot(n) > 0) {
      best_t = t;
      best = x;
    }
  }
  return best;
}

Vec3 Surface::normal_at(const Hit& hit) const {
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

void Surface::prepare_normals() {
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
  std::vector<int> uses(numbering.edges.size(), 0);
  for (Index f = 0; f < nf; ++f)
    for (Index e : face_edges_[f]) edge_normals_[e] += face_normals_[f], ++uses[e];
  for (Vec3& n : edge_normals_) n.normalize();
  TriangleMesh boundary;
  for (Index e = 0; e < uses.size(); ++e) {
    if (uses[e] != 1) continue;
    const auto [a, b] = numbering.edges[e];
    const auto first = static_cast<Index>(boundary.positions.size());
    boundary.positions.push_back(mesh_.positions[a]);
    boundary.positions.push_back(mesh_.positions[b]);
    boundary.triangles.push_back({first, first + 1, first + 1});
  }
  if (!boundary.triangles.empty()) boundary_ = std::make_unique<ClosestPointTree>(boundary);
}

std::optional<Vec3> Surface::closest_on_boundary(const Vec3& p) const {
  if (!boundary_) return std::nullopt;
  return boundary_->closest(p).point;
}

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

}  // namespace rugosa::detail
