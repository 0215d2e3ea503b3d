// Curvature-based roughness measures.
//
// Based on:
//   D. Cohen-Steiner & J.-M. Morvan, "Restricted Delaunay triangulations and normal cycle", SoCG 2003
//   (curvature tensors from dihedral angles over a neighbourhood);
//   G. Lavoue, E. Drelie Gelasca, F. Dupont, A. Baskurt & T. Ebrahimi, "Perceptually driven 3D distance metrics
//   with application to watermarking", SPIE 6312, 2006 (MSDM: local curvature statistics; the window and
//   Gaussian parameters); details as read from the MEPP platform in ../shared/docs/algorithms.md section 6;
//   Roudet et al. 2007, section 3.3.1 (normal difference to a Laplacian-smoothed mesh).

#include <rugosa/roughness.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rugosa {
namespace {

double mean_edge_length(const TriangleMesh& mesh, const MeshTopology& topo) {
  double s = 0;
  for (const auto& e : topo.edges) s += (mesh.positions[e[0]] - mesh.positions[e[1]]).norm();
  return topo.num_edges() ? s / topo.num_edges() : 0.0;
}

// Signed dihedral angle of every edge: positive where the surface is convex; 0 on boundary edges.
std::vector<double> dihedral_angles(const TriangleMesh& mesh, const MeshTopology& topo) {
  std::vector<double> beta(topo.num_edges(), 0.0);
  for (Index e = 0; e < topo.num_edges(); ++e) {
    const Index f1 = topo.edge_faces[e][0], f2 = topo.edge_faces[e][1];
    if (f2 == kInvalidIndex || topo.edge_face_count[e] != 2) continue;
    const Vec3 n1 = face_normal(mesh, f1), n2 = face_normal(mesh, f2);
    const Vec3 c = n1.cross(n2);
    const double angle = std::atan2(c.norm(), n1.dot(n2));
    // The edge as f1 traverses it.
    const Triangle& t = mesh.triangles[f1];
    Vec3 dir = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      if (topo.face_edges[f1][k] == e) dir = mesh.positions[t[(k + 1) % 3]] - mesh.positions[t[k]];
    beta[e] = c.dot(dir) >= 0 ? angle : -angle;
  }
  return beta;
}

// Length of segment [p, q] inside the ball of radius r around c.
double clipped_length(const Vec3& p, const Vec3& q, const Vec3& c, double r) {
  const Vec3 d = q - p;
  const double a = d.squaredNorm();
  if (a == 0) return 0;
  const Vec3 m = p - c;
  const double b = m.dot(d), cc = m.squaredNorm() - r * r;
  const double disc = b * b - a * cc;
  if (disc <= 0) return 0;
  const double s = std::sqrt(disc);
  const double t0 = std::clamp((-b - s) / a, 0.0, 1.0), t1 = std::clamp((-b + s) / a, 0.0, 1.0);
  return (t1 - t0) * std::sqrt(a);
}

// Visits the vertices within distance r of vertex v (through edges, staying inside the ball), calling
// f(w, distance) for each, v included. `stamp`/`mark` avoid clearing per call.
template <typename F>
void ball(const TriangleMesh& mesh, const MeshTopology& topo, Index v, double r, std::vector<Index>& mark,
          Index stamp, std::vector<Index>& stack, F f) {
  const Vec3& c = mesh.positions[v];
  stack.assign(1, v);
  mark[v] = stamp;
  while (!stack.empty()) {
    const Index w = stack.back();
    stack.pop_back();
    f(w, (mesh.positions[w] - c).norm());
    for (Index e : topo.edges_of(w)) {
      const Index u = topo.other_vertex(e, w);
      if (mark[u] == stamp) continue;
      mark[u] = stamp;
      if ((mesh.positions[u] - c).norm() < r) stack.push_back(u);
    }
  }
}

}  // namespace

CurvatureTensors curvature_tensors(const TriangleMesh& mesh, const MeshTopology& topo, const CurvatureOptions& options) {
  const Index nv = mesh.num_vertices();
  const std::vector<double> beta = dihedral_angles(mesh, topo);
  const std::vector<Vec3> normals = vertex_normals(mesh);
  const double r = options.radius * mean_edge_length(mesh, topo);
  CurvatureTensors out;
  out.kmin.assign(nv, 0.0);
  out.kmax.assign(nv, 0.0);
  out.dir_min.assign(nv, Vec3::Zero());
  out.dir_max.assign(nv, Vec3::Zero());
  std::vector<Index> mark(nv, kInvalidIndex), edge_mark(topo.num_edges(), kInvalidIndex), stack;
  for (Index v = 0; v < nv; ++v) {
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    double area = 0;
    auto add_edge = [&](Index e, double inside) {
      const Vec3 d = mesh.positions[topo.edges[e][1]] - mesh.positions[topo.edges[e][0]];
      const double len = d.norm();
      if (len == 0 || inside == 0) return;
      const Vec3 u = d / len;
      T += beta[e] * inside * (u * u.transpose());
    };
    if (options.radius <= 0) {
      // 1-ring: the barycentric cell of v, which holds half of each incident edge and a third of each face.
      for (Index e : topo.edges_of(v)) add_edge(e, 0.5 * (mesh.positions[topo.edges[e][0]] - mesh.positions[topo.edges[e][1]]).norm());
      for (Index f : topo.faces_of(v)) area += face_area(mesh, f) / 3.0;
    } else {
      area = std::numbers::pi * r * r;
      ball(mesh, topo, v, r, mark, v, stack, [&](Index w, double) {
        for (Index e : topo.edges_of(w)) {
          if (edge_mark[e] == v) continue;
          edge_mark[e] = v;
          add_edge(e, clipped_length(mesh.positions[topo.edges[e][0]], mesh.positions[topo.edges[e][1]],
                                     mesh.positions[v], r));
        }
      });
    }
    if (area <= 0) continue;
    T /= area;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(T);
    // Drop the eigenvector closest to the normal; the other two carry the principal curvatures.
    int drop = 0;
    double best = -1;
    for (int i = 0; i < 3; ++i) {
      const double a = std::abs(eig.eigenvectors().col(i).dot(normals[v]));
      if (a > best) best = a, drop = i;
    }
    int a = (drop + 1) % 3, b = (drop + 2) % 3;
    if (eig.eigenvalues()[a] < eig.eigenvalues()[b]) std::swap(a, b);
    out.kmax[v] = eig.eigenvalues()[a];
    out.kmin[v] = eig.eigenvalues()[b];
    // The eigenvector of the larger eigenvalue is the direction of minimum curvature, and vice versa.
    out.dir_min[v] = eig.eigenvectors().col(a);
    out.dir_max[v] = eig.eigenvectors().col(b);
  }
  return out;
}

std::vector<double> curvature_deviation(const TriangleMesh& mesh, const MeshTopology& topo,
                                        const CurvatureTensors& k, const DeviationOptions& options) {
  const Index nv = mesh.num_vertices();
  // MSDM's "maxdim" (largest bounding-box side) depends on the orientation; the diameter of the vertex set
  // around its centroid is a rotation-invariant stand-in.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : mesh.positions) centroid += p;
  centroid /= std::max<double>(nv, 1);
  double maxdim = 0;
  for (const Vec3& p : mesh.positions) maxdim = std::max(maxdim, 2 * (p - centroid).norm());
  const double h = std::max(options.window * maxdim, options.min_edges * mean_edge_length(mesh, topo));
  const double sigma = h * options.gaussian / options.window;
  std::vector<double> c(nv);
  for (Index v = 0; v < nv; ++v) c[v] = 0.5 * (std::abs(k.kmin[v]) + std::abs(k.kmax[v])) * maxdim;
  std::vector<double> out(nv, 0.0);
  std::vector<Index> mark(nv, kInvalidIndex), stack;
  for (Index v = 0; v < nv; ++v) {
    double sw = 0, swc = 0, swcc = 0;
    ball(mesh, topo, v, h, mark, v, stack, [&](Index w, double d) {
      const double wt = std::exp(-d * d / (2 * sigma * sigma));
      sw += wt;
      swc += wt * c[w];
      swcc += wt * c[w] * c[w];
    });
    const double mu = swc / sw;
    out[v] = std::sqrt(std::max(0.0, swcc / sw - mu * mu));
  }
  return out;
}

std::vector<double> smoothing_difference(const TriangleMesh& mesh, const MeshTopology& topo,
                                         const SmoothingOptions& options) {
  TriangleMesh smooth = mesh;
  std::vector<Vec3> next(mesh.num_vertices());
  for (int it = 0; it < options.iterations; ++it) {
    for (Index v = 0; v < mesh.num_vertices(); ++v) {
      const auto edges = topo.edges_of(v);
      if (edges.empty()) {
        next[v] = smooth.positions[v];
        continue;
      }
      Vec3 mean = Vec3::Zero();
      for (Index e : edges) mean += smooth.positions[topo.other_vertex(e, v)];
      mean /= static_cast<double>(edges.size());
      next[v] = smooth.positions[v] + options.step * (mean - smooth.positions[v]);
    }
    smooth.positions.swap(next);
  }
  const std::vector<Vec3> a = vertex_normals(mesh), b = vertex_normals(smooth);
  std::vector<double> out(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) out[v] = std::atan2(a[v].cross(b[v]).norm(), a[v].dot(b[v]));
  return out;
}

}  // namespace rugosa
