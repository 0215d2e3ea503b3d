#pragma once
/// \file hierarchy.hpp
/// Recovery of the 1-to-4 subdivision hierarchy of a semi-regular mesh given as a plain file: any vertex and
/// face order, boundaries, any genus, several components.
///
/// The hierarchy is stored in canonical form, so that transforms run in place over flat arrays:
/// - vertices are renumbered level by level: the V_0 base vertices first, then the odd vertices of level 1, ...
///   so that M^j uses exactly the vertices [0, V_j);
/// - the odd vertex V_j + e of M^{j+1} lies on edge e of M^j (edges numbered by build_topology(M^j));
/// - face f of M^{j+1} is child f % 4 of face f / 4 of M^j: 0, 1, 2 the corners at triangles[f / 4][0], [1], [2]
///   and 3 the centre (as subdivide_1to4 makes them).

#include <rugosa/mesh.hpp>
#include <rugosa/topology.hpp>

#include <string>
#include <vector>

namespace rugosa {

/// Options of recover_hierarchy().
struct HierarchyOptions {
  int max_levels = -1;  ///< stop after this many levels (-1: as many as the mesh has)
  /// Check that the mesh is manifold (every vertex one fan, no duplicate face). false when the caller has
  /// just validated it. On a semi-regular mesh the check walks the fans of the coarsest level found (they
  /// decide the input's); otherwise every vertex's. Indices out of range, repeated indices and edges with
  /// more than two faces are refused either way.
  bool check_manifold = true;
};

/// One level M^j of a hierarchy, in level-ordered vertex numbering.
struct HierarchyLevel {
  std::vector<Triangle> triangles;               ///< #F_j faces; vertex ids < num_vertices
  /// #E_j edges as numbered by build_topology(triangles), for levels 0..J-1 (their edges carry the odd vertices
  /// of the next level). Empty for the finest level J, which needs no list: see num_edges.
  std::vector<std::array<Index, 2>> edges;
  /// #F_j x 3 for levels 0..J-1: face_edges[f][k] is the edge (in `edges`) joining triangles[f][k] and
  /// triangles[f][(k + 1) % 3]. Kept so that a level's adjacency needs no sort (level_topology()). Empty for J.
  std::vector<std::array<Index, 3>> face_edges;
  Index num_vertices = 0;  ///< V_j
  Index num_edges = 0;     ///< E_j, at every level
};

/// A recovered subdivision hierarchy M^0 (base) ... M^J (the input connectivity).
struct SubdivisionHierarchy {
  std::vector<HierarchyLevel> levels;  ///< J + 1 levels; levels[J] has the input's faces, reordered
  std::vector<Index> vertex_order;     ///< level-ordered id -> input vertex id (#V entries)
  std::vector<Index> vertex_rank;      ///< input vertex id -> level-ordered id
  std::vector<Index> face_order;       ///< face of levels[J] -> input face id (#F entries)
  /// Depth each connected component has on its own (the whole mesh gets the smallest). Input component order.
  std::vector<int> component_levels;
  /// Why no further level exists, e.g. "5558 faces is not a multiple of 4"; empty when max_levels stopped it.
  std::string stop_reason;

  /// J, the number of subdivision levels.
  int depth() const noexcept { return static_cast<int>(levels.size()) - 1; }
  /// The edge of M^j that odd vertex v of M^{j+1} lies on. \pre levels[j].num_vertices <= v < levels[j+1].num_vertices
  Index parent_edge(int j, Index v) const noexcept { return v - levels[j].num_vertices; }
  /// The face of M^j that face f of M^{j+1} comes from.
  static Index parent_face(Index f) noexcept { return f / 4; }
  /// 0, 1, 2: the corner at the parent's vertex 0, 1, 2; 3: the centre.
  static int child_slot(Index f) noexcept { return static_cast<int>(f % 4); }
};

/// Finds the largest J such that `mesh` is J times 1-to-4 subdivided from a base mesh, and builds the hierarchy.
/// Linear time: for each level, a seeded crawl over the faces (Taubin's covering-mesh idea, WTT's crawler).
/// A mesh that is not semi-regular gets J = 0 and a stop_reason; that is not an error.
/// \throw MeshError ("not a manifold triangle mesh: " and validate()'s first problem) unless the mesh's
/// connectivity is that of a manifold triangle mesh (faces that disagree on orientation are fine). The test runs
/// on the half-edge twins recovery needs anyway; validate() runs only for a mesh that test cannot clear.
/// HierarchyOptions::check_manifold = false skips the fan walks for a mesh the caller has validated.
SubdivisionHierarchy recover_hierarchy(const TriangleMesh& mesh, const HierarchyOptions& options = {});

/// The adjacency of level j, build_topology(levels[j].triangles, levels[j].num_vertices), made from the edge
/// numbering the hierarchy keeps for levels 0..J-1 (no sort); level J, or a level without that numbering, is built
/// from scratch. `vertex_rings` false: without the vertex rings (see build_topology()), where the numbering is kept.
/// \throw InvalidArgument unless 0 <= j <= depth().
MeshTopology level_topology(const SubdivisionHierarchy& hierarchy, int j, bool vertex_rings = true);

/// Positions in level order: entry i is the input position of vertex_order[i]. M^j uses the first V_j.
std::vector<Vec3> level_ordered_positions(const SubdivisionHierarchy& hierarchy, const TriangleMesh& mesh);

/// The approximation M^j: the even vertices of level j at their input positions, with the faces of level j.
/// \throw InvalidArgument unless 0 <= j <= depth().
TriangleMesh level_mesh(const SubdivisionHierarchy& hierarchy, const TriangleMesh& mesh, int j);

}  // namespace rugosa
