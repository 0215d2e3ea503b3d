// The segmentation pipeline (Roudet, Dupont & Baskurt, SPIE VCIP 2007, sections 3 and 4.2).

#include <rugosa/errors.hpp>
#include <rugosa/segment.hpp>

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

namespace rugosa {
namespace {

bool needs_smooth_analysis(const SegmentOptions& o) {
  auto has = [](const std::vector<Measure>& v) {
    return std::find(v.begin(), v.end(), Measure::NormalRoughness) != v.end();
  };
  return o.classify == Classification::Absolute || o.auto_clusters || has(o.features) || has(o.kept_measures);
}

// Two classes by the absolute scale: 1 where normal_roughness is above the bound. Centroids: the features' means.
Clustering classify_absolute(const std::vector<double>& roughness, const Features& features, double rough_above) {
  Clustering c;
  c.count = 2;
  c.label.resize(roughness.size());
  c.centroid.assign(2, std::vector<double>(features.dimension, 0.0));
  std::size_t members[2] = {0, 0};
  for (Index v = 0; v < roughness.size(); ++v) {
    const int k = roughness[v] > rough_above;
    c.label[v] = k;
    ++members[k];
    for (int d = 0; d < features.dimension; ++d) c.centroid[k][d] += features.row(v)[d];
  }
  for (int k = 0; k < 2; ++k)
    for (double& x : c.centroid[k]) x = members[k] ? x / members[k] : 0.0;
  return c;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// Per-vertex rows of the normalised measures `columns` (indices into r.normalized), each times its weight.
Features feature_rows(const LevelRoughness& r, const std::vector<std::size_t>& columns, std::span<const double> weights) {
  Features f;
  const Index nv = r.normalized.empty() ? 0 : static_cast<Index>(r.normalized[0].size());
  f.dimension = static_cast<int>(columns.size());
  f.values.resize(std::size_t{nv} * columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const double w = weights.empty() ? 1.0 : weights[k];
    for (Index v = 0; v < nv; ++v) f.values[std::size_t{v} * columns.size() + k] = w * r.normalized[columns[k]][v];
  }
  return f;
}
// The absolute scale as a bounded feature for growing and merging: t = r / (r + bound), 1/2 at the bound, the
// same on every mesh and level (min-max scaling would let one outlier decide every distance).
Features absolute_rows(const std::vector<double>& roughness, double bound) {
  Features f;
  f.dimension = 1;
  f.values.resize(roughness.size());
  for (std::size_t v = 0; v < roughness.size(); ++v)
    f.values[v] = roughness[v] + bound > 0 ? roughness[v] / (roughness[v] + bound) : 0.0;
  return f;
}

// The columns of a, then those of b, for each vertex.
Features side_by_side(const Features& a, const Features& b) {
  Features f;
  f.dimension = a.dimension + b.dimension;
  f.values.reserve(a.values.size() + b.values.size());
  for (Index v = 0; v < a.size(); ++v) {
    f.values.insert(f.values.end(), a.row(v).begin(), a.row(v).end());
    f.values.insert(f.values.end(), b.row(v).begin(), b.row(v).end());
  }
  return f;
}

}  // namespace

MergeDescriptor parse_merge_descriptor(const std::string& name) {
  if (name == "roughness") return MergeDescriptor::Roughness;
  if (name == "curvature") return MergeDescriptor::Curvature;
  if (name == "both") return MergeDescriptor::Both;
  throw InvalidArgument("unknown merge descriptor '" + name + "' (roughness, curvature, both)");
}

const char* merge_descriptor_name(MergeDescriptor d) {
  switch (d) {
    case MergeDescriptor::Curvature: return "curvature";
    case MergeDescriptor::Both: return "both";
    case MergeDescriptor::Roughness: break;
  }
  return "roughness";
}

Segmentation segment(const TriangleMesh& mesh, const SegmentOptions& options) {
  if (options.features.empty()) throw InvalidArgument("segmentation needs at least one feature");
  if (options.classify == Classification::Absolute && !(options.rough_above >= 0))
    throw InvalidArgument(fmt::format("the absolute roughness bound must be 0 or more, not {}", options.rough_above));
  if (!options.weights.empty() && options.weights.size() != options.features.size())
    throw InvalidArgument(fmt::format("{} weights for {} features", options.weights.size(), options.features.size()));
  Segmentation s;
  auto t0 = std::chrono::steady_clock::now();
  s.hierarchy = recover_hierarchy(mesh);  // refuses a mesh that is not manifold
  s.seconds_hierarchy = seconds_since(t0);
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.positions[v].allFinite())
      throw MeshError(fmt::format("not a manifold triangle mesh: vertex {} has a non-finite coordinate", v));
  const int J = s.hierarchy.depth();
  if (J == 0) throw NotSemiRegular("0 subdivision levels: " + s.hierarchy.stop_reason);
  RoughnessOptions ropt = options.roughness;
  if (ropt.length_scale <= 0)
    ropt.length_scale = roughness_length_scale(mesh);  // before the work it would waste
  std::vector<int> levels = options.levels;
  if (levels.empty())
    for (int j = 0; j < J; ++j) levels.push_back(j);
  for (int j : levels)
    if (j < 0 || j >= J) throw InvalidArgument(fmt::format("level {}: the analysis levels are 0 to {}", j, J - 1));

  // The finest level's faces are the input's again (documented in segment.hpp); the analysis reads only the
  // coarser levels.
  s.hierarchy.levels[J].triangles = std::vector<Triangle>();
  t0 = std::chrono::steady_clock::now();
  // Without the input in level order (approximations[J]): the levels need only their own approximations.
  WaveletDecomposition d =
      LiftingTransform(s.hierarchy, options.lifting).analyze(level_ordered_positions(s.hierarchy, mesh), false);
  s.seconds_analysis = seconds_since(t0);
  // The absolute roughness compares each level with the smooth surface through the coarser one.
  WaveletDecomposition smooth;
  if (needs_smooth_analysis(options)) {
    smooth = LiftingTransform(s.hierarchy, {.predict = Prediction::Zorin})
                 .analyze(level_ordered_positions(s.hierarchy, mesh), false);
    smooth.approximations = {};  // normal_roughness() reads its details only
    ropt.smooth_analysis = &smooth;
  }
  ropt.keep_edge_values = false;  // only the vertex values make features
  ropt.vertex_rings = false;      // growing and merging need edges and the faces across them

  std::vector<Measure> measures = options.features;
  auto column = [&](Measure m) {  // the place of m in `measures`, added if missing
    const auto it = std::find(measures.begin(), measures.end(), m);
    if (it != measures.end()) return static_cast<std::size_t>(it - measures.begin());
    measures.push_back(m);
    return measures.size() - 1;
  };
  for (Measure m : options.kept_measures) column(m);
  const std::size_t roughness_column = options.classify == Classification::Absolute || options.auto_clusters
                                           ? column(Measure::NormalRoughness)
                                           : measures.size();
  std::vector<std::size_t> feature_columns, merge_columns;
  for (Measure m : options.features) feature_columns.push_back(column(m));
  std::vector<double> merge_weights;
  const bool by_absolute_scale = options.classify == Classification::Absolute;
  // With the absolute scale its own feature stands for the roughness (put beside the curvatures below).
  if (options.merge_descriptor != MergeDescriptor::Curvature && !by_absolute_scale) {
    merge_columns = feature_columns;
    merge_weights = options.weights.empty() ? std::vector<double>(feature_columns.size(), 1.0) : options.weights;
  }
  if (options.merge_descriptor != MergeDescriptor::Roughness)
    for (Measure m : {Measure::KMin, Measure::KMax}) {
      merge_columns.push_back(column(m));
      merge_weights.push_back(1.0);
    }

  for (std::size_t i = 0; i < levels.size(); ++i) {
    const int j = levels[i];
    LevelSegmentation L;
    L.level = j;
    t0 = std::chrono::steady_clock::now();
    MeshTopology topo;  // for growing and merging; not kept (large, rebuilt cheaply)
    {
      // Scoped: the per-edge and normalised values are not needed past the feature rows.
      LevelRoughness r = level_roughness(s.hierarchy, mesh, d, j, measures, ropt);
      if (std::find(levels.begin() + i + 1, levels.end(), j) == levels.end()) {  // the last use of level j
        d.coefficients[j] = std::vector<Vec3>();
        d.approximations[j] = std::vector<Vec3>();
        if (!smooth.coefficients.empty()) smooth.coefficients[j] = std::vector<Vec3>();
      }
      L.mesh = std::move(r.mesh);
      topo = std::move(r.topology);
      L.measures = measures;
      L.measure_values = std::move(r.vertex);
      L.features = by_absolute_scale ? absolute_rows(L.measure_values[roughness_column], options.rough_above)
                            : feature_rows(r, feature_columns, options.weights);
      if (options.merge_descriptor != MergeDescriptor::Roughness) {
        L.merge_features = feature_rows(r, merge_columns, merge_weights);
        if (by_absolute_scale && options.merge_descriptor == MergeDescriptor::Both)
          L.merge_features = side_by_side(L.features, L.merge_features);
      }
    }
    L.seconds_features = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    if (by_absolute_scale) {
      L.clustering = classify_absolute(L.measure_values[roughness_column], L.features, options.rough_above);
    } else {
      KMeansOptions k = options.kmeans;
      if (options.auto_clusters) {
        // One class where nothing is rough on the absolute scale: K-means would still split off a "rougher half".
        const std::vector<double>& absolute = L.measure_values[roughness_column];
        const auto rough = std::count_if(absolute.begin(), absolute.end(), [&](double r) { return r > options.rough_above; });
        L.cluster_choice = choose_cluster_count(L.features, std::max(1, options.kmeans.clusters), options.kmeans.seed);
        int chosen = 1;
        if (rough >= 0.01 * static_cast<double>(absolute.size()) && options.kmeans.clusters >= 2) {
          chosen = 2;
          for (int c = 3; c <= static_cast<int>(L.cluster_choice.bic.size()); ++c)
            if (L.cluster_choice.bic[c - 1] < L.cluster_choice.bic[chosen - 1]) chosen = c;
        }
        L.cluster_choice.clusters = chosen;
        k.clusters = chosen;
      }
      L.clustering = kmeans(L.features, k);
    }
    L.seconds_kmeans = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    L.grown = grow_regions(L.mesh, topo, L.clustering.label, L.features);
    L.seconds_growing = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    L.merged = merge_regions(L.mesh, topo, L.grown,
                             options.merge_descriptor == MergeDescriptor::Roughness ? L.features : L.merge_features,
                             options.merge, L.clustering.label);
    L.seconds_merging = seconds_since(t0);
    s.levels.push_back(std::move(L));
  }
  return s;
}

SegmentOptions paper_segment_options() {
  SegmentOptions o;
  o.classify = Classification::KMeans;
  o.features = {Measure::LogNorm, Measure::AngleHalf};
  o.kmeans.clusters = 2;
  o.roughness.scale = CoefficientScale::Paper;
  o.merge.weigh_by_area = false;
  o.merge.classes_first = false;
  o.merge.min_area_fraction = 0;
  return o;
}

const char* classification_name(Classification c) { return c == Classification::KMeans ? "kmeans" : "absolute"; }

Classification parse_classification(const std::string& name) {
  if (name == "kmeans") return Classification::KMeans;
  if (name == "absolute") return Classification::Absolute;
  throw InvalidArgument("unknown classification '" + name + "' (kmeans or absolute)");
}

std::vector<int> labels_on_input(const Segmentation& s, const LevelSegmentation& L) {
  // Canonical face f of M^J descends from face f >> 2(J - j) of M^j.
  const std::vector<Index>& order = s.hierarchy.face_order;
  const std::vector<int>& region = L.merged.regions.face_region;
  const int shift = 2 * (s.hierarchy.depth() - L.level);
  std::vector<int> labels(order.size());
  for (Index f = 0; f < order.size(); ++f) labels[order[f]] = region[f >> shift];
  return labels;
}

}  // namespace rugosa
