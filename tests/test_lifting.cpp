#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <numeric>
#include <random>

using namespace rugosa;

namespace {

constexpr Prediction kPredictions[] = {Prediction::Midpoint, Prediction::Butterfly, Prediction::Zorin,
                                       Prediction::Compact};
constexpr Update kUpdates[] = {Update::None, Update::Mean, Update::LeastSquares};
constexpr LiftingOrder kOrders[] = {LiftingOrder::PredictUpdate, LiftingOrder::UpdatePredict};

bool valid(Prediction p, Update u) { return u != Update::LeastSquares || p == Prediction::Midpoint; }

// A fan of k triangles around a centre of valence k, lifted into a cone, subdivided twice, jittered.
TriangleMesh jittered_fan(int k, unsigned seed) {
  TriangleMesh m;
  m.positions.push_back({0, 0, 0.4});
  for (int i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * i / k;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int i = 0; i < k; ++i) m.triangles.push_back({0, Index(1 + i), Index(1 + (i + 1) % k)});
  m = subdivide_midpoint(subdivide_midpoint(m));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (Vec3& p : m.positions) p += Vec3(u(rng), u(rng), u(rng));
  return m;
}

// Closed mesh with extraordinary valences 3..12: a double cone (bipyramid) over a k-gon, subdivided and jittered.
TriangleMesh jittered_bipyramid(int k, unsigned seed) {
  TriangleMesh m;
  m.positions = {{0, 0, 1}, {0, 0, -1}};
  for (int i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * i / k;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int i = 0; i < k; ++i) {
    const Index a = Index(2 + i), b = Index(2 + (i + 1) % k);
    m.triangles.push_back({0, a, b});
    m.triangles.push_back({1, b, a});
  }
  m = subdivide_midpoint(subdivide_midpoint(m));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (Vec3& p : m.positions) p += Vec3(u(rng), u(rng), u(rng));
  return m;
}

std::vector<TriangleMesh> corpus() {
  std::vector<TriangleMesh> c = {make_example(ExampleShape::Sphere, {.levels = 3}).mesh,
                                 make_example(ExampleShape::Torus, {.levels = 2}).mesh,
                                 make_example(ExampleShape::Patch, {.levels = 3}).mesh};
  for (int k = 3; k <= 12; ++k) {
    c.push_back(jittered_fan(k, unsigned(k)));
    c.push_back(jittered_bipyramid(k, unsigned(k + 100)));
  }
  return c;
}

double max_error(std::span<const Vec3> a, std::span<const Vec3> b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, (a[i] - b[i]).norm());
  return e;
}

}  // namespace

TEST(Lifting, PerfectReconstructionForEveryCombination) {
  for (const TriangleMesh& mesh : corpus()) {
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    ASSERT_GE(h.depth(), 2) << h.stop_reason;
    const std::vector<Vec3> x = level_ordered_positions(h, mesh);
    const double diag = bounding_box(mesh).diagonal();
    for (Prediction p : kPredictions)
      for (Update u : kUpdates)
        for (LiftingOrder o : kOrders)
          for (bool normalize : {false, true}) {
            if (!valid(p, u)) continue;
            const LiftingTransform t(h, {.predict = p, .update = u, .order = o, .normalize = normalize});
            const WaveletDecomposition d = t.analyze(x);
            ASSERT_EQ(d.coefficients.size(), std::size_t(h.depth()));
            for (int j = 0; j < h.depth(); ++j) ASSERT_EQ(d.coefficients[j].size(), h.levels[j].edges.size());
            EXPECT_LE(max_error(t.synthesize(d), x), 1e-12 * diag)
                << to_string(p) << "/" << to_string(u) << "/" << to_string(o) << " normalize " << normalize;
          }
  }
}

namespace {

// P_m(x), added up as the library adds it (stencil order), so that it has the same bits.
Vec3 predicted(const LiftingTransform& t, int j, Index e, std::span<const Vec3> x) {
  const Stencil s = t.stencil(j, e);
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < s.vertices.size(); ++i) p += s.weights[i] * x[s.vertices[i]];
  return p;
}

// Whether some double y within 8 units in the last place of y0 gives rebuild(y) == want.
template <typename Rebuild>
bool some_double_rebuilds(double want, double y0, Rebuild rebuild) {
  double up = y0, down = y0;
  for (int step = 0; step <= 8;
       ++step, up = std::nextafter(up, HUGE_VAL), down = std::nextafter(down, -HUGE_VAL))
    if (rebuild(up) == want || rebuild(down) == want) return true;
  return false;
}

}  // namespace

TEST(Lifting, WithoutUpdateEveryCoordinateComesBackBitForBitUnlessNoCoefficientCan) {
  // x_m - P_m is not always a double (x_m near 0 and P_m twice as far from it, say), and then no coefficient
  // gives x_m back: synthesis gets the nearest it can, fl(fl(x_m - P_m) + P_m). The analysis predicts every
  // finer level from those rebuilt vertices, as synthesis does, so each such coordinate costs only itself.
  std::size_t limited = 0, total = 0;
  for (const TriangleMesh& mesh : corpus()) {
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    const std::vector<Vec3> x = level_ordered_positions(h, mesh);
    for (Prediction p : kPredictions)
      for (LiftingOrder o : kOrders)
        for (bool normalize : {false, true}) {
          const LiftingTransform t(h, {.predict = p, .order = o, .normalize = normalize});
          const WaveletDecomposition d = t.analyze(x), without_input = t.analyze(std::vector<Vec3>(x), false);
          EXPECT_EQ(without_input.coefficients, d.coefficients);
          // The approximations are the input's own vertices, also where synthesis cannot give them back.
          for (int j = 0; j <= h.depth(); ++j)
            ASSERT_EQ(d.approximations[j],
                      std::vector<Vec3>(x.begin(), x.begin() + h.levels[j].num_vertices));
          for (int j = 0; j < h.depth(); ++j) ASSERT_EQ(without_input.approximations[j], d.approximations[j]);
          const std::vector<Vec3> y = t.synthesize(d);
          for (Index v = 0; v < h.levels[0].num_vertices; ++v) ASSERT_EQ(y[v], x[v]);
          for (int j = 0; j < h.depth(); ++j)
            for (Index e = 0; e < h.levels[j].edges.size(); ++e) {
              const Index m = h.levels[j].num_vertices + e;
              const Vec3 pm = predicted(t, j, e, y);  // from the rebuilt even vertices
              for (int c = 0; c < 3; ++c) {
                const double nearest = (x[m][c] - pm[c]) + pm[c];
                ASSERT_EQ(y[m][c], nearest) << to_string(p) << " level " << j << " vertex " << m;
                limited += nearest != x[m][c];
                ++total;
              }
            }
        }
  }
  // The corpus has such coordinates (its meshes cross the coordinate planes): 1,692, under 1% of them.
  EXPECT_GT(limited, 0u);
}

TEST(Lifting, EveryLiftingStepIsUndoneBitForBitWhereADoubleCanBe) {
  // With an update, the analysis runs from fine to coarse, so a vertex that cannot be rebuilt at a coarse
  // level changes the finer ones. Each step taken alone, though, is undone exactly wherever some double
  // allows: the update of each coordinate is chosen, within a few units in the last place, to be undone
  // exactly.
  std::size_t exact = 0, total = 0;
  for (const TriangleMesh& mesh : corpus()) {
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    const std::vector<Vec3> input = level_ordered_positions(h, mesh);
    for (Prediction p : kPredictions)
      for (Update u : {Update::Mean, Update::LeastSquares})
        for (LiftingOrder o : kOrders) {
          if (!valid(p, u)) continue;
          const LiftingTransform t(h, {.predict = p, .update = u, .order = o});
          const WaveletDecomposition d = t.analyze(input);
          for (int j = 0; j < h.depth(); ++j) {
            const std::vector<Vec3>& before = d.approximations[j + 1];  // the step's input, M^{j+1}
            const std::vector<Vec3>& lambda = d.approximations[j];
            const std::vector<Vec3>& gamma = d.coefficients[j];
            const auto& edges = h.levels[j].edges;
            const Index nv = h.levels[j].num_vertices;
            // Sums over the edges at each even vertex, in edge order, as synthesis adds them.
            std::vector<Vec3> sum(nv, Vec3::Zero());
            std::vector<double> weight(nv, 0.0);
            const bool pu = o == LiftingOrder::PredictUpdate;
            for (Index e = 0; e < edges.size(); ++e)
              for (int k = 0; k < 2; ++k) {
                const double s = t.update_weight(j, e, k);
                sum[edges[e][k]] += s * (pu ? gamma[e] : before[nv + e]);
                weight[edges[e][k]] += s;
              }
            for (Index v = 0; v < nv; ++v)
              for (int c = 0; c < 3; ++c) {
                const double want = before[v][c], sc = sum[v][c], w = weight[v] + 1.0;
                auto rebuild = [&](double l) { return pu ? l - sc : w * l - sc; };
                const bool ok = rebuild(lambda[v][c]) == want;
                if (!ok) {
                  ASSERT_FALSE(some_double_rebuilds(want, lambda[v][c], rebuild))
                      << to_string(p) << " level " << j;
                }
                exact += ok;
                ++total;
              }
            // The prediction reads the even vertices as synthesis has them then: M^{j+1}'s (pu) or lambda
            // (up).
            std::vector<Vec3> evens(before.begin(), before.end());
            if (!pu) std::copy(lambda.begin(), lambda.end(), evens.begin());
            for (Index e = 0; e < edges.size(); ++e) {
              const Vec3 pm = predicted(t, j, e, evens);
              for (int c = 0; c < 3; ++c) {
                const double want = before[nv + e][c];
                EXPECT_EQ(gamma[e][c] + pm[c], (want - pm[c]) + pm[c]);
                exact += gamma[e][c] + pm[c] == want;
                ++total;
              }
            }
          }
        }
  }
  EXPECT_GT(exact, total * 9 / 10);
}

TEST(Lifting, AnalysisWithoutTheInputLevelIsTheSameOtherwise) {
  const TriangleMesh mesh = corpus().front();
  const SubdivisionHierarchy h = recover_hierarchy(mesh);
  const LiftingTransform t(h, {.predict = Prediction::Butterfly, .update = Update::Mean});
  const std::vector<Vec3> x = level_ordered_positions(h, mesh);
  const WaveletDecomposition a = t.analyze(x), b = t.analyze(std::vector<Vec3>(x), false);
  EXPECT_EQ(a.approximations[h.depth()], x);
  EXPECT_TRUE(b.approximations[h.depth()].empty());
  EXPECT_EQ(a.base, b.base);
  EXPECT_EQ(a.coefficients, b.coefficients);
  for (int j = 0; j < h.depth(); ++j) EXPECT_EQ(a.approximations[j], b.approximations[j]) << j;
  EXPECT_EQ(t.synthesize(b), t.synthesize(a));  // synthesis never reads approximations
}

TEST(Lifting, AMeshWithoutLevelsIsItsOwnBase) {
  const TriangleMesh tetra = test::tetrahedron();  // no 1-to-4 structure: depth 0
  const SubdivisionHierarchy h = recover_hierarchy(tetra);
  ASSERT_EQ(h.depth(), 0);
  for (Update u : kUpdates)
    for (bool keep : {true, false}) {
      const LiftingTransform t(h, {.update = u});
      const WaveletDecomposition d = t.analyze(tetra.positions, keep);
      EXPECT_EQ(d.base, tetra.positions);
      EXPECT_TRUE(d.coefficients.empty());
      EXPECT_EQ(t.synthesize(d), tetra.positions);
    }
}

TEST(Lifting, LeastSquaresNeedsMidpoint) {
  const SubdivisionHierarchy h = recover_hierarchy(make_example(ExampleShape::Sphere, {.levels = 1}).mesh);
  EXPECT_THROW(LiftingTransform(h, {.predict = Prediction::Butterfly, .update = Update::LeastSquares}), InvalidArgument);
  EXPECT_THROW(parse_prediction("loop"), InvalidArgument);
  EXPECT_EQ(parse_update("lsq"), Update::LeastSquares);
  EXPECT_EQ(parse_order("up"), LiftingOrder::UpdatePredict);
}

TEST(Lifting, EveryStencilsWeightsSumToOne) {
  for (const TriangleMesh& mesh : corpus()) {
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    for (Prediction p : kPredictions) {
      const LiftingTransform t(h, {.predict = p});
      for (int j = 0; j < h.depth(); ++j)
        for (Index e = 0; e < h.levels[j].edges.size(); ++e) {
          const Stencil s = t.stencil(j, e);
          EXPECT_NEAR(std::accumulate(s.weights.begin(), s.weights.end(), 0.0), 1.0, 1e-14) << to_string(p);
          for (Index v : s.vertices) EXPECT_LT(v, h.levels[j].num_vertices);
        }
    }
  }
}

TEST(Lifting, StencilSizes) {
  // Regular interior edges: the 8-point Butterfly; Zorin next to an extraordinary vertex of valence k uses its
  // 1-ring (k + 1 points); the compact variant only the edge's two faces (4 points).
  const TriangleMesh mesh = jittered_bipyramid(9, 1);  // apexes of valence 9
  const SubdivisionHierarchy h = recover_hierarchy(mesh);
  const LiftingTransform bf(h, {.predict = Prediction::Butterfly});
  const LiftingTransform zo(h, {.predict = Prediction::Zorin});
  const LiftingTransform co(h, {.predict = Prediction::Compact});
  const int j = 1;  // level 1: the apexes (valence 9) have regular neighbours
  const MeshTopology topo = build_topology(h.levels[j].triangles, h.levels[j].num_vertices);
  std::size_t extraordinary_edges = 0, regular_edges = 0;
  const Index apex = h.vertex_rank[0];
  for (Index e = 0; e < h.levels[j].edges.size(); ++e) {
    const auto& ends = h.levels[j].edges[e];
    if (topo.valence(ends[0]) == 6 && topo.valence(ends[1]) == 6) {
      ++regular_edges;
      EXPECT_EQ(bf.stencil(j, e).vertices.size(), 8u);
      EXPECT_EQ(zo.stencil(j, e).vertices.size(), 8u);
    }
    if (ends[0] == apex || ends[1] == apex) {
      ++extraordinary_edges;
      EXPECT_EQ(zo.stencil(j, e).vertices.size(), 10u);
      EXPECT_EQ(co.stencil(j, e).vertices.size(), 4u);
    }
  }
  EXPECT_GT(regular_edges, 0u);
  EXPECT_EQ(extraordinary_edges, 9u);
}

TEST(Lifting, SchemeReproducesItsOwnSubdivisionWithZeroCoefficients) {
  // Midpoint-subdivided meshes analysed with midpoint prediction.
  TriangleMesh m = jittered_bipyramid(7, 3);
  for (int i = 0; i < 2; ++i) m = subdivide_midpoint(m);
  const SubdivisionHierarchy h = recover_hierarchy(m);
  const WaveletDecomposition d = analyze(h, m, {.predict = Prediction::Midpoint});
  for (int j = h.depth() - 2; j < h.depth(); ++j)
    for (const Vec3& c : d.coefficients[j]) EXPECT_LT(c.norm(), 1e-12);
  // Every interpolating scheme: synthesising with zero details is subdividing with the scheme; analysing the
  // result with the same scheme gives zero coefficients at those levels.
  for (Prediction p : kPredictions) {
    const LiftingTransform t(h, {.predict = p});
    WaveletDecomposition z = t.analyze(level_ordered_positions(h, m));
    for (int j = 1; j < h.depth(); ++j) std::fill(z.coefficients[j].begin(), z.coefficients[j].end(), Vec3::Zero());
    const std::vector<Vec3> smooth = t.synthesize(z);
    const WaveletDecomposition again = t.analyze(smooth);
    for (int j = 1; j < h.depth(); ++j)
      for (const Vec3& c : again.coefficients[j]) EXPECT_LT(c.norm(), 1e-12) << to_string(p);
    EXPECT_GT(again.coefficients[0][0].norm(), 1e-6);  // level 0 keeps its (jitter) details
  }
}

TEST(Lifting, MeanUpdateKeepsTheIntegralWeightedMeanOfEveryLevel) {
  for (const TriangleMesh& mesh : {make_example(ExampleShape::Torus, {.levels = 3}).mesh, jittered_fan(5, 2),
                                   jittered_bipyramid(11, 4)}) {
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    for (Prediction p : kPredictions) {
      const LiftingTransform t(h, {.predict = p, .update = Update::Mean});
      const WaveletDecomposition d = t.analyze(level_ordered_positions(h, mesh));
      for (int j = 0; j < h.depth(); ++j) {
        const std::vector<double>& coarse = t.integrals(j);
        const std::vector<double> fine = j + 1 < h.depth() ? t.integrals(j + 1)
                                                           : std::vector<double>(h.levels[j + 1].num_vertices, 1.0);
        Vec3 a = Vec3::Zero(), b = Vec3::Zero();
        double wa = 0, wb = 0;
        for (Index v = 0; v < coarse.size(); ++v) a += coarse[v] * d.approximations[j][v], wa += coarse[v];
        for (Index v = 0; v < fine.size(); ++v) b += fine[v] * d.approximations[j + 1][v], wb += fine[v];
        EXPECT_NEAR(wa, wb, 1e-9 * wb);
        EXPECT_LT((a / wa - b / wb).norm(), 1e-12) << to_string(p) << " level " << j;
        for (double w : coarse) EXPECT_GT(w, 0.0);
      }
      // Without the update the mean moves (the test can fail).
      const WaveletDecomposition lazy = LiftingTransform(h, {.predict = p}).analyze(level_ordered_positions(h, mesh));
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      double wa = 0, wb = 0;
      const std::vector<double>& coarse = t.integrals(h.depth() - 1);
      for (Index v = 0; v < coarse.size(); ++v) a += coarse[v] * lazy.approximations[h.depth() - 1][v], wa += coarse[v];
      for (const Vec3& x : lazy.approximations[h.depth()]) b += x, wb += 1;
      EXPECT_GT((a / wa - b / wb).norm(), 1e-9) << to_string(p);
    }
  }
}

TEST(Lifting, ResultsDoNotDependOnVertexOrderOrThreads) {
  const TriangleMesh mesh = make_example(ExampleShape::Sphere, {.levels = 5, .seed = 3}).mesh;  // 20k faces
  std::vector<Index> perm;
  const TriangleMesh other = shuffled(mesh, 9, &perm);
  const SubdivisionHierarchy ha = recover_hierarchy(mesh), hb = recover_hierarchy(other);
  for (Prediction p : kPredictions) {
    const LiftingOptions one{.predict = p, .update = Update::Mean, .threads = 1};
    LiftingOptions two = one;
    two.threads = 2;
    const WaveletDecomposition a = analyze(ha, mesh, one), a2 = analyze(ha, mesh, two), b = analyze(hb, other, one);
    for (int j = 0; j < ha.depth(); ++j) {
      EXPECT_EQ(a.coefficients[j], a2.coefficients[j]);  // bit for bit
      for (Index e = 0; e < a.coefficients[j].size(); ++e) {
        // The same odd vertex of the input in both numberings.
        const Index input_vertex = ha.vertex_order[ha.levels[j].num_vertices + e];
        const Index eb = hb.vertex_rank[perm[input_vertex]] - hb.levels[j].num_vertices;
        ASSERT_LT(eb, b.coefficients[j].size());
        EXPECT_LT((a.coefficients[j][e] - b.coefficients[j][eb]).norm(), 1e-12);
      }
    }
  }
}

TEST(Lifting, FineLevelsCarrySmallerCoefficientsOnSmoothMeshes) {
  // On a smooth sphere the RMS coefficient shrinks by more than 2 per level (midpoint: about 4, the Butterfly
  // family: about 2.7, limited near the valence-5 vertices); level 0 of an icosahedron is too coarse to count.
  const TriangleMesh smooth = make_example(ExampleShape::Sphere, {.levels = 5, .roughness = 0.0}).mesh;
  const SubdivisionHierarchy h = recover_hierarchy(smooth);
  auto rms = [](const std::vector<Vec3>& c) {
    double s = 0;
    for (const Vec3& v : c) s += v.squaredNorm();
    return std::sqrt(s / c.size());
  };
  std::vector<std::vector<double>> by_level;
  for (Prediction p : kPredictions) {
    const WaveletDecomposition d = analyze(h, smooth, {.predict = p});
    for (int j = 1; j + 1 < h.depth(); ++j)
      EXPECT_LT(rms(d.coefficients[j + 1]), 0.5 * rms(d.coefficients[j])) << to_string(p) << " level " << j;
    by_level.emplace_back();
    for (const auto& c : d.coefficients) by_level.back().push_back(rms(c));
  }
  // Zorin's full 1-ring mask predicts better than the compact 4-point one near the valence-5 vertices.
  for (int j = 1; j < h.depth(); ++j) EXPECT_LT(by_level[2][j], by_level[3][j]) << "level " << j;
}

TEST(Lifting, HierarchyFromBaseMatchesTheRecoveredOne) {
  const TriangleMesh mesh = make_example(ExampleShape::Patch, {.levels = 3}).mesh;
  const SubdivisionHierarchy h = recover_hierarchy(mesh);
  const SubdivisionHierarchy r = hierarchy_from_base(h.levels[0].triangles, h.levels[0].num_vertices, h.depth());
  for (int j = 0; j <= h.depth(); ++j) {
    EXPECT_EQ(r.levels[j].triangles, h.levels[j].triangles);
    EXPECT_EQ(r.levels[j].edges, h.levels[j].edges);
    EXPECT_EQ(r.levels[j].num_edges, h.levels[j].num_edges);
    EXPECT_EQ(r.levels[j].num_vertices, h.levels[j].num_vertices);
  }
}
