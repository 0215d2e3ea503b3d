#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/subdivision.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numeric>
#include <random>

using namespace rugosa;

namespace {

// ROC AUC of `score` for the positives in `truth` (Mann-Whitney, ties counted half).
double roc_auc(const std::vector<double>& score, const std::vector<int>& truth) {
  std::vector<std::size_t> idx(score.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return score[a] < score[b]; });
  double rank_sum = 0, pos = 0;
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t k = i;
    while (k < idx.size() && score[idx[k]] == score[idx[i]]) ++k;
    const double rank = 0.5 * (i + 1 + k);  // mean of ranks i+1..k
    for (std::size_t m = i; m < k; ++m)
      if (truth[idx[m]]) rank_sum += rank, ++pos;
    i = k;
  }
  const double neg = static_cast<double>(score.size()) - pos;
  return (rank_sum - pos * (pos + 1) / 2) / (pos * neg);
}

TriangleMesh transformed(const TriangleMesh& m, double scale) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  TriangleMesh out = m;
  for (Vec3& p : out.positions) p = scale * (r * p) + Vec3(3, -2, 5);
  return out;
}

}  // namespace

TEST(Roughness, RocAucHelperIsRight) {
  EXPECT_DOUBLE_EQ(roc_auc({0.1, 0.2, 0.8, 0.9}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.8, 0.2, 0.1}, {0, 0, 1, 1}), 0.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.5, 0.5, 0.5, 0.5}, {0, 1, 0, 1}), 0.5);
}

TEST(Roughness, WaveletMeasuresSeparateTheRoughRegionAtEveryLevel) {
  // Every level with at least 100 vertices: on coarser ones (the sphere's 12 and 42, the patch's 25 and 81) the
  // base's own curvature detail is as large as the noise, and there are too few vertices to outline a region.
  // angle_full is the signed (convexity-aware) angle: concave smooth parts score like rough ones, so it is
  // checked on the convex sphere only.
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    const Example ex = make_example(shape, {.levels = 5, .seed = 7});
    const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
    const WaveletDecomposition d = analyze(h, ex.mesh, {});
    std::vector<Measure> measures = {Measure::Norm, Measure::LogNorm, Measure::AngleHalf};
    if (shape == ExampleShape::Sphere) measures.push_back(Measure::AngleFull);
    for (int j = 0; j < h.depth(); ++j) {
      if (h.levels[j].num_vertices < 100) continue;
      const LevelRoughness r = level_roughness(h, ex.mesh, d, j, measures);
      std::vector<int> truth(h.levels[j].num_vertices);
      for (Index v = 0; v < truth.size(); ++v) truth[v] = ex.vertex_truth[h.vertex_order[v]];
      for (std::size_t m = 0; m < measures.size(); ++m)
        EXPECT_GE(roc_auc(r.normalized[m], truth), 0.95)
            << "shape " << int(shape) << " level " << j << " " << measure_name(measures[m]);
    }
  }
}

TEST(Roughness, NormalizedMeasuresIgnoreRigidMotionAndScale) {
  const Example ex = make_example(ExampleShape::Torus, {.levels = 3, .seed = 2});
  const TriangleMesh moved = transformed(ex.mesh, 3.7);
  const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
  const WaveletDecomposition a = analyze(h, ex.mesh, {}), b = analyze(h, moved, {});
  for (int j = 0; j < h.depth(); ++j) {
    const LevelRoughness ra = level_roughness(h, ex.mesh, a, j, all_measures());
    const LevelRoughness rb = level_roughness(h, moved, b, j, all_measures());
    for (std::size_t m = 0; m < ra.measures.size(); ++m)
      for (Index v = 0; v < ra.normalized[m].size(); ++v)
        ASSERT_NEAR(ra.normalized[m][v], rb.normalized[m][v], 1e-9) << measure_name(ra.measures[m]) << " level " << j;
  }
}

TEST(Roughness, VertexOrderChangesNothing) {
  const Example ex = make_example(ExampleShape::Patch, {.levels = 3, .seed = 5});
  std::vector<Index> perm;
  const TriangleMesh other = test::shuffled(ex.mesh, 4, &perm);
  const SubdivisionHierarchy ha = recover_hierarchy(ex.mesh), hb = recover_hierarchy(other);
  const WaveletDecomposition da = analyze(ha, ex.mesh, {}), db = analyze(hb, other, {});
  for (int j = 0; j < ha.depth(); ++j) {
    const LevelRoughness ra = level_roughness(ha, ex.mesh, da, j, all_measures());
    const LevelRoughness rb = level_roughness(hb, other, db, j, all_measures());
    for (std::size_t m = 0; m < ra.measures.size(); ++m)
      for (Index v = 0; v < ha.levels[j].num_vertices; ++v) {
        const Index w = hb.vertex_rank[perm[ha.vertex_order[v]]];
        ASSERT_NEAR(ra.normalized[m][v], rb.normalized[m][w], 1e-9) << measure_name(ra.measures[m]);
      }
  }
}

TEST(Roughness, PrincipalCurvaturesOfASubdividedSphere) {
  // Radius 2, so 1/r = 0.5. The 1-ring estimate is unbiased on average (its error is at the irregular vertices);
  // the ball of 3 mean edge lengths is smoother per vertex.
  for (int L : {4, 5}) {
    TriangleMesh m = make_example(ExampleShape::Sphere, {.levels = L, .roughness = 0}).mesh;
    for (Vec3& p : m.positions) p *= 2.0;
    const MeshTopology t = build_topology(m);
    for (double radius : {0.0, 3.0}) {
      const CurvatureTensors k = curvature_tensors(m, t, {.radius = radius});
      double mean_min = 0, mean_max = 0;
      std::vector<double> err;
      for (Index v = 0; v < m.num_vertices(); ++v) {
        mean_min += k.kmin[v] / m.num_vertices();
        mean_max += k.kmax[v] / m.num_vertices();
        err.push_back(std::max(std::abs(k.kmin[v] - 0.5), std::abs(k.kmax[v] - 0.5)) / 0.5);
        EXPECT_LE(k.kmin[v], k.kmax[v]);
        EXPECT_NEAR(k.dir_min[v].norm(), 1.0, 1e-9);
      }
      std::sort(err.begin(), err.end());
      EXPECT_NEAR(mean_min, 0.5, 0.01) << "level " << L << " radius " << radius;
      EXPECT_NEAR(mean_max, 0.5, 0.01) << "level " << L << " radius " << radius;
      EXPECT_LT(err[err.size() / 2], 0.02) << "median vertex, level " << L << " radius " << radius;
      if (radius > 0) {
        EXPECT_LT(err.back(), 0.05) << "worst vertex, level " << L;
      }
    }
  }
}

TEST(Roughness, CylinderDirections) {
  // An open cylinder of radius 1 around z: kmax = 1 around the circumference, kmin = 0 along the axis.
  TriangleMesh m;
  const int n = 48, rows = 24;
  for (int r = 0; r <= rows; ++r)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * (i + 0.5 * (r % 2)) / n;
      m.positions.push_back({std::cos(a), std::sin(a), 0.12 * r});
    }
  for (int r = 0; r < rows; ++r)
    for (int i = 0; i < n; ++i) {
      const Index a = r * n + i, b = r * n + (i + 1) % n, c = (r + 1) * n + i, d = (r + 1) * n + (i + 1) % n;
      if (r % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({b, d, c});
      } else {
        m.triangles.push_back({a, d, c});
        m.triangles.push_back({a, b, d});
      }
    }
  const MeshTopology t = build_topology(m);
  const CurvatureTensors k = curvature_tensors(m, t, {.radius = 2.0});
  const Index v = 12 * n + 5;  // far from the open ends
  EXPECT_NEAR(k.kmax[v], 1.0, 0.05);
  EXPECT_NEAR(k.kmin[v], 0.0, 0.05);
  EXPECT_GT(std::abs(k.dir_min[v].z()), 0.95);  // along the axis
  EXPECT_LT(std::abs(k.dir_max[v].z()), 0.2);   // around it
}

TEST(Roughness, ComparisonMeasuresAreHigherOnTheRoughRegion) {
  const Example ex = make_example(ExampleShape::Sphere, {.levels = 5, .seed = 3});
  const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
  const WaveletDecomposition d = analyze(h, ex.mesh, {});
  const int j = h.depth() - 1;
  const LevelRoughness r =
      level_roughness(h, ex.mesh, d, j, {Measure::CurvatureDeviation, Measure::SmoothingDifference});
  std::vector<int> truth(h.levels[j].num_vertices);
  for (Index v = 0; v < truth.size(); ++v) truth[v] = ex.vertex_truth[h.vertex_order[v]];
  EXPECT_GT(roc_auc(r.normalized[0], truth), 0.9);
  EXPECT_GT(roc_auc(r.normalized[1], truth), 0.9);
}

TEST(Roughness, NamesAndLevels) {
  for (Measure m : all_measures()) EXPECT_EQ(parse_measure(measure_name(m)), m);
  EXPECT_THROW(parse_measure("fractal"), InvalidArgument);
  const Example ex = make_example(ExampleShape::Sphere, {.levels = 2});
  const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
  const WaveletDecomposition d = analyze(h, ex.mesh, {});
  EXPECT_THROW(level_roughness(h, ex.mesh, d, 2, all_measures()), InvalidArgument);  // the input has no coefficients
  const std::vector<double> n = normalize_min_max(std::vector<double>{2, 4, 3});
  EXPECT_EQ(n, (std::vector<double>{0, 1, 0.5}));
  EXPECT_EQ(normalize_min_max(std::vector<double>{7, 7}), (std::vector<double>{0, 0}));
}
