#pragma once
/// \file segment.hpp
/// The whole pipeline on one mesh: hierarchy, lifting analysis, roughness features, K-means, region growing and
/// merging, for every analysis level, with the labels carried to the input mesh through the face hierarchy.

#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/segmentation.hpp>

#include <string>
#include <vector>

namespace rugosa {

/// What region merging compares between two regions (the descriptor term of D_ij).
enum class MergeDescriptor {
  Roughness,  ///< the classes' features: K-means's, or the absolute scale's t (the paper's announced improvement;
              ///< default)
  Curvature,  ///< Lavoue et al. 2005: the principal curvatures kmin and kmax, normalised per level
  Both,       ///< the roughness features and the two curvatures side by side
};

/// "roughness", "curvature" or "both". \throw InvalidArgument for another name.
MergeDescriptor parse_merge_descriptor(const std::string& name);
/// The name parse_merge_descriptor() reads.
const char* merge_descriptor_name(MergeDescriptor d);

/// How segment() classes the vertices before growing regions.
enum class Classification {
  KMeans,    ///< K-means on the features, normalised per level (the paper): classes relative to each mesh
  Absolute,  ///< rough where normal_roughness() exceeds SegmentOptions::rough_above: the same scale on every mesh
             ///< (default)
};

/// "kmeans" or "absolute". \throw InvalidArgument for another name.
Classification parse_classification(const std::string& name);
/// The name parse_classification() reads.
const char* classification_name(Classification c);

/// Options of segment().
struct SegmentOptions {
  LiftingOptions lifting;  ///< default: midpoint, no update (the paper's choice)
  /// Per-vertex features for K-means, normalised per level; default: the paper's log-norm and polar angle.
  std::vector<Measure> features = {Measure::LogNorm, Measure::AngleHalf};
  std::vector<double> weights;  ///< one per feature (default 1 each)
  KMeansOptions kmeans;
  /// true: the number of K-means classes of each level comes from the data, up to kmeans.clusters: 1 where the
  /// absolute scale finds nothing rough (under 1% of the vertices above rough_above), else the K from 2 of least
  /// BIC of a Gaussian mixture of the features (choose_cluster_count(); LevelSegmentation::cluster_choice).
  /// false: kmeans.clusters.
  bool auto_clusters = false;
  MergeOptions merge;
  MergeDescriptor merge_descriptor = MergeDescriptor::Roughness;
  RoughnessOptions roughness;
  std::vector<int> levels;  ///< analysis levels to segment (default: all, 0..J-1)
  Classification classify = Classification::Absolute;
  /// With Classification::Absolute: a vertex is rough (class 1) where its normal_roughness r is above this, smooth
  /// (class 0) elsewhere, and growing and merging compare t = r / (r + rough_above) instead of the features.
  /// 0.03: normal details beyond the smooth surface of 3% of the local edge length on most of a vertex's edges
  /// (chosen on meshes with a known rough region: docs/benchmarks.md, "Roughness against a known truth").
  double rough_above = 0.03;
  /// Measures kept per level besides the features, for pictures and the report (LevelSegmentation::measures).
  std::vector<Measure> kept_measures = {Measure::Norm, Measure::LogNorm, Measure::AngleHalf, Measure::AngleFull};
};

/// The segmentation of one level M^j.
struct LevelSegmentation {
  int level = 0;
  TriangleMesh mesh;                 ///< M^j (level-ordered vertices, canonical faces); build_topology(mesh) for
                                     ///< its adjacency (not kept: about 70 bytes per face)
  Features features;                 ///< the weighted, normalised features of M^j's vertices
  Features merge_features;           ///< what merging compared (SegmentOptions::merge_descriptor)
  std::vector<Measure> measures;     ///< the features, then the other kept measures
  std::vector<std::vector<double>> measure_values;  ///< [measure][v]: raw per-vertex values on M^j
  Clustering clustering;
  ClusterCountChoice cluster_choice;  ///< with SegmentOptions::auto_clusters: the BIC of each K and the K chosen
  Regions grown;                     ///< after region growing
  MergeResult merged;                ///< after merging: the final regions
  double seconds_features = 0, seconds_kmeans = 0, seconds_growing = 0, seconds_merging = 0;
};

/// The pipeline's result.
struct Segmentation {
  /// The recovered hierarchy, without the faces of its finest level: levels[J].triangles is left empty (they are
  /// the input's faces, in the order face_order gives; 12 bytes per input face that the pipeline does not need).
  SubdivisionHierarchy hierarchy;
  std::vector<LevelSegmentation> levels;
  double seconds_hierarchy = 0, seconds_analysis = 0;
};

/// The paper's pipeline (Roudet et al. 2007): K-means with K = 2 on log_norm and angle_half normalised per level,
/// the coefficients over the input's mean edge length (CoefficientScale::Paper), Lavoue's D_ij without the area
/// weight or the class order, and no minimum region area. The defaults of SegmentOptions are rugosa's instead:
/// the absolute scale, local coefficient scaling, Ward-weighted merging by class, regions of at least 0.5%.
SegmentOptions paper_segment_options();

/// Runs the pipeline. \throw NotSemiRegular when the mesh has no subdivision level; MeshError when it is not
/// a manifold triangle mesh (the message of validate()) or has no length scale for the measures
/// (roughness_length_scale()); InvalidArgument for bad options.
Segmentation segment(const TriangleMesh& mesh, const SegmentOptions& options = {});

/// The final region of every input face at level L of s, in input face order: each input face takes the region of
/// its ancestor in M^j, through the face hierarchy. Made on demand (one label per input face and level would
/// otherwise be kept for every level: 4 bytes per input face each).
std::vector<int> labels_on_input(const Segmentation& s, const LevelSegmentation& L);

}  // namespace rugosa
