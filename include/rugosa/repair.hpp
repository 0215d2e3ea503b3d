#pragma once
/// \file repair.hpp
/// Turns a broken triangle mesh (non-manifold vertices and edges, duplicate or degenerate faces, seams of
/// duplicated vertices, inconsistent orientation) into a manifold one that the pipeline accepts, and says what it
/// changed.

#include <rugosa/mesh.hpp>

#include <cstddef>

namespace rugosa {

/// What repair() changed, step by step (each count is of that step alone).
struct RepairReport {
  std::size_t removed_degenerate_faces = 0;  ///< faces with a repeated vertex (after welding)
  std::size_t removed_duplicate_faces = 0;   ///< faces on the same three vertices as an earlier face
  std::size_t removed_isolated_vertices = 0; ///< vertices in no face
  std::size_t reoriented_faces = 0;          ///< faces turned over so that neighbours agree
  std::size_t split_vertices = 0;            ///< copies made to separate fans or sheets at non-manifold places
  /// pairs of boundary edges with ends at the same positions joined into one edge (seams of duplicated vertices)
  std::size_t stitched_edges = 0;
  bool changed() const noexcept {
    return removed_degenerate_faces + removed_duplicate_faces + removed_isolated_vertices +
               reoriented_faces + split_vertices + stitched_edges > 0;
  }
};

/// The repaired mesh and what was done.
struct RepairResult {
  TriangleMesh mesh;
  RepairReport report;
};

/// Repairs `mesh` with CGAL's Polygon Mesh Processing: removes faces with a repeated vertex, duplicate faces and
/// isolated vertices, orients the faces consistently per component (orient_polygon_soup, which splits the
/// vertices and edges where more than one fan or sheet meets), stitches boundary edges whose ends lie at the same
/// positions (seams), and splits any vertex still joining separate fans. Repairing its result changes nothing. The result passes
/// require_manifold(). Face order is kept for the faces that stay.
/// \throw MeshError for an index out of range or a non-finite coordinate (nothing to repair them with), or when
/// the result is still not manifold (the message of validate()).
RepairResult repair(const TriangleMesh& mesh);

}  // namespace rugosa
