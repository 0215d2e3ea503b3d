#pragma once
/// \file remesh.hpp
/// Semi-regular remeshing of any manifold triangle mesh, so that meshes without subdivision connectivity can be
/// analysed and segmented, and the transfer of face labels between two meshes of the same surface.

#include <rugosa/mesh.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace rugosa {

/// The largest RemeshOptions::max_faces: what hierarchy recovery handles, with room to spare (2^29 faces).
inline constexpr std::size_t kMaxRemeshFaces = std::size_t{1} << 29;

/// Options of remesh().
struct RemeshOptions {
  int levels = 4;              ///< rounds of 1-to-4 subdivision over the base mesh (1..8)
  std::size_t base_faces = 0;  ///< faces of the base mesh; 0: automatic (see max_hausdorff_percent)
  /// With the automatic base size: the base starts at the input's faces / 16 (at least 64; less where max_faces
  /// needs it), and while the two-sided Hausdorff distance exceeds this (in % of the bounding-box diagonal) the
  /// base doubles and the remeshing starts again, at most max_attempts times, up to a quarter of the input's faces
  /// and while the output fits max_faces. 0: one attempt.
  double max_hausdorff_percent = 0.5;
  int max_attempts = 4;
  /// The most faces the output may have (1 to kMaxRemeshFaces): the automatic base is sized to fit it (a large
  /// scan gets a base of max_faces / 4^levels / 1.25 faces, not its faces / 16), and a base_faces that cannot fit
  /// it is refused, as is a base the decimation cannot bring within it (many tiny components), before any
  /// subdivision. Default: 2^23 (8,388,608).
  std::size_t max_faces = std::size_t{1} << 23;
  /// Measure RemeshResult::quality (sampling both surfaces: about a third of the time on large outputs). Without
  /// it the quality stays zero and the automatic base makes one attempt.
  bool measure_quality = true;
  /// Check that the input is a manifold mesh (require_manifold()). false skips it, for a mesh the caller has
  /// checked (the CLI checks it itself, for a message that names the file).
  bool check_manifold = true;
  /// Rounds of unfolding (with measure_quality): while faces are flipped, the input is kept as it is (not
  /// decimated) around the base faces they descend from, and the remeshing starts again with the kept faces
  /// on top of the base size (within max_faces: the rest is decimated further, while the kept faces are at
  /// most half the base); kept regions grow from round to round, and the rounds stop when none grows. The
  /// result with the fewest flipped faces, within max_hausdorff_percent or at most 1.25 times the distance
  /// before the rounds, is kept (RemeshResult::unfolded). Each round costs about one remeshing, and only when
  /// faces are flipped. 0: none.
  int unfold_rounds = 8;
  /// Called with the fraction done of the current attempt, from 0 to 1 (for a progress bar); may be empty.
  std::function<void(double)> progress;
  /// Called when the remeshing starts again (a new attempt or an unfolding round), with why; may be empty.
  std::function<void(const std::string&)> restarted;
};

/// How far a remeshed surface is from the input, by sampling both (vertices, face centroids and edge
/// midpoints; a vertex that no face uses is not part of a surface and is left out).
struct RemeshQuality {
  double diagonal = 0;        ///< of the bounding box of the input's faces
  double max_percent = 0;     ///< two-sided Hausdorff distance, in % of the diagonal
  double rms_percent = 0;     ///< root mean square of the sampled distances, in % of the diagonal
  double input_to_output_max_percent = 0, output_to_input_max_percent = 0;
  std::size_t flipped_faces = 0;     ///< faces whose normal opposes the input's at their nearest point
  std::size_t degenerate_faces = 0;  ///< faces of zero area (relative to the mean face area: below 1e-12)
};

/// The result of remesh().
struct RemeshResult {
  TriangleMesh mesh;  ///< semi-regular: `levels` times 1-to-4 subdivided from `base`
  TriangleMesh base;  ///< the base mesh (its vertices lie on the input surface)
  RemeshQuality quality;
  // Where the new vertices of all levels ended up (each counted once). A placement is given up for the next one
  // when it folds a face (see remesh()).
  std::size_t along_normal = 0;     ///< on the input along the normal (ray casting)
  std::size_t closest_point = 0;    ///< at the closest input point (no ray hit close enough, or the hit folded)
  std::size_t relaxed = 0;          ///< at the input point nearest the centroid of its neighbours
  std::size_t kept_prediction = 0;  ///< at the subdivision prediction, off the surface
  std::size_t midpoint = 0;         ///< at the midpoint of its edge, where even the prediction folded a face
  int attempts = 1;                 ///< remeshings made (more than 1 when the base had to grow)
  int unfolded = 0;                 ///< the unfolding round whose result this is (0: none was kept)
};

/// Remeshes a manifold triangle mesh into a semi-regular one: a base mesh by topology-preserving quadric edge
/// collapse (CGAL's Garland-Heckbert), its vertices moved to the input surface; then, `levels` times, a
/// 1-to-4 split whose new vertices are predicted by Zorin's modified Butterfly and moved onto the input along
/// the normal. Where a face folds (faces away from the input face nearest its centroid, or has no area), its
/// new vertices step back: closest point, relaxed point, prediction (unless the edge midpoint is nearer the
/// input), edge midpoint. Genus, components and boundary loops are kept, the boundary vertices on the input's
/// boundary. With the automatic base size, a base too coarse for the input's thin parts is doubled until the
/// Hausdorff distance meets RemeshOptions::max_hausdorff_percent (the best attempt is returned); then, while
/// faces are flipped, RemeshOptions::unfold_rounds keep the input's own faces in the base where they are.
/// \throw MeshError for a non-manifold or empty mesh, or one whose bounding-box diagonal is outside
/// 2^-200..2^200 (its squared distances would overflow or underflow); InvalidArgument for bad options, and
/// for an output that would pass RemeshOptions::max_faces.
RemeshResult remesh(const TriangleMesh& input, const RemeshOptions& options = {});

/// What remesh() requires of its input, checked alone (for `rugosa check --for remesh`): faces, a manifold mesh,
/// a bounding-box diagonal within 2^-200..2^200. \throw MeshError naming the first problem.
void check_remesh_input(const TriangleMesh& input);

/// The quality of `output` as a remeshing of `input` (see RemeshQuality).
RemeshQuality remesh_quality(const TriangleMesh& input, const TriangleMesh& output);

/// For every face of `to`, the label of the face of `from` nearest to its centroid.
/// \pre from_labels has one entry per face of `from`, which has at least one face.
std::vector<int> transfer_face_labels(const TriangleMesh& from, const std::vector<int>& from_labels,
                                      const TriangleMesh& to);

}  // namespace rugosa
