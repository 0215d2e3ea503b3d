#pragma once
/// \file segmentation.hpp
/// Roughness segmentation of one level M^j (Roudet et al. 2007, sections 3.3.2-3.3.3, after Lavoue, Dupont &
/// Baskurt 2005): K-means on per-vertex roughness features, region growing from seed triangles, region merging
/// on a region adjacency graph.

#include <rugosa/mesh.hpp>
#include <rugosa/topology.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace rugosa {

/// Per-vertex feature vectors: row v holds the `dimension` features of vertex v.
struct Features {
  std::vector<double> values;  ///< #V x dimension, row major
  int dimension = 0;
  Index size() const noexcept { return dimension ? static_cast<Index>(values.size() / dimension) : 0; }
  std::span<const double> row(Index v) const noexcept { return {values.data() + std::size_t{v} * dimension, std::size_t(dimension)}; }
};

/// Options of kmeans().
struct KMeansOptions {
  int clusters = 2;           ///< K (the paper: 2 separates smooth from rough)
  std::uint64_t seed = 1;     ///< k-means++ seeding
  int max_iterations = 200;
  double merge_distance = 0.1;  ///< clusters whose centroids are closer than this merge (regularisation)
  double min_fraction = 0.01;   ///< clusters holding fewer vertices than this fraction dissolve into the nearest
};

/// A clustering of the vertices.
struct Clustering {
  std::vector<int> label;                    ///< #V cluster ids in 0..count-1, ordered by the first feature's centroid
  std::vector<std::vector<double>> centroid; ///< count centroids
  int count = 0;
  int iterations = 0;
};

/// Deterministic K-means (k-means++ seeding from `seed` over the points in sorted order, so the vertex numbering
/// does not matter; Lloyd iterations until no label changes), then the
/// regularisation: merge clusters closer than merge_distance, dissolve those below min_fraction, re-assign.
/// Clusters are numbered by increasing first feature (so cluster 0 is the smoothest for roughness features).
/// \throw InvalidArgument for clusters < 1 or an empty feature set.
Clustering kmeans(const Features& features, const KMeansOptions& options = {});

/// The number of classes the features support, by the Bayesian information criterion of Gaussian mixtures.
struct ClusterCountChoice {
  int clusters = 1;          ///< the K of least BIC
  std::vector<double> bic;   ///< bic[K-1] for K = 1..max_clusters: -2 ln L + p ln n, p = K (2 d + 1) - 1
};

/// Fits a Gaussian mixture with diagonal covariances for each K in 1..max_clusters (started from kmeans() with
/// `seed`, then EM; variances floored at 1e-4 of the features' own) and picks the K of least BIC (Schwarz 1978): a
/// distribution with one mode gets one class. At most 100,000 vertices take part (every n / 100,000-th in the order
/// kmeans() sorts them, so the vertex numbering does not matter). \throw InvalidArgument for max_clusters < 1 or
/// an empty feature set.
ClusterCountChoice choose_cluster_count(const Features& features, int max_clusters = 3, std::uint64_t seed = 1);

/// Faces labelled by connected regions.
struct Regions {
  std::vector<int> face_region;  ///< #F region ids in 0..count-1, numbered by first face
  int count = 0;
};

/// Region growing: connected sets of seed faces (all three vertices in one cluster) of the same cluster become
/// regions; the other faces are then given, frontier by frontier, to the adjacent region whose mean feature is
/// closest to the face's (the mean of its vertices' features), ties to the larger region. Every face gets a
/// region and every region is edge-connected. A component without any seed face becomes one region.
Regions grow_regions(const TriangleMesh& mesh, const MeshTopology& topology, std::span<const int> vertex_cluster,
                     const Features& features);

/// Options of merge_regions().
struct MergeOptions {
  int target_regions = 10;        ///< stop at this many regions (if the graph allows it)
  double threshold = -1;          ///< stop when the smallest D_ij exceeds this (< 0: no threshold)
  bool automatic_threshold = false;  ///< threshold = median + 2 MAD of the initial D_ij (overrides threshold)
  /// Regions below this fraction of the surface's area merge first (0.5%).
  double min_area_fraction = 0.005;
  /// true: every pair with a region under min_area_fraction merges before any other pair, whatever the target
  /// count and the threshold, so that no speck is left (the result may have fewer regions than asked:
  /// MergeResult::below_target says how many fewer). false: such pairs only get D_ij x 1e-5 (rugosa 0.1).
  bool small_regions_first = true;
  /// true: D_ij also weighs the pair's areas, x A_i A_j / ((A_i + A_j) A) with A the surface's area (Ward's increase
  /// of the within-region spread), so that of two equally distinct neighbours the smaller one merges first and a
  /// region holding half the surface is not swallowed to reach the count. false: the paper's D_ij (Lavoue et al.).
  bool weigh_by_area = true;
  /// true (with vertex clusters given to merge_regions()): two regions of different classes (each region's class:
  /// the cluster of most of its faces' corners, by area) merge only once no two neighbours of one class are left,
  /// so the count is reached by joining pieces of a class before crossing a class boundary. false: the paper.
  bool classes_first = true;
};

/// Two regions that share edges (a < b) and how many edges they share.
struct RegionBorder {
  int a = 0, b = 0;
  Index edges = 0;
  bool operator==(const RegionBorder&) const = default;
};

/// The borders between the regions of `regions`, sorted by (a, b): what region_colors() needs of the adjacency.
std::vector<RegionBorder> region_borders(const MeshTopology& topology, const Regions& regions);

/// Result of merge_regions().
struct MergeResult {
  Regions regions;
  double threshold_used = -1;  ///< the threshold in force (automatic or given), -1 if none
  int merges = 0;
  int small_merges = 0;  ///< merges of a region under MergeOptions::min_area_fraction
  int below_target = 0;  ///< of these, merges past the target count: regions fewer than asked for that reason
  std::vector<RegionBorder> borders;  ///< region_borders() of `regions`
};

/// Region merging on the region adjacency graph, smallest D_ij first (a priority queue with lazy deletion):
/// D_ij = (||C_i - C_j||^2 + 1e-10) x min(P_i, P_j) / P_ij, with C the area-weighted mean feature of a region, P
/// its perimeter, P_ij the common border length (times the area weight of MergeOptions::weigh_by_area). Pairs with a region of area under A_min merge first, each small
/// region into its neighbour of least D_ij, until none is left; then pairs of one class before pairs of two
/// (MergeOptions::classes_first). The smaller region merges into the larger, and the result keeps the larger's
/// class. Stops at target_regions, or when the smallest D_ij exceeds the threshold.
/// `vertex_cluster` (optional): the vertices' classes (0, 1, ...), for MergeOptions::classes_first.
/// \throw InvalidArgument when `vertex_cluster` is neither empty nor one class of 0 or more per vertex.
MergeResult merge_regions(const TriangleMesh& mesh, const MeshTopology& topology, const Regions& regions,
                          const Features& features, const MergeOptions& options = {},
                          std::span<const int> vertex_cluster = {});

/// Colours for regions from a seeded palette of 20: distinct for up to 20 regions, and adjacent regions always
/// differ while the palette allows.
std::vector<std::array<std::uint8_t, 3>> region_colors(const MeshTopology& topology, const Regions& regions,
                                                       std::uint64_t seed = 1);
/// The same colours from the regions' borders (region_borders()) and their count, without the adjacency.
/// \throw InvalidArgument for a border outside [0, region_count) or not with a < b.
std::vector<std::array<std::uint8_t, 3>> region_colors(std::span<const RegionBorder> borders, int region_count,
                                                       std::uint64_t seed = 1);

}  // namespace rugosa
