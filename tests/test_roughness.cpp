#include "fast_math.hpp"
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
#include <numbers>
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

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n, mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    ab += (a[i] - ma) * (b[i] - mb), aa += (a[i] - ma) * (a[i] - ma), bb += (b[i] - mb) * (b[i] - mb);
  return ab / std::sqrt(aa * bb);
}

// A smooth, bumpy closed surface whose triangles vary about 10x in edge length across it: an icosphere refined
// twice, moved by a conformal map of the sphere (stereographic projection, scaling by 4, back), so that the
// triangles stay well shaped but shrink towards one pole, then `levels` rounds of 1-to-4 subdivision with every
// new vertex on the sphere, and finally the whole mesh lifted onto r = 1 + 0.1 sin(3x) sin(2y + 1).
TriangleMesh unevenly_sampled_bumps(int levels) {
  auto refine = [](const TriangleMesh& c) {  // midpoint subdivision, the new vertices projected onto the sphere
    TriangleMesh f = subdivide_midpoint(c);
    for (Index v = c.num_vertices(); v < f.num_vertices(); ++v) f.positions[v].normalize();
    return f;
  };
  TriangleMesh m = make_example(ExampleShape::Sphere, {.levels = 2, .roughness = 0}).mesh;
  for (Vec3& p : m.positions) {
    const double d = 1 - p.z();
    if (d < 1e-12) continue;  // the pole the projection starts from stays
    const double x = 4 * p.x() / d, y = 4 * p.y() / d, r2 = x * x + y * y;
    p = Vec3(2 * x / (1 + r2), 2 * y / (1 + r2), (r2 - 1) / (r2 + 1));
  }
  for (int l = 0; l < levels; ++l) m = refine(m);
  for (Vec3& p : m.positions) p *= 1 + 0.1 * std::sin(3 * p.x()) * std::sin(2 * p.y() + 1);
  return m;
}

}  // namespace

// The norm measures by default do not follow triangle size on a smooth surface: each coefficient is rescaled to
// its level's mean edge length, since a smooth surface's details grow as the square of their edge. The paper's
// scale follows it closely.
TEST(Roughness, NormMeasuresDoNotFollowTriangleSizeOnASmoothSurface) {
  const int J = 3;
  const TriangleMesh mesh = unevenly_sampled_bumps(J);
  const SubdivisionHierarchy h = recover_hierarchy(mesh, {.max_levels = J});
  ASSERT_EQ(h.depth(), J);
  const WaveletDecomposition d = analyze(h, mesh);
  for (int j = 0; j < J; ++j) {
    const LevelRoughness local = level_roughness(h, mesh, d, j, {Measure::Norm, Measure::LogNorm});
    const LevelRoughness paper =
        level_roughness(h, mesh, d, j, {Measure::Norm, Measure::LogNorm}, {.scale = CoefficientScale::Paper});
    std::vector<double> log_length(local.mesh.num_vertices(), 0.0), count(local.mesh.num_vertices(), 0.0);
    for (const auto& [a, b] : local.topology.edges) {
      const double l = std::log((local.mesh.positions[a] - local.mesh.positions[b]).norm());
      log_length[a] += l, log_length[b] += l, ++count[a], ++count[b];
    }
    for (std::size_t v = 0; v < log_length.size(); ++v) log_length[v] /= count[v];
    const auto [lo, hi] = std::minmax_element(log_length.begin(), log_length.end());
    EXPECT_GE(std::exp(*hi - *lo), 10.0) << "level " << j;  // the sizes do vary 10x
    for (int m = 0; m < 2; ++m) {
      EXPECT_LE(std::abs(pearson(log_length, local.vertex[m])), 0.2) << "level " << j << " measure " << m;
      EXPECT_GE(pearson(log_length, paper.vertex[m]), 0.5) << "level " << j << " measure " << m;
    }
  }
}

TEST(Roughness, EdgeLengthCorrelationOfAffineValuesIsOne) {
  const TriangleMesh g = test::grid(3);  // corner, side and inner vertices: different mean edge lengths
  const MeshTopology t = build_topology(g);
  std::vector<double> log_mean(g.num_vertices(), 0.0), count(g.num_vertices(), 0.0);
  for (const auto& [a, b] : t.edges) {
    const double l = std::log((g.positions[a] - g.positions[b]).norm());
    log_mean[a] += l, log_mean[b] += l, ++count[a], ++count[b];
  }
  std::vector<double> up, down;
  for (Index v = 0; v < g.num_vertices(); ++v)
    up.push_back(2 * log_mean[v] / count[v] + 1), down.push_back(-0.5 * log_mean[v] / count[v]);
  EXPECT_NEAR(edge_length_correlation(g, t, up), 1.0, 1e-12);
  EXPECT_NEAR(edge_length_correlation(g, t, down), -1.0, 1e-12);
  EXPECT_EQ(edge_length_correlation(g, t, std::vector<double>(g.num_vertices(), 3.0)), 0.0);
  EXPECT_THROW(edge_length_correlation(g, t, std::vector<double>(2)), InvalidArgument);
}

TEST(Roughness, LocalScaleRescalesEachCoefficientToTheLevelsMeanEdge) {
  // A square of two triangles: four sides of length 1 and a diagonal of sqrt 2; mean (4 + sqrt 2) / 5.
  const TriangleMesh sq = test::square();
  const MeshTopology t = build_topology(sq);
  const std::vector<Vec3> c(t.num_edges(), Vec3(0, 0, 1));
  const std::vector<Vec3> s = locally_scaled_coefficients(sq, t, c);
  const double mean = (4 + std::sqrt(2.0)) / 5;
  for (Index e = 0; e < t.num_edges(); ++e) {
    const double l = (sq.positions[t.edges[e][0]] - sq.positions[t.edges[e][1]]).norm();
    EXPECT_NEAR(s[e].z(), mean * mean / (l * l), 1e-15);
    EXPECT_EQ(s[e].x(), 0.0);
  }
  EXPECT_THROW(locally_scaled_coefficients(sq, t, std::vector<Vec3>(2)), InvalidArgument);
  EXPECT_EQ(parse_coefficient_scale("paper"), CoefficientScale::Paper);
  EXPECT_STREQ(coefficient_scale_name(parse_coefficient_scale("local")), "local");
  EXPECT_THROW(parse_coefficient_scale("global"), InvalidArgument);
}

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
  const TriangleMesh other = shuffled(ex.mesh, 4, &perm);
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
  // Nearly constant, as rounding leaves a measure that says nothing: not stretched into noise.
  EXPECT_EQ(normalize_min_max(std::vector<double>{1, 1 + 1e-12, 1 - 1e-12}), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(normalize_min_max(std::vector<double>{0, 3e-13, 1e-13}), (std::vector<double>{0, 0, 0}));
  EXPECT_EQ(normalize_min_max(std::vector<double>{1e6, 1e6 + 1e-4}), (std::vector<double>{0, 0}));
  EXPECT_EQ(normalize_min_max(std::vector<double>{0, 1e-6}), (std::vector<double>{0, 1}));
}

TEST(Roughness, FastLog1pAndAtan2AgreeWithLibm) {
  // The measures' own log1p and atan2 (src/fast_math.hpp) against glibc's correctly rounded ones, in units in the
  // last place of libm's value, over arguments spread across 70 (log1p) and 60 (atan2) binary orders.
  auto ulps = [](double got, double want) {
    if (got == want) return 0.0;
    return std::fabs(got - want) / (std::nextafter(std::fabs(want), INFINITY) - std::fabs(want));
  };
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-60, 10), mantissa(1, 2), wide(-30, 30), unit(0, 1);
  double worst_log = 0, worst_atan = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double u = std::exp2(exponent(rng)) * mantissa(rng);
    worst_log = std::max(worst_log, ulps(detail::log1p_nonnegative(u), std::log1p(u)));
    const double y = std::exp2(wide(rng)) * unit(rng);
    const double x = i % 2 ? std::exp2(wide(rng)) * unit(rng) : y * (0.3 + 3 * unit(rng));  // half near pi/4
    worst_atan = std::max(worst_atan, ulps(detail::atan2_first_quadrant(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst_log, 3.0);
  EXPECT_LE(worst_atan, 3.0);
  EXPECT_EQ(detail::log1p_nonnegative(0.0), 0.0);
  EXPECT_EQ(detail::log1p_nonnegative(1e-300), 1e-300);
  EXPECT_NEAR(detail::log1p_nonnegative(1e300), std::log1p(1e300), 1e-13);
  EXPECT_TRUE(std::isnan(detail::log1p_nonnegative(NAN)));
  EXPECT_EQ(detail::atan2_first_quadrant(0.0, 0.0), 0.0);
  EXPECT_EQ(detail::atan2_first_quadrant(0.0, 2.0), 0.0);
  EXPECT_EQ(detail::atan2_first_quadrant(2.0, 0.0), std::numbers::pi / 2);
  EXPECT_LE(ulps(detail::atan2_first_quadrant(3.0, 3.0), std::numbers::pi / 4), 1.0);
}

TEST(Roughness, WaveletEdgeMeasuresAgreeWithTheirDefinition) {
  // The blocked, vectorised computation (whichever of its versions this processor runs) against the definitions
  // of roughness.hpp written out with libm, edge by edge, on a patch with a boundary and on a closed sphere.
  for (ExampleShape shape : {ExampleShape::Patch, ExampleShape::Sphere}) {
    const Example ex = make_example(shape, {.levels = 4, .seed = 3});
    const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
    const WaveletDecomposition d = LiftingTransform(h).analyze(level_ordered_positions(h, ex.mesh));
    const double scale = mean_half_edge_length(ex.mesh);
    for (int j = 0; j < h.depth(); ++j) {
      const TriangleMesh level{d.approximations[j], h.levels[j].triangles};
      const MeshTopology topo = build_topology(level);
      const WaveletEdgeMeasures w = wavelet_edge_measures(level, topo, d.coefficients[j], scale, 5.0);
      std::size_t boundary = 0;
      for (Index e = 0; e < topo.num_edges(); ++e) {
        const Vec3& g = d.coefficients[j][e];
        Vec3 normal = face_normal(level, topo.edge_faces[e][0]);
        if (topo.edge_faces[e][1] != kInvalidIndex) {
          normal += face_normal(level, topo.edge_faces[e][1]);
        } else {
          ++boundary;
        }
        // A coefficient below 1e-12 of the length scale has no direction: both angles are 0.
        const double full = g.norm() > 1e-12 * scale ? std::atan2(g.cross(normal).norm(), g.dot(normal)) : 0.0;
        ASSERT_NEAR(w.norm[e], g.norm() / scale, 1e-15 * (1 + g.norm() / scale)) << j << " " << e;
        ASSERT_NEAR(w.log_norm[e], std::log1p(5.0 * g.norm() / scale), 1e-14) << j << " " << e;
        ASSERT_NEAR(w.angle_full[e], full, 1e-12) << j << " " << e;
        ASSERT_NEAR(w.angle_half[e], std::min(full, std::numbers::pi - full), 1e-12) << j << " " << e;
      }
      if (shape == ExampleShape::Patch) {
        EXPECT_GT(boundary, 0u);
      }
    }
  }
}

TEST(Roughness, WaveletEdgeMeasuresGiveTheBitsOfTheirScalarArithmetic) {
  // roughness.hpp promises the same bits on every x86-64: the AVX-512 or AVX2 version this machine may run must
  // give exactly what the same arithmetic gives in this file's baseline (SSE2, no fused multiply-add) code.
  const Example ex = make_example(ExampleShape::Torus, {.levels = 4, .seed = 9});
  const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
  const WaveletDecomposition d = LiftingTransform(h).analyze(level_ordered_positions(h, ex.mesh));
  const int j = h.depth() - 1;
  const TriangleMesh level{d.approximations[j], h.levels[j].triangles};
  const MeshTopology topo = build_topology(level);
  const double scale = 0.37;
  const WaveletEdgeMeasures w = wavelet_edge_measures(level, topo, d.coefficients[j], scale, 5.0);
  auto unit_normal = [&](Index f) {
    const Vec3 &a = level.positions[level.triangles[f][0]], &b = level.positions[level.triangles[f][1]],
               &c = level.positions[level.triangles[f][2]];
    const double ux = b.x() - a.x(), uy = b.y() - a.y(), uz = b.z() - a.z();
    const double vx = c.x() - a.x(), vy = c.y() - a.y(), vz = c.z() - a.z();
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz), inverse = len > 0 ? 1.0 / len : 0.0;
    return Vec3(nx * inverse, ny * inverse, nz * inverse);
  };
  for (Index e = 0; e < topo.num_edges(); ++e) {
    const Vec3 n0 = unit_normal(topo.edge_faces[e][0]), n1 = unit_normal(topo.edge_faces[e][1]);
    const double nx = n0.x() + n1.x(), ny = n0.y() + n1.y(), nz = n0.z() + n1.z();
    const Vec3& g = d.coefficients[j][e];
    const double cx = g.y() * nz - g.z() * ny, cy = g.z() * nx - g.x() * nz, cz = g.x() * ny - g.y() * nx;
    const double len = std::sqrt(g.x() * g.x() + g.y() * g.y() + g.z() * g.z());
    const bool directed = len > 1e-12 * scale;
    const double along = directed ? g.x() * nx + g.y() * ny + g.z() * nz : 0.0;
    const double across = directed ? std::sqrt(cx * cx + cy * cy + cz * cz) : 0.0;
    const double half = detail::atan2_first_quadrant(across, std::fabs(along));
    ASSERT_EQ(w.norm[e], len * (1.0 / scale)) << e;
    ASSERT_EQ(w.log_norm[e], detail::log1p_nonnegative(5.0 / scale * len)) << e;
    ASSERT_EQ(w.angle_half[e], half) << e;
    ASSERT_EQ(w.angle_full[e], along < 0 ? std::numbers::pi - half : half) << e;
  }
}

TEST(Roughness, MeanHalfEdgeLengthOfAGrid) {
  // n x n unit squares cut along a diagonal: each face has two edges of length 1 and one of sqrt(2). From 130
  // squares a side (33,800 faces) the sum runs on two threads.
  for (int n : {1, 3, 130}) {
    const TriangleMesh m = test::grid(n);
    EXPECT_NEAR(mean_half_edge_length(m), (2.0 + std::sqrt(2.0)) / 3.0, 1e-13) << n;
  }
  EXPECT_EQ(mean_half_edge_length(TriangleMesh{}), 0.0);
}

TEST(Roughness, LengthScaleIsRefusedWhereTheMeasuresWouldUnderOrOverflow) {
  const TriangleMesh grid = test::grid(3);
  EXPECT_EQ(roughness_length_scale(grid), mean_half_edge_length(grid));
  auto scaled = [&](double f) {
    TriangleMesh m = grid;
    for (Vec3& p : m.positions) p *= f;
    return m;
  };
  EXPECT_NO_THROW(roughness_length_scale(scaled(1e-55)));
  EXPECT_NO_THROW(roughness_length_scale(scaled(1e55)));
  for (double f : {0.0, 1e-70, 1e-300, 1e70, 1e300})
    EXPECT_THROW(roughness_length_scale(scaled(f)), MeshError) << f;
  // Every level of the example's measures stays finite at both ends of the accepted range (mean edge length
  // 2^-199 and 2^199).
  for (double target : {std::ldexp(1.0, -199), std::ldexp(1.0, 199)}) {
    Example ex = make_example(ExampleShape::Sphere, {.levels = 3});
    const double f = target / mean_half_edge_length(ex.mesh);
    for (Vec3& p : ex.mesh.positions) p *= f;
    ASSERT_NO_THROW(roughness_length_scale(ex.mesh)) << target;
    const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
    const WaveletDecomposition d = analyze(h, ex.mesh);
    for (int j = 0; j < h.depth(); ++j) {
      const LevelRoughness r = level_roughness(h, ex.mesh, d, j, all_measures(), {});
      for (const std::vector<double>& values : r.vertex)
        for (double v : values) ASSERT_TRUE(std::isfinite(v)) << target << " level " << j;
    }
  }
  auto message = [&](double f) {
    try {
      roughness_length_scale(scaled(f));
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(0.0), "every edge has zero length (the vertices of each face coincide)");
  // Lengths that underflow to 0 are not coincident vertices.
  EXPECT_EQ(message(1e-300).rfind("mean edge length 0: the roughness measures need it between", 0), 0u)
      << message(1e-300);
}

TEST(Roughness, VertexMeansOfSeveralListsEqualOneAtATime) {
  // edge_to_vertex_means() scatters edge values to both ends in edge order; each vertex must get exactly (to the
  // bit) the mean over its vertex_edges list, for one to five lists (its two threads take the lists by pairs).
  const Example ex = make_example(ExampleShape::Torus, {.levels = 4, .seed = 5});
  const MeshTopology topo = build_topology(ex.mesh);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> value(-1, 1);
  std::vector<std::vector<double>> lists(5, std::vector<double>(topo.num_edges()));
  for (auto& l : lists)
    for (double& x : l) x = value(rng);
  for (std::size_t count = 1; count <= lists.size(); ++count) {
    const std::vector<std::span<const double>> spans(lists.begin(), lists.begin() + static_cast<std::ptrdiff_t>(count));
    const std::vector<std::vector<double>> means = edge_to_vertex_means(topo, spans);
    ASSERT_EQ(means.size(), count);
    for (std::size_t i = 0; i < count; ++i) {
      ASSERT_EQ(means[i].size(), topo.num_vertices());
      for (Index v = 0; v < topo.num_vertices(); ++v) {
        double sum = 0;
        for (Index e : topo.edges_of(v)) sum += lists[i][e];
        ASSERT_EQ(means[i][v], sum / topo.valence(v)) << count << " " << i << " " << v;
      }
      EXPECT_EQ(edge_to_vertex_mean(topo, lists[i]), means[i]);
    }
  }
  const std::vector<double> short_list(topo.num_edges() - 1, 0.0);
  const std::span<const double> bad[] = {lists[0], short_list};
  EXPECT_THROW(edge_to_vertex_means(topo, bad), InvalidArgument);
}

TEST(Roughness, VertexMeansInAnyEdgeOrder) {
  // edge_to_vertex_means() carries each smaller end's sum through its run of edges. Here the edges come in a
  // random order (so a vertex's runs recur), with a degenerate edge (v, v) that is on its vertex's list once;
  // the means must still be, to the bit, the sums over the vertex_edges lists (in edge order) over the
  // valences.
  const Example ex = make_example(ExampleShape::Torus, {.levels = 4, .seed = 9});
  const MeshTopology built = build_topology(ex.mesh);
  std::vector<std::array<Index, 2>> edges = built.edges;
  edges.push_back({7, 7});
  std::mt19937_64 rng(4);
  std::shuffle(edges.begin(), edges.end(), rng);
  MeshTopology topo;
  topo.edges = edges;
  const Index nv = built.num_vertices();
  std::vector<std::vector<Index>> lists(nv);
  for (Index e = 0; e < static_cast<Index>(edges.size()); ++e) {
    lists[edges[e][0]].push_back(e);
    if (edges[e][1] != edges[e][0]) lists[edges[e][1]].push_back(e);
  }
  topo.vertex_edge_offsets.push_back(0);
  for (const std::vector<Index>& l : lists) {
    topo.vertex_edges.insert(topo.vertex_edges.end(), l.begin(), l.end());
    topo.vertex_edge_offsets.push_back(static_cast<Index>(topo.vertex_edges.size()));
  }
  std::uniform_real_distribution<double> value(-1, 1);
  std::vector<std::vector<double>> values(3, std::vector<double>(edges.size()));
  for (auto& l : values)
    for (double& x : l) x = value(rng);
  const std::vector<std::span<const double>> spans(values.begin(), values.end());
  const std::vector<std::vector<double>> means = edge_to_vertex_means(topo, spans);
  for (std::size_t i = 0; i < values.size(); ++i)
    for (Index v = 0; v < nv; ++v) {
      double sum = 0;
      for (Index e : lists[v]) sum += values[i][e];
      ASSERT_EQ(means[i][v], sum / static_cast<double>(lists[v].size())) << i << " " << v;
    }
}

TEST(Roughness, NormalizeEachIsNormalizeOfEach) {
  // Lists of 0 to 200,000 values (the large ones on two threads), a constant one among them.
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> value(-3, 5);
  std::vector<std::vector<double>> lists;
  for (std::size_t n : {0, 1, 5, 200000, 100000, 70000}) {
    lists.emplace_back(n);
    for (double& x : lists.back()) x = value(rng);
  }
  lists.emplace_back(1000, 2.5);
  for (std::size_t count = 0; count <= lists.size(); ++count) {
    const std::span<const std::vector<double>> some(lists.data(), count);
    const std::vector<std::vector<double>> each = normalize_each_min_max(some);
    ASSERT_EQ(each.size(), count);
    for (std::size_t i = 0; i < count; ++i)
      EXPECT_EQ(each[i], normalize_min_max(lists[i])) << count << " " << i;
  }
}

TEST(Roughness, EdgeValuesCanBeLeftOutWithoutChangingTheVertexValues) {
  const Example ex = make_example(ExampleShape::Torus, {.levels = 3});
  const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
  const WaveletDecomposition d = analyze(h, ex.mesh, {});
  RoughnessOptions light;
  light.keep_edge_values = false;
  for (int j = 0; j < h.depth(); ++j) {
    const LevelRoughness a = level_roughness(h, ex.mesh, d, j, all_measures());
    const LevelRoughness b = level_roughness(h, ex.mesh, d, j, all_measures(), light);
    EXPECT_EQ(a.vertex, b.vertex);
    EXPECT_EQ(a.normalized, b.normalized);
    EXPECT_EQ(a.edge[0].size(), h.levels[j].num_edges);
    ASSERT_EQ(b.edge.size(), all_measures().size());
    for (const std::vector<double>& edge : b.edge) EXPECT_TRUE(edge.empty());
  }
}

TEST(Roughness, OnlyTheAskedMeasuresAndNoVertexRingsGiveTheSameValues) {
  const Example ex = make_example(ExampleShape::Sphere, {.levels = 3});
  const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
  const WaveletDecomposition d = analyze(h, ex.mesh, {});
  const int j = h.depth() - 1;
  const TriangleMesh level{d.approximations[j], h.levels[j].triangles};
  const MeshTopology topo = level_topology(h, j);
  const double l = mean_half_edge_length(ex.mesh);
  const WaveletEdgeMeasures all = wavelet_edge_measures(level, topo, d.coefficients[j], l);
  const std::vector<Measure> two = {Measure::AngleFull, Measure::LogNorm, Measure::KMin};  // kmin is ignored
  const WaveletEdgeMeasures some = wavelet_edge_measures(level, topo, d.coefficients[j], l, 5.0, two);
  EXPECT_TRUE(some.norm.empty());
  EXPECT_TRUE(some.angle_half.empty());
  EXPECT_EQ(some.log_norm, all.log_norm);
  EXPECT_EQ(some.angle_full, all.angle_full);
  // Without vertex rings: the same values, and the rings come back when a curvature measure needs them.
  RoughnessOptions lean;
  lean.vertex_rings = false;
  const std::vector<Measure> wavelet = {Measure::LogNorm, Measure::AngleHalf};
  const LevelRoughness a = level_roughness(h, ex.mesh, d, j, wavelet);
  const LevelRoughness b = level_roughness(h, ex.mesh, d, j, wavelet, lean);
  EXPECT_TRUE(a.topology.has_vertex_rings());
  EXPECT_FALSE(b.topology.has_vertex_rings());
  EXPECT_EQ(a.vertex, b.vertex);
  EXPECT_EQ(a.normalized, b.normalized);
  EXPECT_TRUE(level_roughness(h, ex.mesh, d, j, {Measure::LogNorm, Measure::KMax}, lean).topology.has_vertex_rings());
}

// The absolute scale: normal details beyond the smooth surface, over the edge length. Smooth examples stay far
// below the default bound (0.05) at every level of at least 100 vertices, whatever their curvature; rough regions
// are far above it. (A coarser base, such as the torus's 32 vertices, predicts the smooth surface too poorly:
// its level-0 details reach 8% of the edge length.)
TEST(Roughness, NormalRoughnessIsAbsolute) {
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    for (double roughness : {0.0, 0.5}) {
      const Example ex = make_example(shape, {.levels = 5, .seed = 3, .roughness = roughness});
      const SubdivisionHierarchy h = recover_hierarchy(ex.mesh);
      const WaveletDecomposition d = analyze(h, ex.mesh, {});
      const WaveletDecomposition smooth = analyze(h, ex.mesh, {.predict = Prediction::Zorin});
      for (int j = 0; j < h.depth(); ++j) {
        // The same values whether level_roughness() makes the smooth analysis or is given it.
        const LevelRoughness own = level_roughness(h, ex.mesh, d, j, {Measure::NormalRoughness});
        const LevelRoughness given =
            level_roughness(h, ex.mesh, d, j, {Measure::NormalRoughness}, {.smooth_analysis = &smooth});
        ASSERT_EQ(own.vertex[0], given.vertex[0]);
        std::vector<double> in_truth, outside;
        for (Index v = 0; v < own.vertex[0].size(); ++v)
          (ex.vertex_truth[h.vertex_order[v]] ? in_truth : outside).push_back(own.vertex[0][v]);
        auto median = [](std::vector<double> x) {
          std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
          return x[x.size() / 2];
        };
        const std::string where = "shape " + std::to_string(int(shape)) + " level " + std::to_string(j);
        if (h.levels[j].num_vertices < 100) continue;
        if (roughness == 0) {
          const double highest = *std::max_element(own.vertex[0].begin(), own.vertex[0].end());
          EXPECT_LT(highest, 0.05) << where;
        } else {
          EXPECT_GT(median(in_truth), 0.1) << where;
          EXPECT_LT(median(outside), 0.05) << where;
        }
      }
    }
  }
  // By definition on a grid lifted along z at its odd vertices: the median over a vertex's edges of |d . n| / l.
  TriangleMesh flat = test::grid(2);
  const MeshTopology t = build_topology(flat);
  const Index centre = 4;  // (1, 1): six edges, four of length 1 and two diagonals
  ASSERT_EQ(t.valence(centre), 6u);
  std::vector<Vec3> details(t.num_edges(), Vec3::Zero());
  std::vector<double> values;
  double h = 0;
  for (Index e : t.edges_of(centre)) {
    details[e] = Vec3(0.3, 0, h += 0.1);  // tangential part ignored
    values.push_back(h / (flat.positions[t.edges[e][0]] - flat.positions[t.edges[e][1]]).norm());
  }
  std::sort(values.begin(), values.end());
  const std::vector<double> r = normal_roughness(flat, t, details);
  EXPECT_EQ(r[centre], values[2]);  // the lower of the two middle values
  // A corner with one lifted edge of its three: the median is 0, one rough edge does not make a rough vertex.
  ASSERT_EQ(t.valence(0), 3u);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_THROW(normal_roughness(flat, t, std::vector<Vec3>(3)), InvalidArgument);
}
