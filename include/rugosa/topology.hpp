#pragma once
/// \file topology.hpp
/// Linear-time adjacency of an indexed triangle mesh: edges, face neighbours across edges, vertex rings,
/// boundary loops, connected components.

#include <rugosa/mesh.hpp>

#include <span>
#include <vector>

namespace rugosa {

/// Adjacency of a TriangleMesh, computed once by build_topology() in O(#V + #F).
/// Edge k of face f joins triangles[f][k] and triangles[f][(k+1)%3].
struct MeshTopology {
  std::vector<std::array<Index, 2>> edges;       ///< #E edges, edges[e][0] < edges[e][1]
  std::vector<std::array<Index, 3>> face_edges;  ///< #F x 3: face_edges[f][k] is edge k of face f
  /// #E x 2: the first two faces on each edge; edge_faces[e][1] == kInvalidIndex on a boundary edge.
  std::vector<std::array<Index, 2>> edge_faces;
  std::vector<Index> edge_face_count;  ///< #E: number of faces on each edge (> 2 on a non-manifold edge)
  /// {edge, face} for the third and further faces of non-manifold edges (empty on a manifold mesh).
  std::vector<std::array<Index, 2>> extra_edge_faces;
  std::vector<Index> vertex_edge_offsets;  ///< #V+1 offsets into vertex_edges
  std::vector<Index> vertex_edges;         ///< edges around each vertex (unordered), CSR layout
  std::vector<Index> vertex_face_offsets;  ///< #V+1 offsets into vertex_faces
  std::vector<Index> vertex_faces;         ///< faces around each vertex (unordered), CSR layout

  /// false for an adjacency built without its vertex rings (build_topology(..., false)): vertex_edges,
  /// vertex_face_offsets and vertex_faces are empty, so edges_of() and faces_of() must not be called;
  /// vertex_edge_offsets is there, for num_vertices() and valence().
  bool has_vertex_rings() const noexcept { return vertex_face_offsets.size() == vertex_edge_offsets.size(); }

  Index num_edges() const noexcept { return static_cast<Index>(edges.size()); }
  Index num_vertices() const noexcept { return static_cast<Index>(vertex_edge_offsets.size()) - 1; }
  /// Edges incident to vertex v.
  std::span<const Index> edges_of(Index v) const noexcept {
    return {vertex_edges.data() + vertex_edge_offsets[v], vertex_edges.data() + vertex_edge_offsets[v + 1]};
  }
  /// Faces incident to vertex v.
  std::span<const Index> faces_of(Index v) const noexcept {
    return {vertex_faces.data() + vertex_face_offsets[v], vertex_faces.data() + vertex_face_offsets[v + 1]};
  }
  /// Number of edges at vertex v.
  Index valence(Index v) const noexcept { return vertex_edge_offsets[v + 1] - vertex_edge_offsets[v]; }
  /// The endpoint of edge e that is not v.
  Index other_vertex(Index e, Index v) const noexcept { return edges[e][0] == v ? edges[e][1] : edges[e][0]; }
  bool is_boundary_edge(Index e) const noexcept { return edge_face_count[e] == 1; }
  /// The face across edge k of face f, or kInvalidIndex on a boundary (or the first other face, if non-manifold).
  Index neighbor_face(Index f, int k) const noexcept {
    const auto& ef = edge_faces[face_edges[f][k]];
    return ef[0] == f ? ef[1] : ef[0];
  }
};

/// Builds the adjacency of `mesh`. Every index must be < #V (see validate()).
/// Edges are numbered in the order of their smaller endpoint, then the larger one.
MeshTopology build_topology(const TriangleMesh& mesh);
/// The same for bare triangles over `num_vertices` vertices (positions are not needed for adjacency).
MeshTopology build_topology(std::span<const Triangle> triangles, Index num_vertices);
/// The same from an edge numbering that is already known, as a SubdivisionHierarchy keeps one for its levels
/// (see level_topology()): no sort, about a third of the time on a large mesh. \pre `edges` and `face_edges` are
/// what number_edges(triangles, num_vertices) gives; the result is then build_topology(triangles, num_vertices).
/// `vertex_rings` false leaves the rings out (MeshTopology::has_vertex_rings()): 8 bytes a face and 8 an edge less,
/// for callers that need only edges and faces across them.
/// \throw InvalidArgument when the sizes disagree, an edge id is past `edges` or an endpoint past the vertices.
MeshTopology build_topology(std::span<const Triangle> triangles, Index num_vertices,
                            std::span<const std::array<Index, 2>> edges, std::span<const std::array<Index, 3>> face_edges,
                            bool vertex_rings = true);

/// The edge numbering of build_topology() alone, for when only edges are needed (about a third of its cost).
struct EdgeNumbering {
  std::vector<std::array<Index, 2>> edges;       ///< #E edges, edges[e][0] < edges[e][1], as build_topology() has them
  std::vector<std::array<Index, 3>> face_edges;  ///< #F x 3: edge k of face f joins triangles[f][k], [(k+1)%3]
  Index max_faces_per_edge = 0;                  ///< the most faces on one edge (> 2: the mesh is not manifold)
};
/// Numbers the edges of `triangles` as build_topology() does. Every index must be < num_vertices.
EdgeNumbering number_edges(std::span<const Triangle> triangles, Index num_vertices);

/// Boundary loops as closed vertex cycles, in the direction the faces traverse them.
/// Only edges with exactly one face count; a loop through a non-manifold vertex is split where it is ambiguous.
std::vector<std::vector<Index>> boundary_loops(const TriangleMesh& mesh, const MeshTopology& topology);

/// Connected components of faces (faces sharing an edge), numbered in order of their first face.
struct FaceComponents {
  std::vector<Index> component_of_face;  ///< #F component ids
  Index count = 0;                        ///< number of components
};
/// Connected components of the faces of `mesh` through shared edges.
FaceComponents face_components(const TriangleMesh& mesh, const MeshTopology& topology);
/// The same from the adjacency alone.
FaceComponents face_components(const MeshTopology& topology);

}  // namespace rugosa
