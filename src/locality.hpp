#pragma once
// A cache-friendly order for a mesh whose file order is scattered (a shuffled file): the passes that follow
// adjacency through flat arrays (half-edge pairing, hierarchy recovery's crawl) then touch nearby memory instead of
// missing the cache at every step. The order only moves work around: results must not depend on it.

#include <rugosa/mesh.hpp>

#include <span>
#include <vector>

namespace rugosa::detail {

/// A renumbering of faces and vertices. Empty when the input's own order is kept.
struct LocalOrder {
  std::vector<Index> face_at;      ///< face i of the new order is input face face_at[i]
  std::vector<Index> vertex_rank;  ///< input vertex v is vertex vertex_rank[v] of the new order
  std::vector<Index> vertex_at;    ///< vertex i of the new order is input vertex vertex_at[i]
  std::vector<Triangle> faces;     ///< the faces in the new order and numbers, corners in the same rotation
  bool empty() const { return face_at.empty(); }
};

/// Vertices in order of their cell on a Morton (Z-order) curve through the bounding box of the finite positions
/// (non-finite ones share the first cell; a cell holds about 16 vertices), and faces in order of their first
/// vertex's new number divided by 16; inside a cell, or such a group, the input's order. Empty for small
/// meshes, which fit the caches anyway, and for faces already in a local order (most consecutive faces share a
/// vertex, as in files written level by level or face by face). \pre every index < positions.size().
LocalOrder local_order(std::span<const Triangle> tris, std::span<const Vec3> positions);

}  // namespace rugosa::detail
