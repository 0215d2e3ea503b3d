#pragma once
/// \file wavelet_io.hpp
/// A wavelet decomposition on disk: a folder that synthesis can turn back into the input mesh, bit for bit.
///
/// Layout of DIR (all PLY binary little endian, coordinates double):
/// - `base.ply`: M^0, vertices in level order (0..V_0-1) and the base triangles in canonical order; together with
///   the level count this fixes the whole hierarchy (every finer level is its 1-to-4 subdivision).
/// - `coefficients-<j>.ply` for j = 0..J-1: `element coefficient E_j` with `property double dx, dy, dz` (the
///   detail of odd vertex V_j + e, for edge e of M^j) and `property uint a, b` (the edge's ends, level-ordered).
/// - `input-order.ply`: `element vertex V` with `property uint rank` (input vertex i is level-ordered vertex
///   rank) and `element face F` with the input triangles in input order and numbering.
/// - `lifting.json`: {"format": "rugosa-wavelets-1", "levels": J, "predict", "update", "order", "normalize"}.

#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/output_folder.hpp>

#include <filesystem>
#include <functional>

namespace rugosa {

/// A decomposition read back from a folder.
struct StoredDecomposition {
  SubdivisionHierarchy hierarchy;  ///< rebuilt from base.ply (vertex_rank from input-order.ply)
  LiftingOptions options;
  WaveletDecomposition decomposition;     ///< base and coefficients (no approximations)
  std::vector<Triangle> input_triangles;  ///< the input's faces, input numbering
};

/// Writes the folder (created if missing). Files are written to a scratch folder first and moved in at the end.
/// \throw OutputError.
void save_decomposition(const std::filesystem::path& dir, const SubdivisionHierarchy& hierarchy,
                        const TriangleMesh& input, const WaveletDecomposition& decomposition,
                        const LiftingOptions& options);

/// Reads a folder written by save_decomposition(). \throw InputError naming the file and the problem.
StoredDecomposition load_decomposition(const std::filesystem::path& dir);

/// The input mesh rebuilt from a stored decomposition (input vertex and face order).
TriangleMesh synthesize_mesh(const StoredDecomposition& stored);

/// The mesh in input order from level-ordered positions of M^J.
TriangleMesh input_order_mesh(const SubdivisionHierarchy& hierarchy, const std::vector<Triangle>& input_triangles,
                              std::span<const Vec3> level_ordered);

}  // namespace rugosa
