#pragma once
/// \file compare.hpp
/// The Princeton Segmentation Benchmark measures (Chen, Golovinskiy & Funkhouser, "A benchmark for 3D mesh
/// segmentation", SIGGRAPH 2009), to score a segmentation `a` against a reference `b`. Every measure weights faces
/// by their area.

#include <rugosa/mesh.hpp>

#include <cstdint>
#include <vector>

namespace rugosa {

/// The measures; all are 0 for identical partitions (up to label names) except rand_index, which is then 1.
struct SegmentationComparison {
  double rand_index = 1;          ///< fraction of face pairs (area-weighted) on which a and b agree
  double hamming = 0;             ///< (missing_rate + false_alarm_rate) / 2
  double missing_rate = 0;        ///< Rm: area of a's regions outside their best-overlapping b region, over the total
  double false_alarm_rate = 0;    ///< Rf: the same with a and b swapped
  double gce = 0;                 ///< global consistency error (Martin et al. 2001)
  double lce = 0;                 ///< local consistency error
  /// Mean distance from a's region borders to b's plus from b's to a's (along edges), over the mean distance of
  /// the surface to its centroid; 1 by convention when only one of them has borders.
  double cut_discrepancy = 0;
};

/// Compares two per-face labelings of `mesh`. \throw InvalidArgument unless both have one label per face.
SegmentationComparison compare_segmentations(const TriangleMesh& mesh, const std::vector<std::int32_t>& a,
                                             const std::vector<std::int32_t>& b);

}  // namespace rugosa
