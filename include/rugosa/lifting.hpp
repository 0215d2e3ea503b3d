#pragma once
/// \file lifting.hpp
/// Lifting-scheme wavelet analysis and synthesis of semi-regular meshes (Roudet et al. 2007, section 3):
/// split (the hierarchy's even and odd vertices), predict (P), optional update (U), and back: bit for bit,
/// but for coordinates that no double coefficient can give back (LiftingTransform::analyze()).
///
/// Analysis from M^{j+1} to M^j, order predict-then-update (pu):
///   gamma_m = x_m - P_m(x_even)                    for every odd vertex m (one per edge of M^j)
///   lambda_v = x_v + sum_m s_{v,m} gamma_m          for the two ends v of each edge (0-ring update)
/// Order update-then-predict (up): lambda_v = (x_v + sum_m s_{v,m} x_m) / (1 + sum_m s_{v,m}), then
///   gamma_m = x_m - P_m(lambda). Synthesis runs the same steps backwards with opposite signs.

#include <rugosa/hierarchy.hpp>
#include <rugosa/mesh.hpp>

#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace rugosa {

/// Prediction operators P.
enum class Prediction {
  Midpoint,   ///< (a0 + a1) / 2
  Butterfly,  ///< Dyn, Levin & Gregory 1990: 8 points, the same stencil at every vertex (a 1/2, b 1/8, c -1/16)
  Zorin,      ///< Zorin, Schroeder & Sweldens 1996: 1-ring masks at extraordinary vertices (valence 3, 4, >= 5)
  /// rugosa's smaller-stencil variant: at an extraordinary vertex of valence k, 4 points (the edge's two faces)
  /// with linear precision in Zorin's characteristic map: v (1 + cos(2pi/k))/4, w 1/2 - cos(2pi/k)/4, b 1/8 each;
  /// elsewhere the 8-point Butterfly
  Compact,
};
/// Update operators U (0-ring: only the two ends of each edge are touched).
enum class Update {
  None,          ///< lazy: coarse vertices keep their positions
  Mean,          ///< preserves the integral-weighted mean (Schroeder & Sweldens 1995): s = I_{j+1,m} / (2 I_{j,v})
  LeastSquares,  ///< 0-disk least squares under Lounsbery's inner product; derived for midpoint prediction only
};
/// Order of the lifting steps in analysis.
enum class LiftingOrder { PredictUpdate, UpdatePredict };

/// Parses "midpoint", "butterfly", "zorin", "compact". \throw InvalidArgument.
Prediction parse_prediction(const std::string& name);
/// Parses "none", "mean", "lsq". \throw InvalidArgument.
Update parse_update(const std::string& name);
/// Parses "pu", "up". \throw InvalidArgument.
LiftingOrder parse_order(const std::string& name);
const char* to_string(Prediction p);
const char* to_string(Update u);
const char* to_string(LiftingOrder o);

/// Options of the lifting transform.
struct LiftingOptions {
  Prediction predict = Prediction::Midpoint;  ///< the paper's choice for its results
  Update update = Update::None;               ///< the paper found U changes little
  LiftingOrder order = LiftingOrder::PredictUpdate;
  /// Stores the coefficients of level j multiplied by 2^-(J-1-j), the L2 scale of a level-j wavelet relative to
  /// the finest one (the N step; a power of two, so reconstruction stays exact). Off by default: roughness
  /// measures are normalised per level anyway.
  bool normalize = false;
  int threads = 2;         ///< threads for the prediction loops; results do not depend on it
};

/// One weighted sum of even vertices: the prediction of one odd vertex. Weights sum to 1.
struct Stencil {
  std::vector<Index> vertices;  ///< level-ordered ids (< V_j)
  std::vector<double> weights;
};

/// A wavelet decomposition: the base positions, one 3-D coefficient per edge of every coarser level, and the
/// approximation positions of every level.
struct WaveletDecomposition {
  std::vector<Vec3> base;                             ///< V_0 positions of M^0
  std::vector<std::vector<Vec3>> coefficients;        ///< [j][e]: detail of odd vertex V_j + e, for j = 0..J-1
  std::vector<std::vector<Vec3>> approximations;      ///< [j]: the V_j positions of M^j, j = 0..J (J: the input)
};

/// The transform for one hierarchy and one set of options: stencils and update weights are computed once, then
/// analyze() and synthesize() can run many times. Positions are in the hierarchy's level order.
class LiftingTransform {
 public:
  /// \throw InvalidArgument for Update::LeastSquares with a prediction other than Midpoint.
  LiftingTransform(const SubdivisionHierarchy& hierarchy, const LiftingOptions& options = {});

  /// Decomposes the level-ordered positions of M^J (size V_J). synthesize() gives each coordinate x_m back
  /// bit for bit when x_m - P_m is a double (always when P_m / 2 <= x_m <= 2 P_m); otherwise no coefficient
  /// can, and it gives the nearest it can, fl(fl(x_m - P_m) + P_m). Without update, the analysis predicts
  /// each level from the vertices as synthesis rebuilds them, so such a coordinate changes nothing else. With
  /// an update, each update is chosen (within a few units in the last place) so that synthesis undoes it
  /// exactly where a double can; the analysis runs from fine to coarse then, so a coordinate that cannot be
  /// rebuilt moves the finer ones.
  WaveletDecomposition analyze(std::span<const Vec3> positions) const;
  /// The same, transforming `positions` in place (pass an rvalue to save a copy of the input). With
  /// `keep_input` false, approximations[J] (the input itself, the largest of them) is left empty.
  WaveletDecomposition analyze(std::vector<Vec3> positions, bool keep_input = true) const;
  /// Rebuilds the level-ordered positions of M^J from `base` and `coefficients` (approximations are ignored).
  std::vector<Vec3> synthesize(const WaveletDecomposition& decomposition) const;

  int depth() const noexcept { return static_cast<int>(levels_.size()); }
  /// The prediction stencil of odd vertex V_j + e (for tests and inspection).
  Stencil stencil(int j, Index e) const;
  /// Update weights: s for (edge e of level j, end k) with k = 0, 1 the ends levels[j].edges[e][k].
  double update_weight(int j, Index e, int k) const { return levels_[j].update[2 * e + k]; }
  /// Scaling-function integrals I_{j,v} used by Update::Mean (combinatorial measure: 1 per vertex of M^J).
  const std::vector<double>& integrals(int j) const { return levels_[j].integral; }
  const LiftingOptions& options() const noexcept { return options_; }

 private:
  struct Level {
    Index num_even = 0, num_odd = 0;
    std::vector<std::array<Index, 2>> edges;
    std::vector<Index> offsets;      // CSR of stencils, one per odd vertex
    std::vector<Index> vertices;
    std::vector<double> weights;
    std::vector<double> update;      // 2 per edge
    std::vector<double> integral;    // I_{j,v}, V_j entries (Update::Mean)
    std::vector<double> update_total;  // 1 + S_v, V_j entries (with an update, order UpdatePredict)
  };
  void predict(const Level& level, std::span<Vec3> x, double sign) const;
  void predict_closed_loop(const Level& level, std::span<Vec3> x, double scale, std::span<Vec3> coefficients,
                           std::array<std::vector<std::pair<Index, Vec3>>, 2>& replaced) const;
  LiftingOptions options_;
  std::vector<Level> levels_;  // levels_[j]: M^j -> M^{j+1}
};

/// One-off analysis of a mesh in input order, through its recovered hierarchy.
WaveletDecomposition analyze(const SubdivisionHierarchy& hierarchy, const TriangleMesh& mesh,
                             const LiftingOptions& options = {});

/// Rebuilds a hierarchy from its base mesh alone (the canonical numbering makes every level a function of the
/// base): what synthesis needs when it reads a decomposition from files. vertex_order and face_order are identity.
SubdivisionHierarchy hierarchy_from_base(const std::vector<Triangle>& base_triangles, Index base_vertices, int levels);

}  // namespace rugosa
