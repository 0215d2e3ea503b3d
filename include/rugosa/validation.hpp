#pragma once
/// \file validation.hpp
/// Checks a triangle mesh for everything rugosa's algorithms assume.

#include <rugosa/mesh.hpp>

#include <cstddef>
#include <string>

namespace rugosa {

/// What validate() found. Counts are exact; `first_problem` describes one offending element in words.
struct ValidationReport {
  std::size_t out_of_range_indices = 0;     ///< face corners that index no vertex
  std::size_t nonfinite_coordinates = 0;    ///< vertices with a NaN or infinite coordinate
  std::size_t degenerate_faces = 0;         ///< faces with a repeated vertex index
  std::size_t zero_area_faces = 0;          ///< faces with three distinct but collinear vertices
  std::size_t duplicate_faces = 0;          ///< faces on the same three vertices as an earlier face
  std::size_t nonmanifold_edges = 0;        ///< edges with more than two faces
  std::size_t nonmanifold_vertices = 0;     ///< vertices whose faces form more than one fan
  std::size_t inconsistent_orientation_edges = 0;  ///< interior edges both faces traverse the same way
  std::size_t isolated_vertices = 0;        ///< vertices in no face
  std::size_t components = 0;               ///< connected components of faces
  std::size_t boundary_loops = 0;           ///< closed boundary polygons
  std::size_t edges = 0;                    ///< number of distinct edges
  long genus = 0;                           ///< sum of the components' genus (meaningful when manifold)
  std::string first_problem;                ///< e.g. "edge (3, 7) has 3 faces"; empty when none

  /// True when the mesh is a valid 2-manifold (with or without boundary) that rugosa can process:
  /// no bad index or coordinate, no repeated-index or duplicate face, no non-manifold edge or vertex.
  bool manifold() const noexcept {
    return out_of_range_indices == 0 && nonfinite_coordinates == 0 && degenerate_faces == 0 &&
           duplicate_faces == 0 && nonmanifold_edges == 0 && nonmanifold_vertices == 0;
  }
  /// True when repair() can make the mesh manifold: its problems are in the faces, not in indices or coordinates.
  bool repairable() const noexcept { return out_of_range_indices == 0 && nonfinite_coordinates == 0; }
};

/// Validates `mesh` in O(#V + #F). Never throws for a bad mesh: it reports. `first_index` is the number the
/// messages give the first vertex and face: 0, or 1 for a mesh read from OBJ (first_index_of() in io.hpp), so
/// that they count as the file does.
ValidationReport validate(const TriangleMesh& mesh, Index first_index = 0);

/// Throws NotManifold naming `source` and the first problem unless `validate(mesh).manifold()`.
/// Orientation, isolated vertices and zero-area faces are tolerated.
void require_manifold(const TriangleMesh& mesh, const std::string& source, Index first_index = 0);

}  // namespace rugosa
