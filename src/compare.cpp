// Segmentation comparison measures of the Princeton Segmentation Benchmark, with its evaluator's conventions.
//
// Based on: X. Chen, A. Golovinskiy & T. Funkhouser, "A benchmark for 3D mesh segmentation", ACM TOG 28(3), 2009
// (Rand index, Hamming distance with Rm and Rf, consistency errors, cut discrepancy); D. Martin, C. Fowlkes,
// D. Tal & J. Malik, "A database of human segmented natural images...", ICCV 2001 (GCE, LCE); W. M. Rand,
// "Objective criteria for the evaluation of clustering methods", JASA 1971.

#include <rugosa/compare.hpp>
#include <rugosa/errors.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <tuple>
#include <unordered_map>

namespace rugosa {
namespace {

// Labels renamed 0..k-1 in order of first appearance; `count` gets k.
std::vector<std::uint32_t> dense_labels(std::span<const std::int64_t> labels, std::uint32_t& count) {
  std::unordered_map<std::int64_t, std::uint32_t> id;
  id.reserve(64);
  std::vector<std::uint32_t> out(labels.size());
  for (std::size_t f = 0; f < labels.size(); ++f)
    out[f] = id.try_emplace(labels[f], static_cast<std::uint32_t>(id.size())).first->second;
  count = static_cast<std::uint32_t>(id.size());
  return out;
}

// Region sizes of both labelings and of their intersections, as face counts and as areas.
struct Contingency {
  std::vector<std::uint32_t> seg, ref;  // dense labels
  std::vector<std::uint64_t> seg_count, ref_count;
  std::vector<double> seg_area, ref_area;
  // Cells (seg region, ref region) that hold faces, and the cell of every face.
  std::vector<std::uint64_t> cell_count;
  std::vector<double> cell_area;
  std::vector<std::array<std::uint32_t, 2>> cell_regions;
  std::vector<std::uint32_t> cell_of_face;
};

Contingency contingency(std::span<const std::int64_t> seg, std::span<const std::int64_t> ref,
                        const std::vector<double>& area) {
  Contingency c;
  std::uint32_t ks = 0, kr = 0;
  c.seg = dense_labels(seg, ks);
  c.ref = dense_labels(ref, kr);
  c.seg_count.assign(ks, 0), c.ref_count.assign(kr, 0);
  c.seg_area.assign(ks, 0.0), c.ref_area.assign(kr, 0.0);
  std::unordered_map<std::uint64_t, std::uint32_t> cell;
  c.cell_of_face.resize(seg.size());
  for (std::size_t f = 0; f < seg.size(); ++f) {
    const std::uint32_t a = c.seg[f], b = c.ref[f];
    const auto [it, added] = cell.try_emplace(std::uint64_t{a} * kr + b, static_cast<std::uint32_t>(cell.size()));
    if (added) c.cell_regions.push_back({a, b}), c.cell_count.push_back(0), c.cell_area.push_back(0);
    c.cell_of_face[f] = it->second;
    ++c.cell_count[it->second], ++c.seg_count[a], ++c.ref_count[b];
    c.cell_area[it->second] += area[f], c.seg_area[a] += area[f], c.ref_area[b] += area[f];
  }
  return c;
}

std::uint64_t pairs_of(std::uint64_t n) { return n * (n - 1) / 2; }

// Face pairs that one labeling puts together and the other apart, over all face pairs: 1 - RI.
double rand_error_counted(const Contingency& c, std::uint64_t n) {
  if (n < 2) return 0;
  // Exact in 64 bits for n < 2^32: every sum is at most n (n - 1) / 2.
  std::uint64_t together_seg = 0, together_ref = 0, together_both = 0;
  for (std::uint64_t x : c.seg_count) together_seg += pairs_of(x);
  for (std::uint64_t x : c.ref_count) together_ref += pairs_of(x);
  for (std::uint64_t x : c.cell_count) together_both += pairs_of(x);
  const std::uint64_t disagree = together_seg + together_ref - 2 * together_both;
  return static_cast<double>(disagree) / static_cast<double>(pairs_of(n));
}

double rand_error_weighted(const Contingency& c, const std::vector<double>& area, double total) {
  // Ordered pairs of distinct faces weighted by area products: sum of squared region areas less each face's square.
  double self = 0, seg = 0, ref = 0, both = 0;
  for (double x : area) self += x * x;
  for (double x : c.seg_area) seg += x * x;
  for (double x : c.ref_area) ref += x * x;
  for (double x : c.cell_area) both += x * x;
  const double pairs = total * total - self;
  if (!(pairs > 0)) return 0;
  return std::clamp(((seg - self) + (ref - self) - 2 * (both - self)) / pairs, 0.0, 1.0);
}

// Sum over `regions` (the regions of one labeling) of each region's area outside the region of the other labeling
// that overlaps it most: the directional Hamming distance.
double directional_hamming(const Contingency& c, const std::vector<double>& region_area, int side) {
  std::vector<double> best(region_area.size(), 0.0);
  for (std::size_t k = 0; k < c.cell_area.size(); ++k) {
    double& b = best[c.cell_regions[k][side]];
    b = std::max(b, c.cell_area[k]);
  }
  double outside = 0;
  for (std::size_t r = 0; r < region_area.size(); ++r) outside += region_area[r] - best[r];
  return outside;
}

// GCE and LCE with every face weighted by w (1 or its area); the sizes are the same weights summed per region.
template <class Size>
std::pair<double, double> consistency_errors(const Contingency& c, const std::vector<Size>& seg_size,
                                             const std::vector<Size>& ref_size, const std::vector<Size>& cell_size,
                                             double total) {
  // Every face of a cell has the same E values, so the sums over faces are sums over cells times their size.
  double sum12 = 0, sum21 = 0, local = 0;
  for (std::size_t k = 0; k < cell_size.size(); ++k) {
    const double x = static_cast<double>(cell_size[k]);
    const double s = static_cast<double>(seg_size[c.cell_regions[k][0]]);
    const double r = static_cast<double>(ref_size[c.cell_regions[k][1]]);
    const double e12 = s > 0 ? (s - x) / s : 0, e21 = r > 0 ? (r - x) / r : 0;
    sum12 += x * e12, sum21 += x * e21, local += x * std::min(e12, e21);
  }
  if (!(total > 0)) return {0, 0};
  return {std::min(sum12, sum21) / total, local / total};
}

// Ends of the edges whose faces do not all have the same label.
std::vector<bool> cut_vertices(const MeshTopology& t, const std::vector<std::uint32_t>& label) {
  std::vector<bool> cut(t.num_vertices(), false);
  auto mark = [&](Index e) { cut[t.edges[e][0]] = cut[t.edges[e][1]] = true; };
  for (Index e = 0; e < t.num_edges(); ++e) {
    const auto [f0, f1] = t.edge_faces[e];
    if (f1 != kInvalidIndex && label[f0] != label[f1]) mark(e);
  }
  for (const auto& [e, f] : t.extra_edge_faces)
    if (label[f] != label[t.edge_faces[e][0]]) mark(e);
  return cut;
}

// Shortest distance along edges from every vertex to the nearest vertex with source[v] (multi-source Dijkstra).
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

// The area-weighted mean distance of face centroids to the area-weighted centroid of the surface.
double average_radius(const TriangleMesh& m, const std::vector<double>& area, double total) {
  const Vec3 centre = surface_centroid(m);
  double radius = 0;
  for (Index f = 0; f < m.num_faces(); ++f) radius += area[f] * (face_centroid(m, f) - centre).norm();
  return radius / total;
}

std::optional<double> cut_discrepancy(const TriangleMesh& m, const Contingency& c, const std::vector<double>& area,
                                      double total) {
  const MeshTopology t = build_topology(m);
  const std::vector<bool> cut_seg = cut_vertices(t, c.seg), cut_ref = cut_vertices(t, c.ref);
  const bool any_seg = std::find(cut_seg.begin(), cut_seg.end(), true) != cut_seg.end();
  const bool any_ref = std::find(cut_ref.begin(), cut_ref.end(), true) != cut_ref.end();
  if (!any_seg || !any_ref) return std::nullopt;
  double sum = 0;
  std::size_t count = 0;
  for (const auto& [from, to] : {std::pair{&cut_seg, &cut_ref}, std::pair{&cut_ref, &cut_seg}}) {
    const std::vector<double> d = distance_to(m, t, *to);
    for (Index v = 0; v < m.num_vertices(); ++v)
      if ((*from)[v] && std::isfinite(d[v])) sum += d[v], ++count;
  }
  const double radius = average_radius(m, area, total);
  if (count == 0 || !(radius > 0)) return std::nullopt;
  return sum / static_cast<double>(count) / radius;
}

}  // namespace

SegmentationComparison compare_segmentations(const TriangleMesh& mesh, std::span<const std::int64_t> seg,
                                             std::span<const std::int64_t> ref, const CompareOptions& options) {
  const Index nf = mesh.num_faces();
  if (seg.size() != nf || ref.size() != nf)
    throw InvalidArgument("compare: " + std::to_string(seg.size()) + " and " + std::to_string(ref.size()) +
                          " labels for " + std::to_string(nf) + " faces");
  SegmentationComparison r;
  if (nf == 0) return r;
  std::vector<double> area(nf);
  double total = 0;
  for (Index f = 0; f < nf; ++f) total += (area[f] = face_area(mesh, f));
  if (!(total > 0) || !std::isfinite(total))
    throw InvalidArgument("compare: the mesh's faces have no finite area to weigh regions by");
  const Contingency c = contingency(seg, ref, area);

  if (options.area_weighted) {
    r.rand_index_error = rand_error_weighted(c, area, total);
    std::tie(r.gce, r.lce) = consistency_errors(c, c.seg_area, c.ref_area, c.cell_area, total);
  } else {
    r.rand_index_error = rand_error_counted(c, nf);
    std::tie(r.gce, r.lce) = consistency_errors(c, c.seg_count, c.ref_count, c.cell_count, nf);
  }
  r.rand_index = 1 - r.rand_index_error;
  // Rm sums over the reference's regions (side 1 of a cell), Rf over the scored segmentation's (side 0).
  r.hamming_missing_rate = directional_hamming(c, c.ref_area, 1) / total;
  r.hamming_false_alarm_rate = directional_hamming(c, c.seg_area, 0) / total;
  r.hamming_distance = 0.5 * (r.hamming_missing_rate + r.hamming_false_alarm_rate);
  r.cut_discrepancy = cut_discrepancy(mesh, c, area, total);
  return r;
}

SegmentationComparison compare_segmentations(const TriangleMesh& mesh, std::span<const std::int32_t> seg,
                                             std::span<const std::int32_t> ref, const CompareOptions& options) {
  const std::vector<std::int64_t> s(seg.begin(), seg.end()), r(ref.begin(), ref.end());
  return compare_segmentations(mesh, std::span<const std::int64_t>(s), std::span<const std::int64_t>(r), options);
}

ComparisonMean mean_comparison(std::span<const SegmentationComparison> comparisons) {
  if (comparisons.empty()) throw InvalidArgument("mean_comparison: no comparison to average");
  ComparisonMean m;
  SegmentationComparison& s = m.mean;
  s.rand_index = 0;
  double cd = 0;
  for (const SegmentationComparison& c : comparisons) {
    s.rand_index += c.rand_index, s.rand_index_error += c.rand_index_error;
    s.hamming_distance += c.hamming_distance, s.hamming_missing_rate += c.hamming_missing_rate;
    s.hamming_false_alarm_rate += c.hamming_false_alarm_rate, s.gce += c.gce, s.lce += c.lce;
    if (c.cut_discrepancy) cd += *c.cut_discrepancy, ++m.cut_discrepancy_count;
  }
  m.count = comparisons.size();
  const double n = static_cast<double>(m.count);
  for (double* x : {&s.rand_index, &s.rand_index_error, &s.hamming_distance, &s.hamming_missing_rate,
                    &s.hamming_false_alarm_rate, &s.gce, &s.lce})
    *x /= n;
  if (m.cut_discrepancy_count > 0) s.cut_discrepancy = cd / static_cast<double>(m.cut_discrepancy_count);
  return m;
}

}  // namespace rugosa
