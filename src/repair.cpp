// Mesh repair for meshes the pipeline refuses: removal of degenerate and duplicate faces, consistent orientation,
// splitting of non-manifold vertices and edges, stitching of seams.
//
// Based on: CGAL's Polygon Mesh Processing (orient_polygon_soup after A. Guéziec, G. Taubin, F. Lazarus &
// B. Horn, "Cutting and stitching: converting sets of polygons to manifold surfaces", IEEE TVCG 7(2), 2001;
// stitch_borders; duplicate_non_manifold_vertices).

#include <rugosa/errors.hpp>
#include <rugosa/repair.hpp>
#include <rugosa/validation.hpp>

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <fmt/format.h>
#include <numeric>

namespace rugosa {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

// Removes faces with a repeated vertex, then faces on the same vertices as an earlier one; returns both counts.
std::pair<std::size_t, std::size_t> remove_bad_faces(TriangleMesh& m) {
  std::size_t degenerate = 0, duplicate = 0;
  std::vector<std::pair<std::array<Index, 3>, Index>> sorted;
  sorted.reserve(m.num_faces());
  std::vector<bool> keep(m.num_faces(), true);
  for (Index f = 0; f < m.num_faces(); ++f) {
    std::array<Index, 3> s = m.triangles[f];
    std::sort(s.begin(), s.end());
    if (s[0] == s[1] || s[1] == s[2]) {
      keep[f] = false, ++degenerate;
      continue;
    }
    sorted.push_back({s, f});
  }
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first) keep[sorted[i].second] = false, ++duplicate;
  std::vector<Triangle> kept;
  kept.reserve(m.num_faces() - degenerate - duplicate);
  for (Index f = 0; f < m.num_faces(); ++f)
    if (keep[f]) kept.push_back(m.triangles[f]);
  m.triangles = std::move(kept);
  return {degenerate, duplicate};
}

// Drops vertices in no face, keeping the order of the others.
std::size_t remove_isolated(TriangleMesh& m) {
  std::vector<Index> to(m.num_vertices(), kInvalidIndex);
  for (const Triangle& t : m.triangles)
    for (Index v : t) to[v] = 0;
  std::vector<Vec3> kept;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (to[v] == 0) to[v] = static_cast<Index>(kept.size()), kept.push_back(m.positions[v]);
  const std::size_t removed = m.positions.size() - kept.size();
  for (Triangle& t : m.triangles)
    for (Index& v : t) v = to[v];
  m.positions = std::move(kept);
  return removed;
}

}  // namespace

RepairResult repair(const TriangleMesh& mesh) {
  for (const Triangle& t : mesh.triangles)
    for (Index v : t)
      if (v >= mesh.num_vertices())
        throw MeshError(fmt::format("a face uses vertex {} but there are {} vertices: nothing to repair it with", v,
                                    mesh.num_vertices()));
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.positions[v].allFinite())
      throw MeshError(fmt::format("vertex {} has a non-finite coordinate: nothing to repair it with", v));
  RepairResult r;
  TriangleMesh m = mesh;
  std::tie(r.report.removed_degenerate_faces, r.report.removed_duplicate_faces) = remove_bad_faces(m);
  r.report.removed_isolated_vertices = remove_isolated(m);
  if (m.num_faces() == 0) throw MeshError("no face is left after removing the degenerate and duplicate ones");

  // Orientation and non-manifold edges and vertices, on the soup.
  std::vector<Point> points;
  points.reserve(m.num_vertices());
  for (const Vec3& p : m.positions) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(m.num_faces());
  for (const Triangle& t : m.triangles) polygons.push_back({t[0], t[1], t[2]});
  const std::vector<std::array<std::size_t, 3>> before = polygons;
  const std::size_t points_before = points.size();
  PMP::orient_polygon_soup(points, polygons);
  r.report.split_vertices = points.size() - points_before;
  // A face was turned over when its cyclic order is reversed; a copy orientation made stands for any vertex, as
  // a face keeps its other two and its order shows in them.
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& a = before[f];
    const auto& b = polygons[f];
    auto is = [&](std::size_t got, std::size_t want) { return got == want || got >= points_before; };
    bool same_order = false;
    for (int k = 0; k < 3; ++k) same_order |= is(b[k], a[0]) && is(b[(k + 1) % 3], a[1]) && is(b[(k + 2) % 3], a[2]);
    r.report.reoriented_faces += !same_order;
  }

  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  r.report.stitched_edges = PMP::stitch_borders(sm);
  r.report.split_vertices += PMP::duplicate_non_manifold_vertices(sm);
  sm.collect_garbage();

  // Back, in the faces' order (polygon_soup_to_polygon_mesh adds them in order; stitching removes none).
  r.mesh.positions.reserve(sm.number_of_vertices());
  for (SurfaceMesh::Vertex_index v : sm.vertices()) {
    const Point& p = sm.point(v);
    r.mesh.positions.emplace_back(p.x(), p.y(), p.z());
  }
  r.mesh.triangles.reserve(sm.number_of_faces());
  for (SurfaceMesh::Face_index f : sm.faces()) {
    Triangle t{};
    int k = 0;
    for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k == 3) throw MeshError("repair made a face that is not a triangle");
      t[k++] = static_cast<Index>(v.idx());
    }
    r.mesh.triangles.push_back(t);
  }
  remove_isolated(r.mesh);
  const ValidationReport check = validate(r.mesh);
  if (!check.manifold()) throw MeshError("still not a manifold triangle mesh after repair: " + check.first_problem);
  return r;
}

}  // namespace rugosa
