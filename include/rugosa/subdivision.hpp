#pragma once
/// \file subdivision.hpp
/// One step of 1-to-4 triangle subdivision (connectivity), the refinement that semi-regular meshes are made of.

#include <rugosa/mesh.hpp>
#include <rugosa/topology.hpp>

#include <vector>

namespace rugosa {

/// The connectivity of M^{j+1} made from M^j by splitting every edge at a new ("odd") vertex.
/// Vertex numbering: the #V coarse ("even") vertices keep their indices; the odd vertex of coarse edge e is #V + e.
/// Face numbering: coarse face f becomes fine faces 4f..4f+3: three corners (at triangles[f][0], [1], [2]) and then
/// the centre face.
struct SubdivisionStep {
  std::vector<Triangle> triangles;  ///< 4 #F fine triangles
  Index num_even = 0;               ///< #V of the coarse mesh
  Index num_odd = 0;                ///< #E of the coarse mesh
};

/// Splits every triangle of `coarse` into four. \pre `topology` is build_topology(coarse).
SubdivisionStep subdivide_1to4(const TriangleMesh& coarse, const MeshTopology& topology);
/// The same for bare triangles over `num_vertices` vertices.
SubdivisionStep subdivide_1to4(std::span<const Triangle> triangles, Index num_vertices, const MeshTopology& topology);

/// The same from the edge numbering alone: face_edges[f][k] is the edge (t[k], t[k+1]) of face f, of num_edges.
SubdivisionStep subdivide_1to4(std::span<const Triangle> triangles, Index num_vertices,
                               std::span<const std::array<Index, 3>> face_edges, Index num_edges);

/// The edge numbering of the subdivided mesh (the triangles of subdivide_1to4(triangles, num_vertices, face_edges,
/// #edges)), exactly what number_edges() gives on them, made from the coarse numbering in one linear pass, without
/// number_edges()' sort. \pre `edges` and `face_edges` are number_edges(triangles, num_vertices).
EdgeNumbering number_subdivided_edges(std::span<const Triangle> triangles, Index num_vertices,
                                      std::span<const std::array<Index, 2>> edges,
                                      std::span<const std::array<Index, 3>> face_edges);

/// Midpoint subdivision: M^{j+1} with odd vertices at their edge midpoints.
TriangleMesh subdivide_midpoint(const TriangleMesh& coarse);

}  // namespace rugosa
