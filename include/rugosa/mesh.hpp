#pragma once
/// \file mesh.hpp
/// The indexed triangle mesh at the core of rugosa: positions apart from triangles, 32-bit indices.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

namespace rugosa {

/// A 3-D point or vector in double precision.
using Vec3 = Eigen::Vector3d;
/// Index of a vertex, edge or face. 32 bits: meshes up to 4e9 elements.
using Index = std::uint32_t;
/// Marks an absent element (a boundary edge has no second face, ...).
inline constexpr Index kInvalidIndex = std::numeric_limits<Index>::max();
/// Three vertex indices, counter-clockwise seen from outside.
using Triangle = std::array<Index, 3>;

/// An indexed triangle mesh: connectivity (`triangles`) and the position signal on it (`positions`).
/// Nothing else is stored: adjacency lives in MeshTopology, other per-element signals in plain vectors.
struct TriangleMesh {
  std::vector<Vec3> positions;      ///< #V positions
  std::vector<Triangle> triangles;  ///< #F triangles, indices into `positions`

  Index num_vertices() const noexcept { return static_cast<Index>(positions.size()); }
  Index num_faces() const noexcept { return static_cast<Index>(triangles.size()); }
};

/// Axis-aligned bounding box.
struct BoundingBox {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  /// Length of the diagonal (without overflow for coordinates near the double range), 0 for an empty box.
  double diagonal() const noexcept { return (max.array() >= min.array()).all() ? (max - min).stableNorm() : 0.0; }
};

/// Bounding box of all positions (isolated vertices included).
BoundingBox bounding_box(const TriangleMesh& mesh);

/// Area of face `f`.
double face_area(const TriangleMesh& mesh, Index f);

/// Centroid of face `f` (the mean of its corners).
Vec3 face_centroid(const TriangleMesh& mesh, Index f);

/// The centroid of the surface: face centroids weighted by area, summed in face order. `area`, when given,
/// receives the total area; the centroid is zero when that is not positive.
Vec3 surface_centroid(const TriangleMesh& mesh, double* area = nullptr);

/// Unit normal of face `f` (zero for a degenerate face).
Vec3 face_normal(const TriangleMesh& mesh, Index f);

/// Area-weighted vertex normals (unit; zero for a vertex in no face).
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh);

/// The same surface with its vertices and faces in a random order drawn from `seed` (std::mt19937), and each face
/// starting at a random corner (orientation kept), as remeshers may write it: for checking that results do not
/// depend on the order. `new_vertex` / `new_face`, when given, receive the new index of every old vertex / face.
/// \throw InvalidArgument when a face uses a vertex that does not exist.
TriangleMesh shuffled(const TriangleMesh& mesh, std::uint32_t seed, std::vector<Index>* new_vertex = nullptr,
                      std::vector<Index>* new_face = nullptr);

}  // namespace rugosa
