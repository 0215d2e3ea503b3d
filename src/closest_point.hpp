// Closest points on a triangle mesh: a bounding-volume hierarchy for the remesher's and the quality report's
// millions of queries (internal; see docs/design.md for why not CGAL's AABB_tree here).
#pragma once

#include <rugosa/mesh.hpp>

#include <cstdint>
#include <vector>

namespace rugosa::detail {

/// The point of triangle (a, b, c) nearest to p (Ericson, "Real-Time Collision Detection", 5.1.5: the Voronoi
/// region of p among the corners, edges and inside). Degenerate triangles give the nearest point of their edges.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A binary BVH over the faces of a mesh (median split on the longest axis, up to 4 faces per leaf), answering
/// nearest-point queries exactly: the result's distance is the smallest over all faces (ties go to any of them).
class ClosestPointTree {
 public:
  /// \pre mesh has at least one face; the tree keeps its own copy of the triangles.
  explicit ClosestPointTree(const TriangleMesh& mesh);

  struct Result {
    Vec3 point;
    Index face = kInvalidIndex;
    double squared_distance = 0;
  };
  /// Thread-safe (const). `hint`: a face likely near p (say, the previous query's), which only speeds it up.
  Result closest(const Vec3& p, Index hint = kInvalidIndex) const;
  /// The same among the faces whose normal makes less than 90 degrees with `facing` (on a thin part, the side
  /// that faces that way). face is kInvalidIndex when no face does.
  Result closest_facing(const Vec3& p, const Vec3& facing, Index hint = kInvalidIndex) const;
  /// The face's normal (b - a) x (c - a), not normalised, as the tree keeps it.
  const Vec3& raw_normal(Index face) const { return triangles_[leaf_order_[face]].normal; }

 private:
  struct Node {
    double lo[3], hi[3];
    std::uint32_t first;  // inner: index of the first child (the second follows); leaf: first triangle
    std::uint32_t count;  // 0 for an inner node, else the leaf's triangle count
  };
  struct Corners {
    Vec3 a, b, c;
    Vec3 normal;  // (b - a) x (c - a), not normalised
  };
  template <bool kFacing>
  Result search(const Vec3& p, const Vec3& facing, Index hint) const;
  void build(std::vector<std::uint32_t>& order, const std::vector<Vec3>& centroids);
  std::vector<Node> nodes_;
  std::vector<Corners> triangles_;  // in leaf order
  std::vector<Index> faces_;        // leaf order -> face of the mesh
  std::vector<std::uint32_t> leaf_order_;  // face of the mesh -> leaf order
};

}  // namespace rugosa::detail
