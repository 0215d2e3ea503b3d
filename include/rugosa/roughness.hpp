#pragma once
/// \file roughness.hpp
/// Roughness measures on every level M^j of a wavelet analysis (Roudet et al. 2007, section 3.3.1), next to the
/// curvature-based measures they are compared with.
///
/// Wavelet measures live on the edges of M^j (one coefficient gamma_e per edge):
/// - norm        ||gamma_e|| / l, with l the mean edge length of the input mesh M^J (mean_half_edge_length();
///               scale-invariant); by default (CoefficientScale::Local) gamma_e is first rescaled to the level's
///               mean edge length, so that the sampling density does not show in the measure;
/// - log_norm    ln(1 + s ||gamma_e|| / l), s = the stretch factor (default 5, the paper's "x5");
/// - angle_full  the polar angle between gamma_e and the normal n_e of M^j at the edge (the normalised sum of
///               its two face normals), in [0, pi]: outward details near 0, inward near pi;
/// - angle_half  the same folded to [0, pi/2] (direction-blind).
/// Per vertex, a measure is the mean over the vertex's edges in M^j. Comparison measures on M^j: kmin, kmax
/// (Cohen-Steiner & Morvan curvature tensors), curvature_deviation (Lavoue's local standard deviation of
/// curvature), smoothing_difference (angle between the normals of M^j and of a Laplacian-smoothed copy).
/// Finally every measure is normalised per level to [0, 1] by min-max scaling (normalize_min_max()).

#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/mesh.hpp>
#include <rugosa/topology.hpp>

#include <span>
#include <string>
#include <vector>

namespace rugosa {

/// The measures rugosa computes, by their file and CLI names.
enum class Measure {
  Norm, LogNorm, AngleHalf, AngleFull, KMin, KMax, CurvatureDeviation, SmoothingDifference,
  NormalRoughness  ///< absolute: see normal_roughness()
};

/// "norm", "log_norm", "angle_half", "angle_full", "kmin", "kmax", "curvature_deviation", "smoothing_difference",
/// "normal_roughness".
const char* measure_name(Measure m);
/// \throw InvalidArgument for an unknown name.
Measure parse_measure(const std::string& name);
/// All measures, in the order above.
std::vector<Measure> all_measures();
/// True for the four measures made from wavelet coefficients.
bool is_wavelet_measure(Measure m);

/// The four wavelet measures on the edges of M^j.
struct WaveletEdgeMeasures {
  std::vector<double> norm, log_norm, angle_half, angle_full;  ///< #E_j each
};

/// Wavelet measures of level j. `level` is M^j (positions of its vertices), `coefficients` its #E_j details
/// (edge e of build_topology(level)), `length_scale` the l above, `stretch` the s above. A coefficient shorter
/// than 1e-12 l has no direction: both its angles are 0. log_norm and the angles are within a few ulp of what
/// libm's log1p and atan2 give (rugosa computes them itself, vectorised; the same bits on every x86-64).
/// `only`: the measures to make (the others are left empty; measures that are not wavelet measures are ignored);
/// empty: all four.
/// \throw InvalidArgument for a coefficient count that is not the edge count, or l <= 0.
WaveletEdgeMeasures wavelet_edge_measures(const TriangleMesh& level, const MeshTopology& topology,
                                          std::span<const Vec3> coefficients, double length_scale,
                                          double stretch = 5.0, std::span<const Measure> only = {});

/// The absolute roughness of level j, per vertex: the median over the vertex's edges e (the lower middle value for
/// an even count) of |d_e . n_e| / l_e, with d_e the detail of a modified-Butterfly (Zorin) analysis at e (`smooth_details`: how
/// far M^{j+1}'s new vertex lies from the smooth surface through M^j, which a smooth surface makes small at any
/// curvature), n_e the normal of M^j at the edge and l_e the edge's length in M^j. Dimensionless, without any
/// per-mesh scaling: 0.1 means normal details of a tenth of the local edge length, on any mesh and at any level.
/// The median, not the mean: a smooth vertex beside a rough region has a few edges whose stencils reach into it,
/// and they should not make it rough (the rough class would grow by a ring at every level).
/// \throw InvalidArgument when `smooth_details` does not have one detail per edge.
std::vector<double> normal_roughness(const TriangleMesh& level, const MeshTopology& topology,
                                     std::span<const Vec3> smooth_details);

/// Mean over each vertex's edges of a per-edge value (0 for a vertex without edges).
/// \throw InvalidArgument when `edge_values` does not have one value per edge.
std::vector<double> edge_to_vertex_mean(const MeshTopology& topology, std::span<const double> edge_values);

/// The same for several per-edge value lists at once: one pass over the edges for every two lists, on two
/// threads. Each mean has the same bits as edge_to_vertex_mean() of its list.
/// \throw InvalidArgument when a value list does not have one value per edge.
std::vector<std::vector<double>> edge_to_vertex_means(const MeshTopology& topology,
                                                      std::span<const std::span<const double>> edge_values);

/// How much a per-vertex measure follows the sampling: the Pearson correlation between `vertex_values` and the log
/// of each vertex's mean edge length, over the vertices with edges; 0 when either has no spread. Near 0 on a smooth
/// surface for a measure independent of the local triangle size.
/// \throw InvalidArgument when there is not one value per vertex.
double edge_length_correlation(const TriangleMesh& level, const MeshTopology& topology,
                               std::span<const double> vertex_values);

/// Min-max scaling to [0, 1]; all zeros when the values are constant, or nearly: spread over at most 1e-9 of
/// max(1, |min|, |max|) (the measures are dimensionless), so that a measure that says nothing (the polar angle of
/// details along the normal, rounding apart) is not stretched into noise.
std::vector<double> normalize_min_max(std::span<const double> values);

/// normalize_min_max() of each list (one thread per half of the lists, for large lists).
std::vector<std::vector<double>> normalize_each_min_max(std::span<const std::vector<double>> lists);

/// Options of curvature_tensors().
struct CurvatureOptions {
  /// Radius of the geodesic ball, in units of the mesh's mean edge length; 0 uses the 1-ring.
  double radius = 3.0;
};

/// Principal curvatures and directions per vertex.
struct CurvatureTensors {
  std::vector<double> kmin, kmax;      ///< kmin <= kmax; positive where convex (outward normals)
  std::vector<Vec3> dir_min, dir_max;  ///< unit principal directions
};

/// Curvature tensors after Cohen-Steiner & Morvan (2003): T(v) = 1/|B| sum_e beta(e) |e cap B| e e^T over the
/// edges in a neighbourhood B of v (beta the signed dihedral angle); the eigenvector closest to the vertex normal
/// is dropped, and the other two eigenvalues are the principal curvatures, with swapped directions.
/// \pre manifold mesh.
CurvatureTensors curvature_tensors(const TriangleMesh& mesh, const MeshTopology& topology,
                                   const CurvatureOptions& options = {});

/// Options of curvature_deviation(): Lavoue's MSDM parameters, as fractions of the mesh size (MSDM's largest
/// bounding-box side, here the diameter 2 max |x - centroid| so that rotations change nothing).
struct DeviationOptions {
  double window = 0.015;       ///< radius h of the window
  double gaussian = 0.008;     ///< sigma of the Gaussian weights
  double min_edges = 3.0;      ///< the window is at least this many mean edge lengths (coarse levels)
};

/// Lavoue's roughness: for each vertex, the Gaussian-weighted standard deviation of the mean curvature
/// C = (|kmin| + |kmax|) / 2 x maxdim over the vertices within the window (MSDM, SPIE 2006).
std::vector<double> curvature_deviation(const TriangleMesh& mesh, const MeshTopology& topology,
                                        const CurvatureTensors& curvature, const DeviationOptions& options = {});

/// Options of smoothing_difference().
struct SmoothingOptions {
  int iterations = 10;  ///< Laplacian (umbrella) iterations
  double step = 0.5;    ///< lambda of x <- x + lambda (mean of neighbours - x)
};

/// Angle (radians) between the area-weighted vertex normals of the mesh and of a Laplacian-smoothed copy.
std::vector<double> smoothing_difference(const TriangleMesh& mesh, const MeshTopology& topology,
                                         const SmoothingOptions& options = {});

/// Mean length of the faces' edges, each face counting its three (an interior edge counts twice, a boundary
/// edge once): the mean edge length of a closed mesh, in one pass without adjacency (two threads for large
/// meshes; the sum in a fixed order, so the same bits on any machine).
double mean_half_edge_length(const TriangleMesh& mesh);

/// mean_half_edge_length(mesh) as the l of the measures, checked: the measures multiply up to four lengths,
/// so l must lie between 2^-200 and 2^200 (about 6e-61 and 1.6e60). \throw MeshError otherwise (also when
/// every edge has zero length: the vertices of each face coincide).
double roughness_length_scale(const TriangleMesh& mesh);

/// How level_roughness() scales the wavelet coefficients before the norm measures.
enum class CoefficientScale {
  /// Each coefficient times (lbar_j / l_e)^2, with l_e its own edge's length in M^j and lbar_j the level's mean
  /// edge length: on a smooth surface a detail grows as the square of its edge (the sagitta k l^2 / 8), so this
  /// takes the sampling density out of the measures; on an even mesh it changes nothing.
  Local,
  Paper,  ///< the paper's: the coefficients as they are, over the input's mean edge length alone
};

/// "local" or "paper". \throw InvalidArgument for another name.
CoefficientScale parse_coefficient_scale(const std::string& name);
const char* coefficient_scale_name(CoefficientScale s);

/// The coefficients of level j scaled by CoefficientScale::Local: each times (lbar_j / l_e)^2, with l_e clamped
/// to at least 1e-3 lbar_j (a degenerate edge). Angles do not change (a positive factor).
/// \throw InvalidArgument when there is not one coefficient per edge.
std::vector<Vec3> locally_scaled_coefficients(const TriangleMesh& level, const MeshTopology& topology,
                                              std::span<const Vec3> coefficients);

/// Options of level_roughness().
struct RoughnessOptions {
  CoefficientScale scale = CoefficientScale::Local;  ///< of the norm measures (norm, log_norm)
  double stretch = 5.0;       ///< the log_norm stretch factor
  double length_scale = 0.0;  ///< the l of the norm measures; 0: roughness_length_scale(input)
  /// For normal_roughness: a modified-Butterfly (Prediction::Zorin, no update) analysis of the same mesh and
  /// hierarchy, made once for every level; null: level_roughness() makes one when it needs it.
  const WaveletDecomposition* smooth_analysis = nullptr;
  /// false: LevelRoughness::edge is left empty, its values freed as soon as the vertex means are made (8 bytes per
  /// edge and wavelet measure less at the peak).
  bool keep_edge_values = true;
  /// false: LevelRoughness::topology comes without its vertex rings (MeshTopology::has_vertex_rings()) when only
  /// wavelet measures are asked for, which do not need them (8 bytes a face and 8 an edge less).
  bool vertex_rings = true;
  CurvatureOptions curvature;
  DeviationOptions deviation;
  SmoothingOptions smoothing;
};

/// Every requested measure on level j (0 <= j < J) of an analysis.
struct LevelRoughness {
  int level = 0;
  TriangleMesh mesh;                           ///< M^j (level-ordered vertices)
  MeshTopology topology;                       ///< its adjacency
  std::vector<Measure> measures;
  std::vector<std::vector<double>> edge;       ///< [measure][e] for wavelet measures (empty for the others, and for
                                               ///< all when RoughnessOptions::keep_edge_values is false)
  std::vector<std::vector<double>> vertex;     ///< [measure][v], raw per-vertex values
  std::vector<std::vector<double>> normalized; ///< [measure][v] in [0, 1]
};

/// Computes the measures of level j from an analysis of the mesh `input` (input order) with hierarchy h.
/// \throw InvalidArgument for a level outside 0..J-1.
LevelRoughness level_roughness(const SubdivisionHierarchy& h, const TriangleMesh& input,
                               const WaveletDecomposition& decomposition, int j,
                               const std::vector<Measure>& measures, const RoughnessOptions& options = {});

}  // namespace rugosa
