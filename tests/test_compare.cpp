// The Princeton Segmentation Benchmark measures: values worked out by hand on tiny meshes, a plain transcription of
// the definitions (all face pairs, region sets, one Dijkstra per cut vertex) on meshes of thousands of faces,
// relabelling invariance and symmetry.

#include "test_helpers.hpp"

#include <rugosa/compare.hpp>
#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/subdivision.hpp>

#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <queue>
#include <random>
#include <set>

using namespace rugosa;

namespace {

using Labels = std::vector<std::int64_t>;

SegmentationComparison compare(const TriangleMesh& m, const Labels& seg, const Labels& ref, bool area = false) {
  return compare_segmentations(m, std::span<const std::int64_t>(seg), std::span<const std::int64_t>(ref),
                               {.area_weighted = area});
}

// A strip of `widths.size()` squares of height 1 along x, each cut along its rising diagonal: square k spans
// [x_k, x_k + widths[k]] and has faces 2k (lower: (x_k,0) (x_k+1,0) (x_k+1,1)) and 2k+1 (upper).
TriangleMesh strip(const std::vector<double>& widths) {
  TriangleMesh m;
  double x = 0;
  for (std::size_t k = 0; k <= widths.size(); ++k) {
    m.positions.emplace_back(x, 0, 0), m.positions.emplace_back(x, 1, 0);
    if (k < widths.size()) x += widths[k];
  }
  for (Index k = 0; k < widths.size(); ++k) {
    const Index a = 2 * k, b = 2 * k + 1, c = 2 * k + 2, d = 2 * k + 3;  // (x,0) (x,1) (x',0) (x',1)
    m.triangles.push_back({a, c, d});
    m.triangles.push_back({a, d, b});
  }
  return m;
}

// The average radius of strip({1, 1, 1}), by hand: face centroids (x + 2/3, 1/3) and (x + 1/3, 2/3) around (1.5,
// 0.5), all faces of area 1/2.
const double kStripRadius = (std::sqrt(26.0) + std::sqrt(50.0) + std::sqrt(2.0)) / 18;

TEST(Compare, SquareSplitAgainstWhole) {
  // Two triangles of equal area: the scored segmentation splits them, the reference does not.
  const TriangleMesh m = test::square();
  for (bool area : {false, true}) {
    const SegmentationComparison c = compare(m, {0, 1}, {0, 0}, area);
    EXPECT_DOUBLE_EQ(c.rand_index, 0.0);  // the only pair of faces disagrees
    EXPECT_DOUBLE_EQ(c.rand_index_error, 1.0);
    EXPECT_DOUBLE_EQ(c.hamming_missing_rate, 0.5);  // the reference's region has half its area outside the best match
    EXPECT_DOUBLE_EQ(c.hamming_false_alarm_rate, 0.0);  // each scored region lies inside the reference's
    EXPECT_DOUBLE_EQ(c.hamming_distance, 0.25);
    EXPECT_DOUBLE_EQ(c.gce, 0.0);  // the segmentation refines the reference: no consistency error
    EXPECT_DOUBLE_EQ(c.lce, 0.0);
    EXPECT_FALSE(c.cut_discrepancy.has_value());  // the reference has no cut
  }
  EXPECT_THROW(compare(m, {0}, {0, 0}), InvalidArgument);
}

TEST(Compare, StripByHand) {
  // Squares 0 | 1 2 against 0 1 | 2, with labels that are not 0..k-1.
  const TriangleMesh m = strip({1, 1, 1});
  const Labels seg = {0, 0, 1, 1, 1, 1}, ref = {5, 5, 5, 5, -3, -3};
  const SegmentationComparison c = compare(m, seg, ref);
  // Pairs together: seg C(2,2) + C(4,2) = 7, ref 7, both 3 cells of 2 = 3; disagreeing 7 + 7 - 2 * 3 = 8 of 15.
  EXPECT_DOUBLE_EQ(c.rand_index_error, 8.0 / 15);
  EXPECT_DOUBLE_EQ(c.rand_index, 7.0 / 15);
  EXPECT_DOUBLE_EQ(c.hamming_missing_rate, 1.0 / 3);  // ref 5 has 2 of its 4 faces outside seg 0 or 1
  EXPECT_DOUBLE_EQ(c.hamming_false_alarm_rate, 1.0 / 3);
  EXPECT_DOUBLE_EQ(c.hamming_distance, 1.0 / 3);
  // E(seg, ref) per cell: 0, 1/2, 1/2; E(ref, seg): 1/2, 1/2, 0; two faces a cell.
  EXPECT_DOUBLE_EQ(c.gce, 2.0 / 6);
  EXPECT_DOUBLE_EQ(c.lce, 1.0 / 6);
  // Cuts at x = 1 and x = 2: every cut vertex is one unit edge from the other side's.
  ASSERT_TRUE(c.cut_discrepancy.has_value());
  EXPECT_NEAR(*c.cut_discrepancy, 1 / kStripRadius, 1e-15);

  // The same partitions with square 2 twice as wide: counted measures unchanged, area-weighted ones not.
  const TriangleMesh wide = strip({1, 1, 2});
  const SegmentationComparison counted = compare(wide, seg, ref), weighted = compare(wide, seg, ref, true);
  EXPECT_DOUBLE_EQ(counted.rand_index_error, 8.0 / 15);
  EXPECT_DOUBLE_EQ(counted.gce, 2.0 / 6);
  // Areas 1/2, 1/2, 1/2, 1/2, 1, 1 (total 4, squares 3): ordered pairs 16 - 3 = 13; seg regions 1 and 3, ref 2
  // and 2, cells 1, 1, 2: disagreeing (10 - 3) + (8 - 3) - 2 (6 - 3) = 6.
  EXPECT_DOUBLE_EQ(weighted.rand_index_error, 6.0 / 13);
  // E(seg, ref) per cell 0, 2/3, 1/3 and E(ref, seg) 1/2, 1/2, 0, for cells of area 1, 1, 2.
  EXPECT_DOUBLE_EQ(weighted.gce, 1.0 / 4);
  EXPECT_DOUBLE_EQ(weighted.lce, 1.0 / 8);
  for (const auto* x : {&counted, &weighted}) {  // Hamming weighs by area in both modes
    EXPECT_DOUBLE_EQ(x->hamming_missing_rate, 1.0 / 4);
    EXPECT_DOUBLE_EQ(x->hamming_false_alarm_rate, 1.0 / 4);
  }
}

TEST(Compare, CutDiscrepancyPoolsBothDirections) {
  // seg cuts at x = 1: C = {(1,0), (1,1)}. ref cuts out face 2, the lower triangle of square 1:
  // C = {(1,0), (2,0), (2,1)}. From seg: 0 + 1; from ref: 0 + 1 + 1. Pooled: 3 / 5 (two means would give 7/6).
  const TriangleMesh m = strip({1, 1, 1});
  const SegmentationComparison c = compare(m, {0, 0, 1, 1, 1, 1}, {0, 0, 1, 0, 0, 0});
  ASSERT_TRUE(c.cut_discrepancy.has_value());
  EXPECT_NEAR(*c.cut_discrepancy, 0.6 / kStripRadius, 1e-15);
  // Cuts on a boundary edge do not exist; identical cuts give 0.
  EXPECT_EQ(compare(m, {0, 0, 1, 1, 1, 1}, {4, 4, 2, 2, 2, 2}).cut_discrepancy, 0.0);
  EXPECT_FALSE(compare(m, {1, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 1, 1}).cut_discrepancy.has_value());
}

// ---- The definitions transcribed as plainly as possible, for meshes of a few thousand faces.

struct Reference {
  double ri, ri_weighted, rm, rf, gce, lce, gce_weighted, lce_weighted;
  std::optional<double> cd;
};

Reference by_definition(const TriangleMesh& m, const Labels& s1, const Labels& s2) {
  const std::size_t n = s1.size();
  std::vector<double> area(n);
  double total = 0;
  for (Index f = 0; f < n; ++f) total += (area[f] = face_area(m, f));
  Reference r{};
  // Rand index: every unordered pair of distinct faces.
  double agree = 0, pairs = 0, agree_w = 0, pairs_w = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool same = (s1[i] == s1[j]) == (s2[i] == s2[j]);
      agree += same, pairs += 1;
      agree_w += same * area[i] * area[j], pairs_w += area[i] * area[j];
    }
  r.ri = agree / pairs, r.ri_weighted = agree_w / pairs_w;
  // Region sets.
  std::map<std::int64_t, std::set<std::size_t>> r1, r2;
  for (std::size_t f = 0; f < n; ++f) r1[s1[f]].insert(f), r2[s2[f]].insert(f);
  auto measure = [&](const std::set<std::size_t>& s, bool weighted) {
    double x = 0;
    for (std::size_t f : s) x += weighted ? area[f] : 1.0;
    return x;
  };
  auto minus = [](const std::set<std::size_t>& a, const std::set<std::size_t>& b) {
    std::set<std::size_t> d;
    for (std::size_t f : a)
      if (!b.count(f)) d.insert(f);
    return d;
  };
  // Directional Hamming distance D_H(S1 => S2): over S2's regions, the area outside the best S1 region.
  auto hamming = [&](const auto& regions_scored, const auto& regions_over) {
    double d = 0;
    for (const auto& [l, region] : regions_over) {
      double best = 0;
      for (const auto& [k, other] : regions_scored) {
        double overlap = 0;
        for (std::size_t f : region) overlap += other.count(f) ? area[f] : 0.0;
        best = std::max(best, overlap);
      }
      d += measure(region, true) - best;
    }
    return d / total;
  };
  r.rm = hamming(r1, r2), r.rf = hamming(r2, r1);
  for (bool weighted : {false, true}) {
    double e12 = 0, e21 = 0, local = 0, norm = 0;
    std::map<std::pair<std::int64_t, std::int64_t>, std::pair<double, double>> memo;
    for (std::size_t f = 0; f < n; ++f) {
      auto it = memo.find({s1[f], s2[f]});
      if (it == memo.end()) {
        const auto& a = r1[s1[f]];
        const auto& b = r2[s2[f]];
        const double x12 = measure(minus(a, b), weighted) / measure(a, weighted);
        const double x21 = measure(minus(b, a), weighted) / measure(b, weighted);
        it = memo.emplace(std::pair{s1[f], s2[f]}, std::pair{x12, x21}).first;
      }
      const double w = weighted ? area[f] : 1.0;
      e12 += w * it->second.first, e21 += w * it->second.second;
      local += w * std::min(it->second.first, it->second.second), norm += w;
    }
    (weighted ? r.gce_weighted : r.gce) = std::min(e12, e21) / norm;
    (weighted ? r.lce_weighted : r.lce) = local / norm;
  }
  // Cut discrepancy: cut vertices from face pairs that share an edge, one Dijkstra from each cut vertex.
  std::map<std::pair<Index, Index>, std::vector<std::size_t>> edge_faces;
  for (std::size_t f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) {
      const Index a = m.triangles[f][k], b = m.triangles[f][(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  std::vector<std::vector<std::pair<Index, double>>> adjacent(m.num_vertices());
  std::set<Index> c1, c2;
  for (const auto& [e, faces] : edge_faces) {
    const double len = (m.positions[e.first] - m.positions[e.second]).norm();
    adjacent[e.first].push_back({e.second, len}), adjacent[e.second].push_back({e.first, len});
    for (std::size_t i = 1; i < faces.size(); ++i) {
      if (s1[faces[i]] != s1[faces[0]]) c1.insert(e.first), c1.insert(e.second);
      if (s2[faces[i]] != s2[faces[0]]) c2.insert(e.first), c2.insert(e.second);
    }
  }
  if (c1.empty() || c2.empty()) return r;
  auto nearest = [&](Index from, const std::set<Index>& to) {
    std::vector<double> d(m.num_vertices(), INFINITY);
    std::priority_queue<std::pair<double, Index>, std::vector<std::pair<double, Index>>, std::greater<>> q;
    d[from] = 0, q.push({0, from});
    while (!q.empty()) {
      const auto [dv, v] = q.top();
      q.pop();
      if (to.count(v)) return dv;
      if (dv > d[v]) continue;
      for (const auto& [w, len] : adjacent[v])
        if (dv + len < d[w]) d[w] = dv + len, q.push({d[w], w});
    }
    return double(INFINITY);
  };
  double sum = 0;
  for (Index v : c1) sum += nearest(v, c2);
  for (Index v : c2) sum += nearest(v, c1);
  Vec3 centre = Vec3::Zero();
  std::vector<Vec3> centroid(n);
  for (std::size_t f = 0; f < n; ++f) {
    const Triangle& t = m.triangles[f];
    centroid[f] = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    centre += area[f] * centroid[f];
  }
  centre /= total;
  double radius = 0;
  for (std::size_t f = 0; f < n; ++f) radius += area[f] * (centroid[f] - centre).norm();
  radius /= total;
  r.cd = sum / static_cast<double>(c1.size() + c2.size()) / radius;
  return r;
}

void expect_as_defined(const TriangleMesh& m, const Labels& s1, const Labels& s2) {
  const Reference want = by_definition(m, s1, s2);
  const SegmentationComparison c = compare(m, s1, s2), w = compare(m, s1, s2, true);
  EXPECT_NEAR(c.rand_index, want.ri, 1e-9);
  EXPECT_NEAR(c.rand_index_error, 1 - want.ri, 1e-9);
  EXPECT_NEAR(w.rand_index, want.ri_weighted, 1e-9);
  EXPECT_NEAR(c.hamming_missing_rate, want.rm, 1e-9);
  EXPECT_NEAR(c.hamming_false_alarm_rate, want.rf, 1e-9);
  EXPECT_NEAR(c.hamming_distance, (want.rm + want.rf) / 2, 1e-9);
  EXPECT_NEAR(w.hamming_distance, (want.rm + want.rf) / 2, 1e-9);
  EXPECT_NEAR(c.gce, want.gce, 1e-9);
  EXPECT_NEAR(c.lce, want.lce, 1e-9);
  EXPECT_NEAR(w.gce, want.gce_weighted, 1e-9);
  EXPECT_NEAR(w.lce, want.lce_weighted, 1e-9);
  ASSERT_EQ(c.cut_discrepancy.has_value(), want.cd.has_value());
  if (want.cd) {
    EXPECT_NEAR(*c.cut_discrepancy, *want.cd, 1e-9);
  }
  EXPECT_EQ(w.cut_discrepancy, c.cut_discrepancy);
}

// Labelings of the sphere example: its truth, octants, latitude bands, and noisy copies of these.
struct Case {
  TriangleMesh mesh;
  std::vector<Labels> labelings;
};

Case sphere_case(int levels) {
  const Example ex = make_example(ExampleShape::Sphere, {.levels = levels, .seed = 2});
  Case c{ex.mesh, {}};
  const Index nf = ex.mesh.num_faces();
  Labels truth(ex.face_truth.begin(), ex.face_truth.end()), octant(nf), band(nf), noisy(nf);
  std::mt19937 rng(7);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = ex.mesh.triangles[f];
    const Vec3 p = (ex.mesh.positions[t[0]] + ex.mesh.positions[t[1]] + ex.mesh.positions[t[2]]) / 3.0;
    octant[f] = (p.x() > 0) + 2 * (p.y() > 0) + 4 * (p.z() > 0.2) - 1000;  // 8 segments, non-contiguous names
    band[f] = static_cast<std::int64_t>(std::floor(3 * p.normalized().z())) * 1'000'000'007LL;
    noisy[f] = rng() % 50 == 0 ? static_cast<std::int64_t>(rng() % 5) : octant[f];
  }
  c.labelings = {truth, octant, band, noisy};
  return c;
}

TEST(Compare, AgreesWithTheDefinitionsOnThousandsOfFaces) {
  const Case c = sphere_case(4);  // 5120 faces
  ASSERT_EQ(c.mesh.num_faces(), 5120u);
  for (std::size_t i = 0; i < c.labelings.size(); ++i)
    for (std::size_t j = 0; j < c.labelings.size(); ++j) {
      SCOPED_TRACE(testing::Message() << "labelings " << i << " and " << j);
      expect_as_defined(c.mesh, c.labelings[i], c.labelings[j]);
    }
}

TEST(Compare, RelabellingInvarianceAndSymmetry) {
  const Case c = sphere_case(3);
  std::mt19937 rng(3);
  for (const Labels& a : c.labelings)
    for (const Labels& b : c.labelings) {
      // Rename every region of both by a random injective map (negative and large values included).
      std::map<std::int64_t, std::int64_t> rename;
      auto renamed = [&](const Labels& l) {
        Labels out(l.size());
        for (std::size_t f = 0; f < l.size(); ++f) {
          auto it = rename.find(l[f]);
          if (it == rename.end())
            it = rename.emplace(l[f], static_cast<std::int64_t>(rng() % 2'000'000) * 4'000'000'000LL - 7 * l[f]).first;
          out[f] = it->second;
        }
        return out;
      };
      for (bool area : {false, true}) {
        const SegmentationComparison ab = compare(c.mesh, a, b, area), ba = compare(c.mesh, b, a, area);
        const SegmentationComparison re = compare(c.mesh, renamed(a), renamed(b), area);
        for (const auto* x : {&ba, &re}) {
          EXPECT_NEAR(x->rand_index, ab.rand_index, 1e-12);
          EXPECT_NEAR(x->hamming_distance, ab.hamming_distance, 1e-12);
          EXPECT_NEAR(x->gce, ab.gce, 1e-12);
          EXPECT_NEAR(x->lce, ab.lce, 1e-12);
          ASSERT_EQ(x->cut_discrepancy.has_value(), ab.cut_discrepancy.has_value());
          if (ab.cut_discrepancy) {
            EXPECT_NEAR(*x->cut_discrepancy, *ab.cut_discrepancy, 1e-12);
          }
        }
        EXPECT_NEAR(ba.hamming_missing_rate, ab.hamming_false_alarm_rate, 1e-12);  // Rm and Rf trade places
        EXPECT_NEAR(ba.hamming_false_alarm_rate, ab.hamming_missing_rate, 1e-12);
        EXPECT_NEAR(re.hamming_missing_rate, ab.hamming_missing_rate, 1e-12);
      }
    }
}

TEST(Compare, IdenticalPartitionsScorePerfectly) {
  const Case c = sphere_case(3);
  for (const Labels& a : c.labelings) {
    Labels b(a.size());
    for (std::size_t f = 0; f < a.size(); ++f) b[f] = -3 * a[f] + 11;
    const SegmentationComparison x = compare(c.mesh, a, b);
    EXPECT_EQ(x.rand_index, 1.0);
    EXPECT_EQ(x.rand_index_error, 0.0);
    EXPECT_EQ(x.hamming_distance, 0.0);
    EXPECT_EQ(x.gce, 0.0);
    EXPECT_EQ(x.lce, 0.0);
    EXPECT_EQ(x.cut_discrepancy, 0.0);
  }
}

TEST(Compare, MeanOverReferencesLeavesOutMissingCutDiscrepancies) {
  SegmentationComparison a, b, c;
  a.rand_index = 0.5, a.rand_index_error = 0.5, a.gce = 0.2, a.cut_discrepancy = 0.3;
  b.rand_index = 1.0, b.rand_index_error = 0.0, b.gce = 0.0;  // no cut discrepancy
  c.rand_index = 0.75, c.rand_index_error = 0.25, c.gce = 0.1, c.cut_discrepancy = 0.5;
  const std::vector<SegmentationComparison> all = {a, b, c};
  const ComparisonMean m = mean_comparison(all);
  EXPECT_EQ(m.count, 3u);
  EXPECT_EQ(m.cut_discrepancy_count, 2u);
  EXPECT_DOUBLE_EQ(m.mean.rand_index, 0.75);
  EXPECT_DOUBLE_EQ(m.mean.rand_index_error, 0.25);
  EXPECT_DOUBLE_EQ(m.mean.gce, 0.1);
  EXPECT_DOUBLE_EQ(*m.mean.cut_discrepancy, 0.4);
  EXPECT_FALSE(mean_comparison(std::vector<SegmentationComparison>{b}).mean.cut_discrepancy.has_value());
  EXPECT_THROW(mean_comparison({}), InvalidArgument);
}

}  // namespace
