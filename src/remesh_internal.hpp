// Internals of remeshing shared by remesh.cpp (base mesh, attempts, quality) and remesh_levels.cpp (one round of
// splitting): the input surface's queries and the fold test.
#pragma once

#include "closest_point.hpp"

#include <rugosa/mesh.hpp>
#include <rugosa/remesh.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace rugosa::detail {

inline constexpr std::size_t kMinParallel = 1 << 14;  // surface queries: two threads pay from here
// A new face must make less than about 84 degrees with the input's normal, not just 90: the children of a face at
// their edges' midpoints lie in its plane, and their nearest input normals differ a little from its own.
inline constexpr double kMinCos = 0.1;
// How many levels below a face its descendants at midpoints are checked: 1, the centroids of its 4 children
// (2 and 3 were measured worse: more faces can then never pass; docs/benchmarks.md). Faces that descend from a
// kept base face (see refine_level()) are checked down to the finest level instead.
inline constexpr int kLookAhead = 1;

// A surface for closest points (rugosa's BVH), and optionally rays (CGAL's AABB tree) and normals.
class Surface {
 public:
  // `with_rays`: also prepare along(); `with_normals`: also prepare normal_at().
  explicit Surface(const TriangleMesh& mesh, bool with_rays = false, bool with_normals = false);
  ~Surface();
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;

  struct Hit {
    Vec3 point;
    Index face;
  };
  // `hint`: a face likely near p, such as the previous query's (only for speed).
  Hit closest(const Vec3& p, Index hint = kInvalidIndex) const {
    const ClosestPointTree::Result r = nearest_.closest(p, hint);
    return {r.point, r.face};
  }
  // The closest point among the faces that face the way of `facing` (so that a thin part's far side is not
  // taken), or the closest point when none does or facing is zero.
  Hit closest_facing(const Vec3& p, const Vec3& facing, Index hint = kInvalidIndex) const;
  // The nearest crossing of the line p + t n, |t| <= reach, where the surface faces the same way as n.
  // \pre constructed with_rays
  std::optional<Vec3> along(const Vec3& p, const Vec3& n, double reach) const;
  // The surface's normal at a closest point: the face's normal inside it, and on an edge or at a vertex, where the
  // face is one of several equally near, the angle-weighted pseudo-normal of that edge or vertex (Baerentzen &
  // Aanaes), which does not depend on which of them the query returned. \pre constructed with_normals
  Vec3 normal_at(const Hit& hit) const;
  // The closest point on the input's boundary (its edges with one face), so that a boundary keeps its shape;
  // nothing when the input has no boundary. \pre constructed with_normals
  std::optional<Vec3> closest_on_boundary(const Vec3& p) const;
  const TriangleMesh& mesh() const { return mesh_; }
  /// The diagonal of the bounding box of the vertices that faces use.
  double diagonal() const { return diagonal_; }

 private:
  struct Rays;  // CGAL's AABB tree, kept out of this header
  void prepare_normals();

  const TriangleMesh& mesh_;
  double diagonal_ = 0;
  ClosestPointTree nearest_;
  std::unique_ptr<Rays> rays_;
  std::unique_ptr<ClosestPointTree> boundary_;  // over the boundary edges, as triangles (a, b, b)
  std::vector<Vec3> face_normals_, edge_normals_, vertex_normals_;
  std::vector<std::array<Index, 3>> face_edges_;
};

inline Vec3 raw_normal(const std::vector<Vec3>& x, const Triangle& t) {
  return (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]);
}

// A face "folds" when its normal makes an angle whose cosine is at most `min_cos` with `reference`, or its area
// vanishes (|raw normal|^2 at most min_area2).
inline bool folds(const std::vector<Vec3>& x, const Triangle& t, const Vec3& reference, double min_area2,
                  double min_cos = 0) {
  const Vec3 n = raw_normal(x, t);
  return n.dot(reference) <= min_cos * n.norm() * reference.norm() || n.squaredNorm() <= min_area2;
}

// The centroids of the 4^depth faces that `depth` rounds of 1-to-4 splitting at edge midpoints make of (a, b, c):
// where its descendants lie if all their new vertices fall back to midpoints.
void descendant_centroids(const Vec3& a, const Vec3& b, const Vec3& c, int depth, std::vector<Vec3>& out);

// remesh_quality(), with the flipped faces listed in `flipped_faces` when given (in order).
RemeshQuality remesh_quality(const TriangleMesh& input, const TriangleMesh& output, std::vector<Index>* flipped_faces);

// One round of 1-to-4 splitting of `current` (level `level` of options.levels), its new vertices placed on the
// surface where no face folds; adds the placements to r's counts. `kept_base` (empty, or one flag per base face):
// the faces that descend from a flagged base face are checked at the centroids of all their descendants down to
// the finest level, not only kLookAhead levels down. A flagged base face that passes that check itself (as an
// input face does) then has no folding descendant: each face can fall back to its parent's plane.
void refine_level(TriangleMesh& current, const Surface& surface, int level, const RemeshOptions& options,
                  const std::vector<std::uint8_t>& kept_base, RemeshResult& r);

}  // namespace rugosa::detail
