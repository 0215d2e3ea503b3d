// Built-in semi-regular examples with ground truth. Each level inserts the odd vertices on the smooth shape
// (found through a parameter: a point of the unit sphere, or torus and patch coordinates), then, inside the
// rough region only, moves them along the normal by seeded noise proportional to the level's edge length, so
// that every wavelet level of the result carries detail in the rough region and little elsewhere.

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>

#include <Eigen/Cholesky>
#include <algorithm>
#include <fmt/format.h>
#include <cmath>
#include <numbers>

namespace rugosa {
namespace {

constexpr double kPi = std::numbers::pi;

// Deterministic on every platform (std:: distributions are not).
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double noise(std::uint64_t seed, Index vertex) {  // uniform in [-1, 1)
  const std::uint64_t h = splitmix64(splitmix64(seed) ^ (0xd1b54a32d192ed03ULL * (vertex + 1ULL)));
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

double wrap(double a) { return a - 2 * kPi * std::floor((a + kPi) / (2 * kPi)); }  // into [-pi, pi)

// A smooth shape in parameter form. Parameters are Vec3 so that the sphere can use its own points.
struct Shape {
  virtual ~Shape() = default;
  virtual Vec3 point(const Vec3& q) const = 0;
  virtual Vec3 normal(const Vec3& q) const = 0;
  // Parameter of the shape's point nearest to the centroid of the points at these parameters: odd vertices are
  // the projections of their edge midpoints, so a smooth region's midpoint details are normal to the surface.
  virtual Vec3 average(std::initializer_list<Vec3> qs) const = 0;
  virtual bool rough(const Vec3& q) const = 0;
};

struct SphereShape final : Shape {
  Vec3 point(const Vec3& q) const override { return q; }
  Vec3 normal(const Vec3& q) const override { return q; }
  Vec3 average(std::initializer_list<Vec3> qs) const override {
    Vec3 s = Vec3::Zero();
    for (const Vec3& q : qs) s += q;
    return s.normalized();
  }
  bool rough(const Vec3& q) const override { return q.z() > 0.2; }  // a cap: 40% of the area
};

// Angle parameters (u around the ring, v around the tube) averaged across the seam.
Vec3 average_angles(std::initializer_list<Vec3> qs, bool periodic) {
  const Vec3& first = *qs.begin();
  Vec3 s = Vec3::Zero();
  for (const Vec3& q : qs) {
    Vec3 d = q - first;
    if (periodic) d = Vec3(wrap(d.x()), wrap(d.y()), 0.0);
    s += d;
  }
  return first + s / static_cast<double>(qs.size());
}

struct TorusShape final : Shape {
  static constexpr double R = 1.0, r = 0.4;
  Vec3 point(const Vec3& q) const override {
    const double u = q.x(), v = q.y();
    return {(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)};
  }
  Vec3 normal(const Vec3& q) const override {
    const double u = q.x(), v = q.y();
    return {std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
  }
  Vec3 average(std::initializer_list<Vec3> qs) const override {
    Vec3 c = Vec3::Zero();
    for (const Vec3& q : qs) c += point(q);
    c /= static_cast<double>(qs.size());
    const double u = std::atan2(c.y(), c.x());
    const double v = std::atan2(c.z(), std::hypot(c.x(), c.y()) - R);
    // Keep the angles continuous with the first parameter (the grid's parameters are not wrapped).
    const Vec3& first = *qs.begin();
    return {first.x() + wrap(u - first.x()), first.y() + wrap(v - first.y()), 0.0};
  }
  bool rough(const Vec3& q) const override { return std::cos(q.x()) > 0.2; }  // a sector of the ring
};

struct PatchShape final : Shape {
  // Height field z = h sin(pi u) sin(pi v) + 0.1 u over the unit square.
  static constexpr double h = 0.15;
  Vec3 point(const Vec3& q) const override {
    return {q.x(), q.y(), h * std::sin(kPi * q.x()) * std::sin(kPi * q.y()) + 0.1 * q.x()};
  }
  Vec3 normal(const Vec3& q) const override {
    const double fu = h * kPi * std::cos(kPi * q.x()) * std::sin(kPi * q.y()) + 0.1;
    const double fv = h * kPi * std::sin(kPi * q.x()) * std::cos(kPi * q.y());
    return Vec3(-fu, -fv, 1.0).normalized();
  }
  Vec3 average(std::initializer_list<Vec3> qs) const override {
    Vec3 c = Vec3::Zero();
    for (const Vec3& q : qs) c += point(q);
    c /= static_cast<double>(qs.size());
    Vec3 q = average_angles(qs, false);
    for (int it = 0; it < 8; ++it) {  // Gauss-Newton on |S(u, v) - c|^2
      const double fu = h * kPi * std::cos(kPi * q.x()) * std::sin(kPi * q.y()) + 0.1;
      const double fv = h * kPi * std::sin(kPi * q.x()) * std::cos(kPi * q.y());
      const Vec3 su(1, 0, fu), sv(0, 1, fv), r = point(q) - c;
      Eigen::Matrix2d a;
      a << su.dot(su), su.dot(sv), su.dot(sv), sv.dot(sv);
      const Eigen::Vector2d step = a.ldlt().solve(Eigen::Vector2d(su.dot(r), sv.dot(r)));
      q.x() -= step.x();
      q.y() -= step.y();
    }
    return q;
  }
  bool rough(const Vec3& q) const override {
    return (q.x() - 0.62) * (q.x() - 0.62) + (q.y() - 0.42) * (q.y() - 0.42) < 0.28 * 0.28;
  }
};

// n x m grid of quads, each split along alternating diagonals so that vertices alternate between valence 8 and 4
// inside (an irregular base: its hierarchy is unique). Parameters (u, v) = (2 pi i / n, 2 pi j / m) when periodic,
// (i / n, j / m) otherwise.
void grid_base(int n, int m, bool periodic, std::vector<Vec3>& params, std::vector<Triangle>& tris) {
  const int cols = periodic ? n : n + 1, rows = periodic ? m : m + 1;
  auto id = [&](int i, int j) { return static_cast<Index>((j % rows) * cols + (i % cols)); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      params.emplace_back(periodic ? 2 * kPi * i / n : double(i) / n, periodic ? 2 * kPi * j / m : double(j) / m,
                          0.0);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        tris.push_back({a, b, c});
        tris.push_back({a, c, d});
      } else {
        tris.push_back({a, b, d});
        tris.push_back({b, c, d});
      }
    }
}

void icosahedron(std::vector<Vec3>& params, std::vector<Triangle>& tris) {
  const double p = (1.0 + std::sqrt(5.0)) / 2.0;
  const double v[12][3] = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                           {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  const Index f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (const auto& q : v) params.push_back(Vec3(q[0], q[1], q[2]).normalized());
  for (const auto& t : f) tris.push_back({t[0], t[1], t[2]});
}

}  // namespace

ExampleShape parse_example_shape(const std::string& name) {
  if (name == "sphere") return ExampleShape::Sphere;
  if (name == "torus") return ExampleShape::Torus;
  if (name == "patch") return ExampleShape::Patch;
  throw InvalidArgument("unknown example '" + name + "' (choose sphere, torus or patch)");
}

std::vector<std::string> example_shape_names() { return {"sphere", "torus", "patch"}; }

Example make_example(ExampleShape kind, const ExampleOptions& options) {
  if (options.levels < 0 || options.levels > 10)
    throw InvalidArgument("example levels must be in 0..10, got " + std::to_string(options.levels));
  if (!(options.roughness >= 0.0)) throw InvalidArgument("example roughness must be >= 0");
  if (!(options.tangential >= 0.0)) throw InvalidArgument("example tangential noise must be >= 0");

  SphereShape sphere;
  TorusShape torus;
  PatchShape patch;
  const Shape& shape = kind == ExampleShape::Sphere ? static_cast<const Shape&>(sphere)
                       : kind == ExampleShape::Torus ? static_cast<const Shape&>(torus)
                                                     : static_cast<const Shape&>(patch);
  std::vector<Vec3> params;
  TriangleMesh mesh;
  if (kind == ExampleShape::Sphere)
    icosahedron(params, mesh.triangles);
  else
    grid_base(kind == ExampleShape::Torus ? 8 : 4, 4, kind == ExampleShape::Torus, params, mesh.triangles);
  for (const Vec3& q : params) mesh.positions.push_back(shape.point(q));

  Example ex;
  ex.base = mesh;
  ex.levels = options.levels;
  for (int level = 1; level <= options.levels; ++level) {
    const MeshTopology topo = build_topology(mesh);
    double mean_edge = 0.0;
    for (const auto& e : topo.edges) mean_edge += (shape.point(params[e[0]]) - shape.point(params[e[1]])).norm();
    const double amplitude = options.roughness * 0.5 * mean_edge / static_cast<double>(topo.num_edges());
    SubdivisionStep step = subdivide_1to4(mesh, topo);
    for (Index e = 0; e < topo.num_edges(); ++e) {
      const Index m = step.num_even + e;
      const Vec3 q = shape.average({params[topo.edges[e][0]], params[topo.edges[e][1]]});
      Vec3 x = shape.point(q);
      if (shape.rough(q)) {
        // Along the normal, plus a tangential part in a seeded direction.
        const Vec3 n = shape.normal(q);
        const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
        const double phi = kPi * noise(options.seed ^ 0x5bd1e995ULL, m);
        x += amplitude * (noise(options.seed, m) * n +
                          options.tangential * noise(options.seed ^ 0x27d4eb2fULL, m) *
                              (std::cos(phi) * t1 + std::sin(phi) * t2));
      }
      params.push_back(q);
      mesh.positions.push_back(x);
    }
    mesh.triangles = std::move(step.triangles);
  }

  ex.vertex_truth.resize(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) ex.vertex_truth[v] = shape.rough(params[v]) ? 1 : 0;
  ex.face_truth.resize(mesh.num_faces());
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    ex.face_truth[f] = shape.rough(shape.average({params[t[0]], params[t[1]], params[t[2]]})) ? 1 : 0;
  }
  ex.mesh = std::move(mesh);
  return ex;
}

}  // namespace rugosa

namespace rugosa {
namespace {

// One pass of conforming splits: every marked edge gets its midpoint, and each face is cut into 2, 3 or 4
// triangles by the marks on its edges (the red-green pattern), so the surface does not move and both faces of an
// edge agree. Returns false when nothing was marked.
bool split_marked_edges(TriangleMesh& mesh, const MeshTopology& topo, const std::vector<char>& marked) {
  std::vector<Index> mid(topo.num_edges(), kInvalidIndex);
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (marked[e]) {
      mid[e] = mesh.num_vertices();
      mesh.positions.push_back((mesh.positions[topo.edges[e][0]] + mesh.positions[topo.edges[e][1]]) / 2);
    }
  if (mesh.num_vertices() == static_cast<Index>(topo.num_vertices())) return false;
  std::vector<Triangle> out;
  out.reserve(mesh.triangles.size() * 2);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle t = mesh.triangles[f];
    const std::array<Index, 3> m = {mid[topo.face_edges[f][0]], mid[topo.face_edges[f][1]], mid[topo.face_edges[f][2]]};
    const int count = (m[0] != kInvalidIndex) + (m[1] != kInvalidIndex) + (m[2] != kInvalidIndex);
    if (count == 0) {
      out.push_back(t);
    } else if (count == 3) {
      out.push_back({t[0], m[0], m[2]});
      out.push_back({m[0], t[1], m[1]});
      out.push_back({m[2], m[1], t[2]});
      out.push_back({m[0], m[1], m[2]});
    } else {
      // Rotate so that edge 0 (t[0], t[1]) is split and, with two splits, edge 1 (t[1], t[2]) is the other one.
      int k = 0;
      while (!(m[k] != kInvalidIndex && (count == 1 || m[(k + 1) % 3] != kInvalidIndex))) ++k;
      const Index a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3], ab = m[k], bc = m[(k + 1) % 3];
      if (count == 1) {
        out.push_back({a, ab, c});
        out.push_back({ab, b, c});
      } else {
        out.push_back({ab, b, bc});
        // The quad (a, ab, bc, c) along its shorter diagonal.
        const auto& p = mesh.positions;
        if ((p[a] - p[bc]).squaredNorm() <= (p[ab] - p[c]).squaredNorm()) {
          out.push_back({a, ab, bc});
          out.push_back({a, bc, c});
        } else {
          out.push_back({a, ab, c});
          out.push_back({ab, bc, c});
        }
      }
    }
  }
  mesh.triangles = std::move(out);
  return true;
}

}  // namespace

RoughenedMesh roughen(const TriangleMesh& smooth, const RoughenOptions& o) {
  if (!(o.refine >= 1.0)) throw InvalidArgument("roughen: refine must be at least 1");
  if (!(o.random_splits >= 0.0 && o.random_splits <= 1.0))
    throw InvalidArgument("roughen: random_splits must lie in [0, 1]");
  if (!(o.amplitude >= 0.0)) throw InvalidArgument("roughen: the amplitude must be >= 0");
  for (int axis : {o.dense_axis, o.rough_axis})
    if (axis < 0 || axis > 2) throw InvalidArgument("roughen: an axis is 0, 1 or 2");
  if (smooth.num_faces() == 0) throw MeshError("roughen: the mesh has no faces");
  double length = 0;
  Index edges = 0;
  {
    const MeshTopology topo = build_topology(smooth);
    for (const auto& e : topo.edges) length += (smooth.positions[e[0]] - smooth.positions[e[1]]).norm();
    edges = topo.num_edges();
  }
  length /= static_cast<double>(edges);
  if (!(length > 0) || !std::isfinite(length)) throw MeshError("roughen: the mesh's edges have no length");
  const Vec3 centre = surface_centroid(smooth);

  RoughenedMesh r;
  r.mesh = smooth;
  const double limit = length / o.refine;
  // Random splits first (on the input's edges only), then passes on the dense side until its edges are short
  // enough. A split's new edges can be longer than the limit for a pass or two, so the cap leaves room.
  const int passes = 8 + 2 * static_cast<int>(std::ceil(std::log2(o.refine)));
  for (int pass = 0; pass <= passes; ++pass) {
    const MeshTopology topo = build_topology(r.mesh);
    std::vector<char> marked(topo.num_edges(), 0);
    for (Index e = 0; e < topo.num_edges(); ++e) {
      const Vec3& a = r.mesh.positions[topo.edges[e][0]];
      const Vec3& b = r.mesh.positions[topo.edges[e][1]];
      if (pass == 0)
        marked[e] = 0.5 * (noise(o.seed ^ 0x9e3779b9ULL, e) + 1.0) < o.random_splits;
      else
        marked[e] = o.refine > 1 && ((a + b) / 2)[o.dense_axis] > centre[o.dense_axis] && (a - b).norm() > limit;
    }
    const auto splits = static_cast<std::size_t>(std::count(marked.begin(), marked.end(), 1));
    if (r.mesh.triangles.size() + 3 * splits > o.max_faces)
      throw InvalidArgument(fmt::format("roughen: more than {} faces to make (a smaller --refine, or a coarser mesh)",
                                        o.max_faces));
    if (!split_marked_edges(r.mesh, topo, marked) && pass > 0) break;
  }

  r.amplitude = o.amplitude * length;
  const std::vector<Vec3> normals = vertex_normals(r.mesh);
  r.vertex_truth.assign(r.mesh.num_vertices(), 0);
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (r.mesh.positions[v][o.rough_axis] > centre[o.rough_axis]) r.vertex_truth[v] = 1;
  r.face_truth.resize(r.mesh.num_faces());
  for (Index f = 0; f < r.mesh.num_faces(); ++f)
    r.face_truth[f] = face_centroid(r.mesh, f)[o.rough_axis] > centre[o.rough_axis] ? 1 : 0;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    if (r.vertex_truth[v]) r.mesh.positions[v] += r.amplitude * noise(o.seed, v) * normals[v];
  return r;
}

}  // namespace rugosa
