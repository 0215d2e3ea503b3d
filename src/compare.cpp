// Segmentation comparison measures of the Princeton Segmentation Benchmark.
//
// Based on: X. Chen, A. Golovinskiy & T. Funkhouser, "A benchmark for 3D mesh segmentation", ACM TOG 28(3), 2009
// (Rand index, Hamming distance with Rm and Rf, consistency errors, cut discrepancy); D. Martin, C. Fowlkes,
// D. Tal & J. Malik, ICCV 2001 (GCE, LCE).

#include <rugosa/compare.hpp>
#include <rugosa/errors.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>

namespace rugosa {
namespace {

// Distance along edges from every vertex to the nearest source vertex (multi-source Dijkstra).
std::vector<double> distance_to(const TriangleMesh& m, const MeshTopology& t, const std::vector<bool>& source) {
  std::vector<double> d(m.num_vertices(), INFINITY);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (source[v]) d[v] = 0, q.push({0, v});
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (Index e : t.edges_of(v)) {
      const Index w = t.other_vertex(e, v);
      const double nd = dv + (m.positions[v] - m.positions[w]).norm();
      if (nd < d[w]) d[w] = nd, q.push({nd, w});
    }
  }
  return d;
}

// Vertices on a border between two regions, and each one's share of border length.
std::vector<double> border_weight(const TriangleMesh& m, const MeshTopology& t, const std::vector<std::int32_t>& l) {
  std::vector<double> w(m.num_vertices(), 0.0);
  for (Index e = 0; e < t.num_edges(); ++e) {
    const Index f2 = t.edge_faces[e][1];
    if (f2 == kInvalidIndex || l[t.edge_faces[e][0]] == l[f2]) continue;
    const double len = (m.positions[t.edges[e][0]] - m.positions[t.edges[e][1]]).norm();
    w[t.edges[e][0]] += len / 2;
    w[t.edges[e][1]] += len / 2;
  }
  return w;
}

}  // namespace

SegmentationComparison compare_segmentations(const TriangleMesh& mesh, const std::vector<std::int32_t>& a,
                                             const std::vector<std::int32_t>& b) {
  const Index nf = mesh.num_faces();
  if (a.size() != nf || b.size() != nf)
    throw InvalidArgument("compare: " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                          " labels for " + std::to_string(nf) + " faces");
  SegmentationComparison r;
  if (nf == 0) return r;
  std::vector<double> area(nf);
  double total = 0;
  for (Index f = 0; f < nf; ++f) total += (area[f] = face_area(mesh, f));
  // Contingency table of region areas.
  std::map<std::pair<int, int>, double> joint;
  std::map<int, double> sa, sb;
  for (Index f = 0; f < nf; ++f) {
    joint[{a[f], b[f]}] += area[f];
    sa[a[f]] += area[f];
    sb[b[f]] += area[f];
  }
  // Rand index over face pairs weighted by area products (pairs of a face with itself excluded).
  double same_both = 0, same_a = 0, same_b = 0, self = 0;
  for (const auto& [k, x] : joint) same_both += x * x;
  for (const auto& [k, x] : sa) same_a += x * x;
  for (const auto& [k, x] : sb) same_b += x * x;
  for (double x : area) self += x * x;
  const double pairs = total * total - self;
  const double agree = pairs - (same_a - self) - (same_b - self) + 2 * (same_both - self);
  r.rand_index = pairs > 0 ? agree / pairs : 1.0;
  // Hamming distance: each region's area outside its best-overlapping region of the other labeling.
  auto directional = [&](bool a_regions) {
    std::map<int, double> best;
    for (const auto& [k, x] : joint) {
      double& v = best[a_regions ? k.first : k.second];
      v = std::max(v, x);
    }
    double outside = 0;
    for (const auto& [region, x] : a_regions ? sa : sb) outside += x - best[region];
    return outside / total;
  };
  r.missing_rate = directional(true);
  r.false_alarm_rate = directional(false);
  r.hamming = 0.5 * (r.missing_rate + r.false_alarm_rate);
  // Consistency errors: E(S1, S2, f) = |R1(f) \ R2(f)| / |R1(f)|, averaged with area weights.
  double e12 = 0, e21 = 0, local = 0;
  for (const auto& [k, x] : joint) {
    const double x12 = (sa[k.first] - x) / sa[k.first], x21 = (sb[k.second] - x) / sb[k.second];
    e12 += x * x12;
    e21 += x * x21;
    local += x * std::min(x12, x21);
  }
  r.gce = std::min(e12, e21) / total;
  r.lce = local / total;
  // Cut discrepancy.
  const MeshTopology t = build_topology(mesh);
  const std::vector<double> wa = border_weight(mesh, t, a), wb = border_weight(mesh, t, b);
  Vec3 centroid = Vec3::Zero();
  for (Index f = 0; f < nf; ++f) {
    const Triangle& tri = mesh.triangles[f];
    centroid += area[f] * (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0;
  }
  centroid /= total;
  double radius = 0;
  for (Index f = 0; f < nf; ++f) {
    const Triangle& tri = mesh.triangles[f];
    radius += area[f] * ((mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0 - centroid).norm();
  }
  radius /= total;
  auto mean_distance = [&](const std::vector<double>& from, const std::vector<double>& to) {
    std::vector<bool> source(mesh.num_vertices());
    bool any = false;
    for (Index v = 0; v < mesh.num_vertices(); ++v) any |= (source[v] = to[v] > 0);
    double sw = 0, sd = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v) sw += from[v];
    if (sw == 0) return 0.0;
    if (!any) return std::numeric_limits<double>::infinity();
    const std::vector<double> d = distance_to(mesh, t, source);
    for (Index v = 0; v < mesh.num_vertices(); ++v)
      if (from[v] > 0) sd += from[v] * (std::isfinite(d[v]) ? d[v] : 2 * radius);
    return sd / sw;
  };
  const double dab = mean_distance(wa, wb), dba = mean_distance(wb, wa);
  const bool none_a = std::all_of(wa.begin(), wa.end(), [](double x) { return x == 0; });
  const bool none_b = std::all_of(wb.begin(), wb.end(), [](double x) { return x == 0; });
  if (none_a && none_b)
    r.cut_discrepancy = 0;
  else if (none_a || none_b)
    r.cut_discrepancy = 1;  // one has cuts, the other none: no distance to measure; by convention 1
  else
    r.cut_discrepancy = radius > 0 ? (dab + dba) / radius : 0;
  return r;
}

}  // namespace rugosa
