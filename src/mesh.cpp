#include <rugosa/errors.hpp>
#include <rugosa/mesh.hpp>

#include <algorithm>
#include <fmt/format.h>
#include <numeric>
#include <random>

namespace rugosa {

BoundingBox bounding_box(const TriangleMesh& mesh) {
  BoundingBox box;
  for (const Vec3& p : mesh.positions) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

double face_area(const TriangleMesh& mesh, Index f) {
  const Triangle& t = mesh.triangles[f];
  const Vec3& a = mesh.positions[t[0]];
  return 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
}

Vec3 face_centroid(const TriangleMesh& mesh, Index f) {
  const Triangle& t = mesh.triangles[f];
  return (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
}

Vec3 surface_centroid(const TriangleMesh& mesh, double* area) {
  Vec3 sum = Vec3::Zero();
  double total = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const double a = face_area(mesh, f);
    sum += a * face_centroid(mesh, f);
    total += a;
  }
  if (area) *area = total;
  return total > 0 ? Vec3(sum / total) : Vec3::Zero();
}

Vec3 face_normal(const TriangleMesh& mesh, Index f) {
  const Triangle& t = mesh.triangles[f];
  const Vec3& a = mesh.positions[t[0]];
  const Vec3 n = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

std::vector<Vec3> vertex_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> n(mesh.num_vertices(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles) {
    const Vec3 a = (mesh.positions[t[1]] - mesh.positions[t[0]]).cross(mesh.positions[t[2]] - mesh.positions[t[0]]);
    for (Index v : t) n[v] += a;  // |a| = 2 area: area weighting
  }
  for (Vec3& x : n)
    if (x.squaredNorm() > 0) x.normalize();
  return n;
}

TriangleMesh shuffled(const TriangleMesh& mesh, std::uint32_t seed, std::vector<Index>* new_vertex,
                      std::vector<Index>* new_face) {
  for (Index f = 0; f < mesh.num_faces(); ++f)
    for (Index v : mesh.triangles[f])
      if (v >= mesh.num_vertices())
        throw InvalidArgument(fmt::format("face {} uses vertex {} but there are {} vertices", f, v, mesh.num_vertices()));
  std::mt19937 rng(seed);
  std::vector<Index> vertex(mesh.num_vertices()), face(mesh.num_faces());
  std::iota(vertex.begin(), vertex.end(), Index{0});
  std::iota(face.begin(), face.end(), Index{0});
  std::shuffle(vertex.begin(), vertex.end(), rng);
  std::shuffle(face.begin(), face.end(), rng);
  TriangleMesh out;
  out.positions.resize(mesh.num_vertices());
  for (Index v = 0; v < mesh.num_vertices(); ++v) out.positions[vertex[v]] = mesh.positions[v];
  out.triangles.resize(mesh.num_faces());
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    Triangle moved = {vertex[t[0]], vertex[t[1]], vertex[t[2]]};
    std::rotate(moved.begin(), moved.begin() + rng() % 3, moved.end());
    out.triangles[face[f]] = moved;
  }
  if (new_vertex) *new_vertex = std::move(vertex);
  if (new_face) *new_face = std::move(face);
  return out;
}

}  // namespace rugosa
