#pragma once
/// \file remesh.hpp
/// Semi-regular remeshing of any manifold triangle mesh, so that meshes without subdivision connectivity can be
/// analysed and segmented, and the transfer of face labels between two meshes of the same surface.

#include <rugosa/lifting.hpp>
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
  /// Rounds of 1-to-4 subdivision over the base mesh (1..8); 0: automatic, the most (up to 4) that leave the base
  /// at least kMinAutomaticBaseFaces faces for the requested output size.
  int levels = 0;
  /// Faces of the base mesh, met whatever the distance to the input; 0: automatic, `faces` / 4^levels, where the
  /// decimation stops where it would take the base farther than half of max_hausdorff_percent from the input
  /// (it keeps thin parts and tips), and the levels are then fewer.
  std::size_t base_faces = 0;
  /// Faces the output should have (about: the base comes within a few percent of its size); 0: as many as the
  /// input. Ignored when base_faces is given.
  std::size_t faces = 0;
  /// With the automatic base size and levels: while the two-sided Hausdorff distance exceeds this (in % of the bounding-box
  /// diagonal), the remeshing starts again with one level fewer over a base four times as fine (the same output
  /// size), at most max_attempts times and down to one level. 0: one attempt.
  double max_hausdorff_percent = 0.5;
  int max_attempts = 4;
  /// The most faces the output may have (1 to kMaxRemeshFaces): a request beyond it is refused before any work,
  /// as is a base the decimation cannot bring within it (many tiny components). Default: 2^23 (8,388,608).
  std::size_t max_faces = std::size_t{1} << 23;
  /// Measure RemeshResult::quality (sampling both surfaces: about a third of the time on large outputs). Without
  /// it the quality stays zero and the automatic base makes one attempt.
  bool measure_quality = true;
  /// Check that the input is a manifold mesh (require_manifold()) without far outliers (far_outliers()). false
  /// skips both, for a mesh the caller has checked (the CLI checks them itself, for messages that name the file).
  bool check_manifold = true;
  /// Rounds of unfolding (with measure_quality): while faces are flipped, the input is kept as it is (not
  /// decimated) around the base faces they descend from, and the remeshing starts again with the kept faces
  /// on top of the base size; the result with the fewest flipped faces, within max_hausdorff_percent or at most
  /// 1.25 times the distance before the rounds, is kept (RemeshResult::unfolded). The kept regions are not
  /// semi-regular at the input's scale (their triangles are the input's), so this is off by default. 0: none.
  int unfold_rounds = 0;
  /// How a new vertex is predicted before it moves along the normal onto the input. The analysis with the same
  /// prediction (and Update::None) then finds coefficients along the normal: Midpoint, rugosa's default analysis;
  /// Zorin (modified Butterfly), the paper's normal meshes.
  Prediction predict = Prediction::Midpoint;
  /// Called with the fraction done of the current attempt, from 0 to 1 (for a progress bar); may be empty.
  std::function<void(double)> progress;
  /// Called when the remeshing starts again (a new attempt or an unfolding round), with why; may be empty.
  std::function<void(const std::string&)> restarted;
};

/// The fewest base faces RemeshOptions::levels = 0 leaves: coarser bases span thin parts with faces far from the
/// surface, and their normals fold more often.
inline constexpr std::size_t kMinAutomaticBaseFaces = 256;

/// The targets a remeshing is checked against (RemeshResult::missed_targets()).
struct RemeshTargets {
  double max_percent = 0.5;        ///< two-sided Hausdorff distance, % of the diagonal
  double rms_percent = 0.05;       ///< its root mean square, % of the diagonal
  double edge_length_ratio = 2.5;  ///< RemeshQuality::edge_length_ratio
  double tangential_percent = 5;   ///< RemeshResult::tangential_percent
  std::size_t faces = 0;           ///< the output's size asked for: 0.5x to 2x of it (0: no size target)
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
  /// How uniform the output's sampling is: the 95th over the 5th percentile of its vertices' local edge length
  /// (the mean length of the edges at a vertex). 1 for a perfectly even mesh.
  double edge_length_ratio = 0;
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
  int levels = 0;                   ///< rounds of subdivision over `base`
  /// The tangential share of the details: over every new vertex, the sum of the lengths of its offset from the
  /// prediction across its edge's normal (the mean of its faces' unit normals), over the sum of the offsets'
  /// lengths, in %. The analysis with RemeshOptions::predict finds these offsets as its coefficients.
  double tangential_percent = 0;
  /// The targets this result misses, each as a short sentence (empty: all met). Hausdorff and flipped faces only
  /// when the quality was measured.
  std::vector<std::string> missed_targets(const RemeshTargets& targets = {}) const;
};

/// Remeshes a manifold triangle mesh into a semi-regular one of about the input's size: a base mesh of even,
/// well-shaped triangles (topology-preserving shortest-edge collapse, then tangential relaxation and valence
/// flips, its vertices on the input); then, `levels` times, a 1-to-4 split whose new vertices are predicted by
/// RemeshOptions::predict and moved onto the input along the normal. Where a face folds (faces away from the input face nearest its centroid, or has no area), its
/// new vertices step back: closest point, relaxed point, prediction (unless the edge midpoint is nearer the
/// input), edge midpoint. Genus, components and boundary loops are kept, the boundary vertices on the input's
/// boundary. With the automatic base size, a base too coarse for the input's thin parts is made four times
/// finer, one level fewer, until the Hausdorff distance meets RemeshOptions::max_hausdorff_percent (the best
/// attempt is returned). A base the decimation cannot bring down to its size (many handles or components)
/// gets fewer levels, so that the output stays within twice the requested size where one level allows.
/// \throw MeshError for a non-manifold or empty mesh, one with far outliers (far_outliers()), or one whose
/// bounding-box diagonal is outside 2^-200..2^200 (its squared distances would overflow or underflow);
/// InvalidArgument for bad options, and for an output that would pass RemeshOptions::max_faces.
RemeshResult remesh(const TriangleMesh& input, const RemeshOptions& options = {});

/// What remesh() requires of its input, checked alone (for `rugosa check --for remesh`): faces, a manifold mesh,
/// no far outliers, a bounding-box diagonal within 2^-200..2^200. \throw MeshError naming the first problem.
void check_remesh_input(const TriangleMesh& input);

/// RemeshResult::tangential_percent of any semi-regular mesh (through its recovered hierarchy; 0 without levels).
/// \throw MeshError where recover_hierarchy() does.
double tangential_percent(const TriangleMesh& mesh, Prediction predict = Prediction::Midpoint);

/// The vertices used by faces that lie far outside the rest of the mesh: more than 100 times the diagonal of the
/// box of the other vertices (the box from the 1st to the 99th percentile of each coordinate, widened by the
/// faces' reach) away from it. A stray vertex at 1e30, a far-away speck of faces or a spike; never a part of the
/// surface's own shape, however thin. In increasing order.
std::vector<Index> far_outliers(const TriangleMesh& mesh);

/// `mesh` without the faces that use any of `vertices` (and without the vertices no face uses any more).
TriangleMesh without_vertices(const TriangleMesh& mesh, const std::vector<Index>& vertices);

/// The quality of `output` as a remeshing of `input` (see RemeshQuality).
RemeshQuality remesh_quality(const TriangleMesh& input, const TriangleMesh& output);

/// For every face of `to`, the label of the face of `from` nearest to its centroid.
/// \pre from_labels has one entry per face of `from`, which has at least one face.
std::vector<int> transfer_face_labels(const TriangleMesh& from, const std::vector<int>& from_labels,
                                      const TriangleMesh& to);

}  // namespace rugosa
