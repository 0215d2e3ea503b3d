#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/segment.hpp>
#include <rugosa/segmentation.hpp>
#include <rugosa/subdivision.hpp>

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <numeric>
#include <random>
#include <set>

using namespace rugosa;

namespace {

Features features_of(const std::vector<std::vector<double>>& rows) {
  Features f;
  f.dimension = static_cast<int>(rows[0].size());
  for (const auto& r : rows) f.values.insert(f.values.end(), r.begin(), r.end());
  return f;
}

// Rand index of two labelings of the same elements: the fraction of pairs on which they agree.
double rand_index(const std::vector<int>& a, const std::vector<int>& b) {
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> ca, cb;
  for (std::size_t i = 0; i < a.size(); ++i) ++joint[{a[i], b[i]}], ++ca[a[i]], ++cb[b[i]];
  auto pairs = [](double n) { return n * (n - 1) / 2; };
  double sj = 0, sa = 0, sb = 0;
  for (auto& [k, n] : joint) sj += pairs(n);
  for (auto& [k, n] : ca) sa += pairs(n);
  for (auto& [k, n] : cb) sb += pairs(n);
  const double total = pairs(static_cast<double>(a.size()));
  return (total + 2 * sj - sa - sb) / total;
}

bool regions_connected(const TriangleMesh& m, const Regions& r) {
  const MeshTopology t = build_topology(m);
  std::vector<bool> seen(m.num_faces(), false);
  std::set<int> started;
  for (Index s = 0; s < m.num_faces(); ++s) {
    if (seen[s]) continue;
    if (!started.insert(r.face_region[s]).second) return false;  // a second piece of one region
    std::vector<Index> stack = {s};
    seen[s] = true;
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const Index g = t.neighbor_face(f, k);
        if (g != kInvalidIndex && !seen[g] && r.face_region[g] == r.face_region[f]) seen[g] = true, stack.push_back(g);
      }
    }
  }
  return static_cast<int>(started.size()) == r.count;
}

}  // namespace

TEST(KMeans, TwoBlobsAndRegularisation) {
  const Features f = features_of({{0.0, 0.1}, {0.1, 0.0}, {0.05, 0.05}, {0.9, 1.0}, {1.0, 0.9}, {0.95, 0.95}});
  const Clustering c = kmeans(f, {.clusters = 2});
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.label, (std::vector<int>{0, 0, 0, 1, 1, 1}));  // numbered by the first feature
  EXPECT_NEAR(c.centroid[1][0], 0.95, 1e-12);
  // Three clusters asked on two blobs: the regularisation merges the two that land in one blob.
  const Clustering three = kmeans(f, {.clusters = 3, .merge_distance = 0.3});
  EXPECT_EQ(three.count, 2);
  // More clusters than distinct points, and one point.
  EXPECT_EQ(kmeans(features_of({{1.0}, {1.0}, {1.0}}), {.clusters = 2}).count, 1);
  EXPECT_EQ(kmeans(features_of({{0.5}}), {.clusters = 4}).count, 1);
  EXPECT_THROW(kmeans(f, {.clusters = 0}), InvalidArgument);
  // Deterministic.
  EXPECT_EQ(kmeans(f, {.clusters = 2, .seed = 9}).label, kmeans(f, {.clusters = 2, .seed = 9}).label);
}

TEST(KMeans, SeedingDoesNotDependOnTheRowOrder) {
  // Enough rows for the bucketed sort of the seeding, with ties on the first feature (and whole rows), a value
  // far from the others (most buckets empty), and four clusters.
  std::vector<std::vector<double>> rows;
  std::uint64_t state = 7;
  for (int i = 0; i < 3000; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double x = static_cast<double>((state >> 33) % 40) / 40.0, y = static_cast<double>((state >> 20) % 997) / 997.0;
    rows.push_back({i % 7 == 0 ? 0.25 : x, y});
  }
  rows.push_back({50.0, 0.5});
  std::vector<std::vector<double>> reversed(rows.rbegin(), rows.rend());
  for (int seed : {1, 2, 3}) {
    const Clustering a = kmeans(features_of(rows), {.clusters = 4, .seed = static_cast<std::uint64_t>(seed), .min_fraction = 0});
    const Clustering b = kmeans(features_of(reversed), {.clusters = 4, .seed = static_cast<std::uint64_t>(seed), .min_fraction = 0});
    ASSERT_EQ(a.count, b.count);
    for (int c = 0; c < a.count; ++c)  // sums over the rows in another order: equal up to rounding
      for (int k = 0; k < 2; ++k) EXPECT_NEAR(a.centroid[c][k], b.centroid[c][k], 1e-12);
    ASSERT_EQ(a.label.size(), b.label.size());
    for (std::size_t v = 0; v < a.label.size(); ++v) EXPECT_EQ(a.label[v], b.label[a.label.size() - 1 - v]);
  }
}

TEST(KMeans, SkewedAndTiedValuesDoNotDependOnTheRowOrder) {
  // Values the seeding's sort must split level after level: most rows within a tiny interval next to a few
  // far ones (geometric steps, so that each level of intervals splits off little), many exact ties of the
  // first two features with a third that differs, and rows equal everywhere.
  std::vector<std::vector<double>> rows;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 4000; ++i) {
    std::vector<double> r;
    switch (i % 4) {
      case 0:
        r = {1e-9 * u(rng), u(rng), 0.0};
        break;
      case 1:
        r = {std::ldexp(1.0, -(i % 60)), 0.5, u(rng)};
        break;
      case 2:
        r = {0.125, 0.25, std::floor(4 * u(rng))};
        break;
      default:
        r = {0.75, 0.75, 0.75};
        break;
    }
    rows.push_back(r);
  }
  std::vector<std::size_t> perm(rows.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<std::vector<double>> shuffled;
  for (std::size_t i : perm) shuffled.push_back(rows[i]);
  for (int clusters : {2, 3, 5}) {
    const KMeansOptions o{.clusters = clusters, .seed = 4, .merge_distance = 0, .min_fraction = 0};
    const Clustering a = kmeans(features_of(rows), o), b = kmeans(features_of(shuffled), o);
    ASSERT_EQ(a.count, b.count) << clusters;
    for (std::size_t i = 0; i < perm.size(); ++i)
      ASSERT_EQ(b.label[i], a.label[perm[i]]) << clusters << " " << i;
    for (int c = 0; c < a.count; ++c)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.centroid[c][k], b.centroid[c][k], 1e-12);
  }
}

TEST(RegionGrowing, EveryFaceLabelledAndRegionsConnected) {
  TriangleMesh m = test::tetrahedron();
  for (int i = 0; i < 3; ++i) m = subdivide_midpoint(m);
  const MeshTopology t = build_topology(m);
  // Cluster by the sign of x: two seed areas, mixed faces in between.
  std::vector<int> cluster(m.num_vertices());
  Features f;
  f.dimension = 1;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    cluster[v] = m.positions[v].x() > 0 ? 1 : 0;
    f.values.push_back(cluster[v]);
  }
  const Regions r = grow_regions(m, t, cluster, f);
  for (int l : r.face_region) EXPECT_GE(l, 0);
  EXPECT_TRUE(regions_connected(m, r));
  EXPECT_EQ(r.count, 2);
  // One cluster only: one region.
  const std::vector<int> one(m.num_vertices(), 0);
  EXPECT_EQ(grow_regions(m, t, one, f).count, 1);
}

TEST(RegionGrowing, StripesOfOneClusterAreSeparateRegionsNumberedByFirstFace) {
  // Columns of vertices in bands of four, the bands' clusters 0, 1, 0, 1, 0: five stripes of seed faces (two
  // of them of cluster 1), each its own region though three share a cluster; the faces between bands are
  // mixed.
  const TriangleMesh m = test::grid(19);
  const MeshTopology t = build_topology(m);
  std::vector<int> cluster(m.num_vertices());
  Features f;
  f.dimension = 1;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    cluster[v] = static_cast<int>(m.positions[v].x()) / 4 % 2;
    f.values.push_back(cluster[v]);
  }
  const Regions r = grow_regions(m, t, cluster, f);
  EXPECT_EQ(r.count, 5);
  EXPECT_TRUE(regions_connected(m, r));
  int next = 0;  // numbered by first face: each new label is the next number
  for (int l : r.face_region) {
    ASSERT_LE(l, next);
    if (l == next) ++next;
  }
  EXPECT_EQ(next, 5);
  // Faces in another order: the same partition.
  TriangleMesh reversed = m;
  std::reverse(reversed.triangles.begin(), reversed.triangles.end());
  const Regions b = grow_regions(reversed, build_topology(reversed), cluster, f);
  ASSERT_EQ(b.count, r.count);
  std::vector<int> reversed_back(b.face_region.rbegin(), b.face_region.rend());
  EXPECT_DOUBLE_EQ(rand_index(r.face_region, reversed_back), 1.0);
}

TEST(RegionGrowing, AThirdFaceOnAnEdgeJoinsTheRegionOfTheEdgesFirstFace) {
  // Two triangles on edge 0-1, then a third one on the same edge: all seed faces of one cluster, one region.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshTopology t = build_topology(m);
  ASSERT_EQ(t.extra_edge_faces.size(), 1u);
  Features f;
  f.dimension = 1;
  f.values.assign(m.num_vertices(), 0.0);
  const std::vector<int> one(m.num_vertices(), 0);
  const Regions r = grow_regions(m, t, one, f);
  EXPECT_EQ(r.count, 1);
  EXPECT_EQ(r.face_region, (std::vector<int>{0, 0, 0}));
}

// A tetrahedron subdivided three times (256 faces), every face its own region, one feature: coordinate `axis`.
struct SingletonRegions {
  TriangleMesh m;
  MeshTopology t;
  Regions start;
  Features f;
  explicit SingletonRegions(int axis) : m(test::tetrahedron()) {
    for (int i = 0; i < 3; ++i) m = subdivide_midpoint(m);
    t = build_topology(m);
    start.count = static_cast<int>(m.num_faces());
    start.face_region.resize(m.num_faces());
    std::iota(start.face_region.begin(), start.face_region.end(), 0);
    f.dimension = 1;
    for (Index v = 0; v < m.num_vertices(); ++v) f.values.push_back(m.positions[v][axis]);
  }
};

TEST(RegionMerging, MeetsTheTargetExactlyAndKeepsRegionsConnected) {
  const SingletonRegions s(1);
  const auto& [m, t, start, f] = s;
  // Singletons are each 1/256 of the area: with no minimum area they merge down to the target exactly.
  for (int target : {1, 5, 17, 100}) {
    const MergeResult r = merge_regions(m, t, start, f, {.target_regions = target, .min_area_fraction = 0});
    EXPECT_EQ(r.regions.count, target);
    EXPECT_EQ(r.merges, static_cast<int>(m.num_faces()) - target);
    EXPECT_EQ(r.small_merges, 0);
    EXPECT_TRUE(regions_connected(m, r.regions));
  }
  const MergeResult none = merge_regions(m, t, start, f, {.target_regions = 1, .threshold = 0.0, .min_area_fraction = 0});
  EXPECT_EQ(none.regions.count, start.count);  // every D_ij exceeds a zero threshold
  const MergeResult automatic =
      merge_regions(m, t, start, f, {.target_regions = 1, .automatic_threshold = true, .min_area_fraction = 0});
  EXPECT_GT(automatic.threshold_used, 0.0);
  EXPECT_GT(automatic.regions.count, 1);
}

// Regions under the minimum area merge first, whatever the target and the threshold: no specks are left, and a
// target the data cannot give is not met.
TEST(RegionMerging, SmallRegionsMergeFirstAndNoSpecksAreLeft) {
  const SingletonRegions s(1);
  const auto& [m, t, start, f] = s;
  auto areas = [&](const Regions& r) {
    std::vector<double> a(r.count, 0.0);
    double total = 0;
    for (Index face = 0; face < m.num_faces(); ++face) a[r.face_region[face]] += face_area(m, face), total += face_area(m, face);
    for (double& x : a) x /= total;
    return a;
  };
  // 256 singletons of 0.39% each, a minimum of 1%: all merge until every region holds at least 1%.
  const MergeResult r = merge_regions(m, t, start, f, {.target_regions = 100, .threshold = 0.0, .min_area_fraction = 0.01});
  EXPECT_LE(r.regions.count, 100);
  EXPECT_GT(r.below_target, 0);
  EXPECT_EQ(r.small_merges, r.merges);
  for (double a : areas(r.regions)) EXPECT_GE(a, 0.01);
  EXPECT_TRUE(regions_connected(m, r.regions));

  // Two halves (by the sign of x) and three single faces of a very different feature inside them: asked for two
  // regions, the specks go into the halves they sit in.
  Regions two;
  two.face_region.resize(m.num_faces());
  Features g;
  g.dimension = 1;
  g.values.assign(m.num_vertices(), 0.0);
  for (Index face = 0; face < m.num_faces(); ++face) {
    const Triangle& tri = m.triangles[face];
    two.face_region[face] = (m.positions[tri[0]] + m.positions[tri[1]] + m.positions[tri[2]]).x() > 0;
  }
  two.count = 2;
  const std::vector<Index> specks = {5, 77, 200};
  for (std::size_t k = 0; k < specks.size(); ++k) {
    two.face_region[specks[k]] = 2 + static_cast<int>(k);
    for (Index v : m.triangles[specks[k]]) g.values[v] = 1.0;
  }
  two.count = 5;
  const MergeResult halves = merge_regions(m, t, two, g, {.target_regions = 2});
  EXPECT_EQ(halves.regions.count, 2);
  EXPECT_EQ(halves.small_merges, 3);
  EXPECT_EQ(halves.below_target, 0);
  for (double a : areas(halves.regions)) EXPECT_GT(a, 0.4);
}

TEST(RegionColors, DistinctUpToTwentyRegionsAndAdjacentRegionsAlwaysDiffer) {
  const SingletonRegions s(0);
  const auto& [m, t, start, f] = s;
  for (int target : {2, 10, 20, 60}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      const MergeResult merged = merge_regions(m, t, start, f, {.target_regions = target});
      const Regions& r = merged.regions;
      const auto colors = region_colors(t, r, seed);
      EXPECT_EQ(merged.borders, region_borders(t, r));
      EXPECT_EQ(region_colors(merged.borders, r.count, seed), colors);  // the same colours without the adjacency
      ASSERT_EQ(static_cast<int>(colors.size()), r.count);
      const std::set<std::array<std::uint8_t, 3>> distinct(colors.begin(), colors.end());
      if (target <= 20) {
        EXPECT_EQ(static_cast<int>(distinct.size()), target) << "seed " << seed;
      }
      for (Index e = 0; e < t.num_edges(); ++e) {
        const Index g = t.edge_faces[e][1];
        const int a = r.face_region[t.edge_faces[e][0]], b = r.face_region[g];
        if (a != b) {
          EXPECT_NE(colors[a], colors[b]) << "regions " << a << " and " << b;
        }
      }
    }
  }
}

TEST(RegionColors, BordersCountTheSharedEdges) {
  const TriangleMesh tet = test::tetrahedron();
  const MeshTopology t = build_topology(tet);
  Regions singletons;
  singletons.count = 4;
  singletons.face_region = {0, 1, 2, 3};
  const std::vector<RegionBorder> all = region_borders(t, singletons);
  ASSERT_EQ(all.size(), 6u);  // every two faces of a tetrahedron share one edge
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_LT(all[i].a, all[i].b);
    EXPECT_EQ(all[i].edges, 1u);
    if (i > 0) {
      EXPECT_TRUE(std::pair(all[i - 1].a, all[i - 1].b) < std::pair(all[i].a, all[i].b));
    }
  }
  Regions halves;
  halves.count = 2;
  halves.face_region = {0, 0, 1, 1};
  EXPECT_EQ(region_borders(t, halves), (std::vector<RegionBorder>{{0, 1, 4}}));  // two faces x two faces: 4 edges
  Regions one;
  one.count = 1;
  one.face_region = {0, 0, 0, 0};
  EXPECT_TRUE(region_borders(t, one).empty());
  const std::vector<RegionBorder> bad = {{1, 0, 1}}, outside = {{0, 4, 1}};
  EXPECT_THROW(region_colors(bad, 2), InvalidArgument);
  EXPECT_THROW(region_colors(outside, 4), InvalidArgument);
}

TEST(Segment, ExamplesSeparateRoughFromSmooth) {
  for (const SegmentOptions& options : {paper_segment_options(), SegmentOptions{}})
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    SCOPED_TRACE(options.classify == Classification::Absolute ? "rugosa's defaults" : "the paper's pipeline");
    const Example ex = make_example(shape, {.levels = 5, .seed = 11});
    const Segmentation s = segment(ex.mesh, options);
    ASSERT_EQ(s.levels.size(), 5u);
    std::vector<double> area(ex.mesh.num_faces());
    double total = 0;
    for (Index f = 0; f < ex.mesh.num_faces(); ++f) total += (area[f] = face_area(ex.mesh, f));
    for (const LevelSegmentation& L : s.levels) {
      if (L.mesh.num_vertices() < 100) continue;  // as for the measures: too coarse to outline a region
      // K = 2 classification carried to the input: a face of M^j is rough if most of its vertices are.
      const int J = s.hierarchy.depth();
      double agree = 0;
      for (Index f = 0; f < ex.mesh.num_faces(); ++f) {
        const Triangle& t = L.mesh.triangles[f >> (2 * (J - L.level))];
        const int votes = L.clustering.label[t[0]] + L.clustering.label[t[1]] + L.clustering.label[t[2]];
        if ((votes >= 2 ? 1 : 0) == ex.face_truth[s.hierarchy.face_order[f]]) agree += area[s.hierarchy.face_order[f]];
      }
      // The absolute scale has a fixed bound, so at coarse levels, where one ring of faces is a large share of the
      // surface, the truth's border costs it more than K-means, which sets its bound between the classes.
      const bool finest = L.level == static_cast<int>(s.levels.size()) - 1;
      const double least = options.classify == Classification::KMeans || finest ? 0.95 : 0.85;
      EXPECT_GE(agree / total, least) << "shape " << int(shape) << " level " << L.level;
      // Each final region lies at least 95% (by area) on one side of the truth, on levels fine enough for the
      // truth's border (drawn on the input) to cut few of their faces.
      if (L.mesh.num_faces() < 1000) continue;
      const std::vector<int> on_input = labels_on_input(s, L);
      ASSERT_EQ(on_input.size(), ex.mesh.num_faces());
      std::map<int, std::pair<double, double>> sides;
      for (Index f = 0; f < ex.mesh.num_faces(); ++f) {
        auto& p = sides[on_input[f]];
        (ex.face_truth[f] ? p.second : p.first) += area[f];
      }
      for (const auto& [label, p] : sides)
        EXPECT_GE(std::max(p.first, p.second) / (p.first + p.second), least)
            << "shape " << int(shape) << " level " << L.level << " region " << label;
      for (int l : on_input) EXPECT_GE(l, 0);
      EXPECT_TRUE(regions_connected(L.mesh, L.merged.regions));
    }
  }
}

TEST(Segment, ShufflingAndRigidMotionGiveTheSamePartition) {
  const Example ex = make_example(ExampleShape::Torus, {.levels = 4, .seed = 3});
  const Segmentation a = segment(ex.mesh, {.merge = {.target_regions = 4}});
  std::vector<Index> vperm, fperm;
  TriangleMesh other = shuffled(ex.mesh, 21, &vperm, &fperm);
  for (Vec3& p : other.positions) p = Vec3(-p.y(), p.x(), p.z()) * 2.5 + Vec3(1, 2, 3);
  const Segmentation b = segment(other, {.merge = {.target_regions = 4}});
  ASSERT_EQ(a.levels.size(), b.levels.size());
  for (std::size_t l = 0; l < a.levels.size(); ++l) {
    const std::vector<int> in_a = labels_on_input(a, a.levels[l]), in_b = labels_on_input(b, b.levels[l]);
    std::vector<int> mapped(ex.mesh.num_faces());
    for (Index f = 0; f < ex.mesh.num_faces(); ++f) mapped[f] = in_b[fperm[f]];
    EXPECT_DOUBLE_EQ(rand_index(in_a, mapped), 1.0) << "level " << l;
  }
}

TEST(Segment, DegenerateRequests) {
  const Example ex = make_example(ExampleShape::Sphere, {.levels = 3});
  EXPECT_THROW(segment(test::tetrahedron(), {}), NotSemiRegular);  // no subdivision level
  TriangleMesh nan = ex.mesh;
  nan.positions[5].z() = std::nan("");
  try {
    segment(nan, {});
    ADD_FAILURE() << "a NaN coordinate was accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(std::string(e.what()), "not a manifold triangle mesh: vertex 5 has a non-finite coordinate");
  }
  EXPECT_THROW(segment(ex.mesh, {.levels = {3}}), InvalidArgument);  // the input level has no coefficients
  EXPECT_THROW(segment(ex.mesh, {.features = {}}), InvalidArgument);
  const Segmentation one = segment(ex.mesh, {.merge = {.target_regions = 1}});
  for (const auto& L : one.levels) EXPECT_EQ(L.merged.regions.count, 1);
  const Segmentation k1 = segment(ex.mesh, {.kmeans = {.clusters = 1}, .classify = Classification::KMeans});
  for (const auto& L : k1.levels) EXPECT_EQ(L.clustering.count, 1);
  const Segmentation many = segment(ex.mesh, {.kmeans = {.clusters = 50}, .classify = Classification::KMeans});  // K above what the data holds
  for (const auto& L : many.levels) EXPECT_LE(L.clustering.count, 50);
}

// Semi-regular meshes damaged at random (a face flipped, removed, duplicated or rewired, a vertex moved onto
// another, made NaN or left isolated, faces shuffled, the mesh shrunk to nothing) through the whole pipeline,
// with random lifting options: each either segments, every input face labelled at every level, or fails with
// one of rugosa's errors. Never a crash or another exception (the suite also runs under AddressSanitizer).
TEST(Segment, DamagedMeshesSegmentOrFailWithRugosasErrors) {
  std::vector<TriangleMesh> seeds;
  for (const std::string& name : example_shape_names())
    for (int levels : {1, 2, 3})
      seeds.push_back(make_example(parse_example_shape(name), {.levels = levels}).mesh);
  std::mt19937_64 rng(20261221);
  std::size_t segmented = 0, refused = 0;
  for (int it = 0; it < 400; ++it) {
    TriangleMesh m = seeds[rng() % seeds.size()];
    for (int k = 0, edits = 1 + static_cast<int>(rng() % 3); k < edits && m.num_faces() > 0; ++k) {
      const std::size_t f = rng() % m.num_faces(), nv = m.num_vertices();
      switch (rng() % 9) {
        case 0:
          std::swap(m.triangles[f][0], m.triangles[f][1]);
          break;
        case 1:
          m.triangles.erase(m.triangles.begin() + static_cast<std::ptrdiff_t>(f));
          break;
        case 2:
          m.triangles.push_back(m.triangles[f]);
          break;
        case 3:
          m.triangles[f][rng() % 3] = static_cast<Index>(rng() % nv);
          break;
        case 4:
          m.positions[rng() % nv].x() = std::nan("");
          break;
        case 5:
          m.positions[rng() % nv] = m.positions[rng() % nv];
          break;
        case 6:
          m.positions.push_back({1, 2, 3});
          break;
        case 7:
          std::shuffle(m.triangles.begin(), m.triangles.end(), rng);
          break;
        default:
          for (Vec3& p : m.positions) p *= 1e-300;
          break;
      }
    }
    SegmentOptions o;
    o.lifting.predict = static_cast<Prediction>(rng() % 4);
    o.lifting.update = o.lifting.predict == Prediction::Midpoint ? static_cast<Update>(rng() % 3)
                                                                 : static_cast<Update>(rng() % 2);
    o.lifting.order = static_cast<LiftingOrder>(rng() % 2);
    try {
      const Segmentation s = segment(m, o);
      for (const LevelSegmentation& L : s.levels) {
        const std::vector<int> labels = labels_on_input(s, L);
        ASSERT_EQ(labels.size(), m.num_faces());
        for (int label : labels)
          ASSERT_TRUE(label >= 0 && label < L.merged.regions.count) << "mutation " << it;
      }
      ++segmented;
    } catch (const Error&) {
      ++refused;
    }
  }
  EXPECT_GT(segmented, 20u);
  EXPECT_GT(refused, 100u);
}

TEST(Segment, MergeDescriptorChoosesWhatMergingCompares) {
  const Example ex = make_example(ExampleShape::Torus, {.levels = 4, .seed = 3});
  // With the absolute scale, "both" puts its one feature beside the two curvatures.
  const Segmentation absolute = segment(ex.mesh, {.merge_descriptor = MergeDescriptor::Both});
  for (const LevelSegmentation& L : absolute.levels) {
    ASSERT_EQ(L.features.dimension, 1);
    ASSERT_EQ(L.merge_features.dimension, 3);
    for (Index v = 0; v < L.mesh.num_vertices(); ++v) EXPECT_EQ(L.merge_features.row(v)[0], L.features.row(v)[0]);
  }
  // K = 4 grows enough regions (up to about a hundred) for the descriptor to matter.
  const KMeansOptions km = {.clusters = 4};
  const MergeOptions merge = {.target_regions = 3};
  constexpr Classification kmeans = Classification::KMeans;
  const Segmentation rough = segment(ex.mesh, {.kmeans = km, .merge = merge, .classify = kmeans});
  const Segmentation curv = segment(
      ex.mesh, {.kmeans = km, .merge = merge, .merge_descriptor = MergeDescriptor::Curvature, .classify = kmeans});
  const Segmentation both =
      segment(ex.mesh, {.kmeans = km, .merge = merge, .merge_descriptor = MergeDescriptor::Both, .classify = kmeans});
  ASSERT_EQ(rough.levels.size(), curv.levels.size());
  bool some_level_differs = false;
  for (std::size_t l = 0; l < rough.levels.size(); ++l) {
    const LevelSegmentation &R = rough.levels[l], &C = curv.levels[l], &B = both.levels[l];
    EXPECT_EQ(R.merge_features.dimension, 0);  // roughness merging compares the K-means features themselves
    ASSERT_EQ(C.merge_features.dimension, 2);
    ASSERT_EQ(B.merge_features.dimension, R.features.dimension + 2);
    // Curvature columns: kmin and kmax normalised to [0, 1] on the level, as every measure.
    for (int c = 0; c < 2; ++c) {
      const Measure m = c == 0 ? Measure::KMin : Measure::KMax;
      const auto at = std::find(C.measures.begin(), C.measures.end(), m);
      ASSERT_NE(at, C.measures.end());
      const std::vector<double> expected = normalize_min_max(C.measure_values[at - C.measures.begin()]);
      for (Index v = 0; v < C.mesh.num_vertices(); ++v) {
        EXPECT_DOUBLE_EQ(C.merge_features.row(v)[c], expected[v]);
        EXPECT_DOUBLE_EQ(B.merge_features.row(v)[R.features.dimension + c], expected[v]);
      }
    }
    for (Index v = 0; v < R.mesh.num_vertices(); ++v)
      for (int k = 0; k < R.features.dimension; ++k) EXPECT_DOUBLE_EQ(B.merge_features.row(v)[k], R.features.row(v)[k]);
    // The descriptor only changes merging: classification and growing are the same.
    EXPECT_EQ(R.grown.face_region, C.grown.face_region);
    EXPECT_EQ(C.merged.regions.count, std::min(3, C.grown.count));
    const std::vector<int> r_on_input = labels_on_input(rough, R), c_on_input = labels_on_input(curv, C);
    for (int label : c_on_input) EXPECT_GE(label, 0);
    EXPECT_TRUE(regions_connected(C.mesh, C.merged.regions));
    some_level_differs |= rand_index(r_on_input, c_on_input) < 1.0;
  }
  EXPECT_TRUE(some_level_differs) << "curvature merging gave the roughness partition on every level";
  EXPECT_EQ(parse_merge_descriptor("both"), MergeDescriptor::Both);
  EXPECT_STREQ(merge_descriptor_name(MergeDescriptor::Curvature), "curvature");
  EXPECT_THROW(parse_merge_descriptor("area"), InvalidArgument);
}

namespace {
// The share of a level's area in faces with at least two corners in the roughest class.
double rough_area(const LevelSegmentation& L) {
  double total = 0, rough = 0;
  for (Index f = 0; f < L.mesh.num_faces(); ++f) {
    int corners = 0;
    for (Index v : L.mesh.triangles[f]) corners += L.clustering.label[v] == L.clustering.count - 1;
    total += face_area(L.mesh, f);
    if (corners >= 2) rough += face_area(L.mesh, f);
  }
  return rough / total;
}
}  // namespace

// Classes on the absolute scale: a smooth mesh has (almost) nothing rough, and more noise never means less rough
// area, at every level of at least 100 vertices (see Roughness.NormalRoughnessIsAbsolute for coarser ones).
TEST(Segment, AbsoluteClassesMeanTheSameOnEveryMesh) {
  const SegmentOptions absolute = {.merge = {.target_regions = 2}, .classify = Classification::Absolute};
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    std::vector<double> previous;
    for (double roughness : {0.0, 0.1, 0.2, 0.4, 0.8}) {
      const Example ex = make_example(shape, {.levels = 4, .seed = 5, .roughness = roughness});
      const Segmentation s = segment(ex.mesh, absolute);
      std::vector<double> areas;
      for (const LevelSegmentation& L : s.levels) {
        ASSERT_EQ(L.clustering.count, 2);
        if (L.mesh.num_vertices() < 100) continue;
        areas.push_back(rough_area(L));
        if (roughness == 0) {
          EXPECT_LE(areas.back(), 0.05) << int(shape) << " level " << L.level;
        }
      }
      for (std::size_t j = 0; j < previous.size(); ++j)
        EXPECT_GE(areas[j] + 1e-12, previous[j]) << int(shape) << " roughness " << roughness << " level " << j;
      previous = areas;
    }
  }
  EXPECT_THROW(segment(make_example(ExampleShape::Sphere, {.levels = 2}).mesh,
                       {.classify = Classification::Absolute, .rough_above = -1}),
               InvalidArgument);
  EXPECT_EQ(parse_classification("absolute"), Classification::Absolute);
  EXPECT_THROW(parse_classification("gmm"), InvalidArgument);
}

// The BIC of Gaussian mixtures finds the number of well-separated blobs; segment() with auto_clusters gives a
// smooth mesh one class (one region per component) and a rough one more, at every level of 100 vertices or more.
TEST(Segment, ClusterCountFromTheData) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.03);
  for (int blobs : {1, 2, 3}) {
    Features f;
    f.dimension = 2;
    for (int i = 0; i < 3000; ++i) {
      const int b = i % blobs;
      f.values.push_back(0.2 + 0.3 * b + noise(rng));
      f.values.push_back(0.5 - 0.2 * b + noise(rng));
    }
    const ClusterCountChoice c = choose_cluster_count(f, 3);
    EXPECT_EQ(c.clusters, blobs);
    ASSERT_EQ(c.bic.size(), 3u);
  }
  EXPECT_THROW(choose_cluster_count(Features{}, 3), InvalidArgument);

  const SegmentOptions automatic = {.kmeans = {.clusters = 3}, .auto_clusters = true, .classify = Classification::KMeans};
  const Segmentation smooth = segment(make_example(ExampleShape::Torus, {.levels = 4, .roughness = 0}).mesh, automatic);
  for (const LevelSegmentation& L : smooth.levels) {
    if (L.mesh.num_vertices() < 100) continue;  // the torus's 32-vertex base: see Roughness.NormalRoughnessIsAbsolute
    EXPECT_EQ(L.cluster_choice.clusters, 1) << L.level;
    EXPECT_EQ(L.clustering.count, 1) << L.level;
    EXPECT_EQ(L.merged.regions.count, 1) << L.level;
  }
  const Segmentation rough = segment(make_example(ExampleShape::Torus, {.levels = 4, .roughness = 0.5}).mesh, automatic);
  for (const LevelSegmentation& L : rough.levels) {
    if (L.mesh.num_vertices() >= 100) {
      EXPECT_GE(L.cluster_choice.clusters, 2) << L.level;
    }
  }
}

namespace {
// A 6 x 6 grid cut into three regions by the centres of its faces, with per-vertex features and classes given by
// position: what merge_regions() is shown below.
struct ThreeRegions {
  TriangleMesh mesh = test::grid(6);
  MeshTopology topology = build_topology(mesh);
  Regions regions;
  Features features;
  std::vector<int> cluster;
  template <class RegionOf, class VertexValue, class VertexClass>
  ThreeRegions(RegionOf region_of, VertexValue value, VertexClass class_of) {
    regions.count = 3;
    for (Index f = 0; f < mesh.num_faces(); ++f) regions.face_region.push_back(region_of(face_centroid(mesh, f)));
    features.dimension = 1;
    for (const Vec3& p : mesh.positions) features.values.push_back(value(p)), cluster.push_back(class_of(p));
  }
  // The final region of the face at (x, y).
  int region_at(const MergeResult& r, double x, double y) const {
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const Vec3 c = face_centroid(mesh, f);
      if (std::abs(c.x() - x) < 0.5 && std::abs(c.y() - y) < 0.5) return r.regions.face_region[f];
    }
    return -1;
  }
};
}  // namespace

// Of two neighbours of one region, the paper merges the one of closer mean, whatever its size; the area weight
// merges the small one, so that a region of half the surface is not swallowed to reach the count.
TEST(Merge, TheAreaWeightMergesASmallRegionBeforeALargeOne) {
  // A: x < 2 (a third of the surface, mean 0.3); B: the rest (mean 1); C: the 2 x 2 block at x in [3, 5], y in
  // [2, 4] inside B (mean 0).
  // The features on the closed blocks, so that the means are near those values.
  auto in_c = [](const Vec3& p) { return p.x() >= 3 && p.x() <= 5 && p.y() >= 2 && p.y() <= 4; };
  const ThreeRegions t([&](const Vec3& c) { return c.x() < 2 ? 0 : in_c(c) ? 2 : 1; },
                       [&](const Vec3& p) { return p.x() <= 2 ? 0.3 : in_c(p) ? 0.0 : 1.0; },
                       [](const Vec3&) { return 0; });
  const MergeOptions paper = {.target_regions = 2, .min_area_fraction = 0, .weigh_by_area = false};
  const MergeResult p = merge_regions(t.mesh, t.topology, t.regions, t.features, paper);
  EXPECT_EQ(p.regions.count, 2);
  EXPECT_EQ(t.region_at(p, 0.5, 0.5), t.region_at(p, 5.5, 5.5));  // A went into B
  const MergeResult w = merge_regions(t.mesh, t.topology, t.regions, t.features,
                                      {.target_regions = 2, .min_area_fraction = 0});
  EXPECT_EQ(w.regions.count, 2);
  EXPECT_NE(t.region_at(w, 0.5, 0.5), t.region_at(w, 5.5, 5.5));  // A kept
  EXPECT_EQ(t.region_at(w, 3.5, 2.5), t.region_at(w, 5.5, 5.5));  // C went into B
}

// Pieces of one class join before two classes do, even when two classes have closer means.
TEST(Merge, PiecesOfOneClassJoinFirst) {
  // A: x < 2 (class 0, mean 0.9); B1: x > 2, y < 3 (class 1, mean 1); B2: x > 2, y > 3 (class 1, mean 0.5).
  const ThreeRegions t([](const Vec3& c) { return c.x() < 2 ? 0 : c.y() < 3 ? 1 : 2; },
                       [](const Vec3& p) { return p.x() < 2 ? 0.9 : p.y() < 3 ? 1.0 : 0.5; },
                       [](const Vec3& p) { return p.x() < 2 ? 0 : 1; });
  const MergeOptions no_class = {.target_regions = 2, .min_area_fraction = 0, .classes_first = false};
  const MergeResult plain = merge_regions(t.mesh, t.topology, t.regions, t.features, no_class, t.cluster);
  EXPECT_EQ(t.region_at(plain, 0.5, 0.5), t.region_at(plain, 5.5, 0.5));  // A and B1: the closest means
  const MergeResult by_class = merge_regions(t.mesh, t.topology, t.regions, t.features,
                                             {.target_regions = 2, .min_area_fraction = 0}, t.cluster);
  EXPECT_EQ(by_class.regions.count, 2);
  EXPECT_EQ(t.region_at(by_class, 5.5, 0.5), t.region_at(by_class, 5.5, 5.5));  // B1 and B2
  EXPECT_NE(t.region_at(by_class, 0.5, 0.5), t.region_at(by_class, 5.5, 0.5));
  // Without classes the order is the features' alone, and a wrong class count is refused.
  const MergeResult none = merge_regions(t.mesh, t.topology, t.regions, t.features, {.target_regions = 2, .min_area_fraction = 0});
  EXPECT_EQ(none.regions.face_region, plain.regions.face_region);
  EXPECT_THROW(merge_regions(t.mesh, t.topology, t.regions, t.features, {}, std::vector<int>(3)), InvalidArgument);
  EXPECT_THROW(merge_regions(t.mesh, t.topology, t.regions, t.features, {}, std::vector<int>(t.mesh.num_vertices(), -1)),
               InvalidArgument);
}
