#pragma once
/// \file compare.hpp
/// The Princeton Segmentation Benchmark measures (Chen, Golovinskiy & Funkhouser, "A benchmark for 3D mesh
/// segmentation", SIGGRAPH 2009), with the conventions of its evaluator: a segmentation `seg` is scored against a
/// reference `ref`; the Rand index and the consistency errors count faces, the Hamming measures weigh faces by
/// area, and the cut discrepancy pools both directions into one mean over cut vertices.

#include <rugosa/mesh.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace rugosa {

/// How compare_segmentations() weighs faces.
struct CompareOptions {
  /// true: the Rand index, GCE and LCE weigh each face by its area (face pairs by the product of their areas)
  /// instead of counting faces. The Hamming measures weigh by area and the cut discrepancy counts cut vertices
  /// in both modes.
  bool area_weighted = false;
};

/// The measures of `seg` against `ref`. Labels are names only: any integer values, any relabelling gives the same
/// measures. All are 0 for identical partitions except rand_index, which is then 1.
struct SegmentationComparison {
  /// RI = sum over face pairs i < j of [same region in both or different in both] / (N (N - 1) / 2), computed
  /// exactly from integer counts (area-weighted: pairs weighted by area products, a face with itself excluded).
  double rand_index = 1;
  double rand_index_error = 0;          ///< 1 - RI, what the benchmark's plots call "Rand Index"
  double hamming_distance = 0;          ///< (Rm + Rf) / 2
  /// Rm = D_H(seg => ref) / area: over the reference's regions, each one's area outside the seg region that
  /// overlaps it most.
  double hamming_missing_rate = 0;
  double hamming_false_alarm_rate = 0;  ///< Rf = D_H(ref => seg) / area: the same over seg's regions
  /// GCE = min(sum_f E(seg, ref, f), sum_f E(ref, seg, f)) / N with E(S1, S2, f) = |R1(f) \ R2(f)| / |R1(f)|
  /// (Martin et al. 2001), R(f) the region of face f, |.| a face count (area when area-weighted).
  double gce = 0;
  double lce = 0;  ///< LCE = sum_f min(E(seg, ref, f), E(ref, seg, f)) / N
  /// CD = (sum over seg's cut vertices of the distance to ref's nearest cut vertex + the same from ref to seg) /
  /// (|C_seg| + |C_ref|) / avgRadius. Cut vertices: the ends of edges whose faces have different labels, each
  /// counted once; distances: shortest paths along mesh edges; avgRadius: the area-weighted mean distance of face
  /// centroids to the area-weighted centroid. Empty when either side has no cut edge. A cut vertex with no path
  /// to the other side's cuts (another connected component) is left out of the mean.
  std::optional<double> cut_discrepancy;
};

/// Scores `seg` against the reference `ref`, both one label per face of `mesh`.
/// \throw InvalidArgument unless both have one label per face.
SegmentationComparison compare_segmentations(const TriangleMesh& mesh, std::span<const std::int64_t> seg,
                                             std::span<const std::int64_t> ref, const CompareOptions& options = {});
/// The same for 32-bit labels.
SegmentationComparison compare_segmentations(const TriangleMesh& mesh, std::span<const std::int32_t> seg,
                                             std::span<const std::int32_t> ref, const CompareOptions& options = {});

/// The means of several comparisons (one segmentation against the benchmark's several references of a mesh).
struct ComparisonMean {
  SegmentationComparison mean;           ///< each measure's mean; cut_discrepancy over the comparisons that have one
  std::size_t count = 0;                 ///< comparisons averaged
  std::size_t cut_discrepancy_count = 0;  ///< of which with a cut discrepancy
};
/// Averages `comparisons` as the benchmark does. \throw InvalidArgument when it is empty.
ComparisonMean mean_comparison(std::span<const SegmentationComparison> comparisons);

}  // namespace rugosa
