// Roughness segmentation of one level.
//
// Based on:
//   G. Lavoue, F. Dupont & A. Baskurt, "A new CAD mesh segmentation method, based on curvature tensor analysis",
//   Computer-Aided Design 37(10), 2005 (K-means on vertices, region growing from seed triangles, region merging
//   on an adjacency graph with D_ij = descriptor x neighbourhood x size), as described, with the re-implementation
//   it was read from, in ../shared/docs/algorithms.md section 7;
//   C. Roudet, F. Dupont & A. Baskurt, SPIE VCIP 2007, sections 3.3.2-3.3.3 (roughness instead of curvature);
//   D. Arthur & S. Vassilvitskii, "k-means++: the advantages of careful seeding", SODA 2007.

#include <rugosa/errors.hpp>
#include <rugosa/segmentation.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace rugosa {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t x = (state += 0x9e3779b97f4a7c15ULL);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }

double distance2(std::span<const double> a, std::span<const double> b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return s;
}

int nearest(std::span<const double> x, const std::vector<std::vector<double>>& centroids) {
  int best = 0;
  double bd = INFINITY;
  for (std::size_t c = 0; c < centroids.size(); ++c) {
    const double d = distance2(x, centroids[c]);
    if (d < bd) bd = d, best = static_cast<int>(c);
  }
  return best;
}

void recompute(const Features& f, const std::vector<int>& label, std::vector<std::vector<double>>& centroids) {
  std::vector<std::vector<double>> sum(centroids.size(), std::vector<double>(f.dimension, 0.0));
  std::vector<std::size_t> count(centroids.size(), 0);
  for (Index v = 0; v < f.size(); ++v) {
    ++count[label[v]];
    for (int k = 0; k < f.dimension; ++k) sum[label[v]][k] += f.row(v)[k];
  }
  for (std::size_t c = 0; c < centroids.size(); ++c)
    if (count[c] > 0)
      for (int k = 0; k < f.dimension; ++k) centroids[c][k] = sum[c][k] / static_cast<double>(count[c]);
}

// Lloyd's iterations until no label changes. Each pass assigns the vertices and sums them per cluster at once
// (the sums in vertex order, as recompute() makes them): one pass over the features per iteration, not two.
int lloyd(const Features& f, std::vector<int>& label, std::vector<std::vector<double>>& centroids, int max_iterations) {
  const std::size_t K = centroids.size(), dim = static_cast<std::size_t>(f.dimension);
  std::vector<double> sum(K * dim);
  std::vector<std::size_t> count(K);
  int it = 0;
  for (; it < max_iterations; ++it) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(count.begin(), count.end(), 0);
    bool changed = false;
    for (Index v = 0; v < f.size(); ++v) {
      const std::span<const double> x = f.row(v);
      const int c = nearest(x, centroids);
      if (c != label[v]) label[v] = c, changed = true;
      ++count[c];
      for (std::size_t k = 0; k < dim; ++k) sum[c * dim + k] += x[k];
    }
    for (std::size_t c = 0; c < K; ++c)
      if (count[c] > 0)
        for (std::size_t k = 0; k < dim; ++k) centroids[c][k] = sum[c * dim + k] / static_cast<double>(count[c]);
    if (!changed) break;
  }
  return it;
}

// A row's first two features (the second 0 for one feature) and its index: what sorting rows by value reads.
struct RowKey {
  double first, second;
  Index row;
};

// Sorts keys[0, m) by (first, second), then by `rest` (the whole rows) where both tie. Linear time, about: a
// counting sort into about m / 4 equal intervals of the first feature (of the second where all first features
// are equal), then the same within each interval that holds more than a few keys, down to intervals of equal
// keys. The intervals adapt to skewed values (most keys in a few intervals), where one level of intervals
// left large comparison sorts. `tmp` has room for m keys. A level that does not split its keys enough (every
// key but a few in one interval, deep down) ends in a comparison sort: never worse than m log m.
template <typename Rest>
void sort_row_keys(RowKey* keys, std::size_t m, RowKey* tmp, bool more, Rest rest, int depth = 0) {
  auto key_less = [&](const RowKey& a, const RowKey& b) {
    if (a.first != b.first) return a.first < b.first;
    if (a.second != b.second) return a.second < b.second;
    return more && rest(a.row, b.row);
  };
  if (m < 2) return;
  if (m <= 32 || depth > 24) {
    std::sort(keys, keys + m, key_less);
    return;
  }
  double lo = keys[0].first, hi = lo, lo2 = keys[0].second, hi2 = lo2;
  for (std::size_t i = 1; i < m; ++i) {
    lo = std::min(lo, keys[i].first), hi = std::max(hi, keys[i].first);
    lo2 = std::min(lo2, keys[i].second), hi2 = std::max(hi2, keys[i].second);
  }
  const bool by_first = hi > lo;
  if (!by_first && !(hi2 > lo2)) {  // all keys equal
    if (more) std::sort(keys, keys + m, key_less);
    return;
  }
  const double low = by_first ? lo : lo2;
  const std::size_t buckets = m / 4 + 1;
  const double scale = static_cast<double>(buckets) / (by_first ? hi - lo : hi2 - lo2);
  if (!std::isfinite(scale)) {
    std::sort(keys, keys + m, key_less);
    return;
  }
  // (x - low) * scale does not decrease with x (both roundings are monotone), so neither does the bucket.
  auto bucket = [&](const RowKey& k) {
    return std::min<std::size_t>(buckets - 1,
                                 static_cast<std::size_t>(((by_first ? k.first : k.second) - low) * scale));
  };
  std::vector<std::uint32_t> start(buckets + 1, 0);
  for (std::size_t i = 0; i < m; ++i) ++start[bucket(keys[i]) + 1];
  std::size_t largest = 0;
  for (std::size_t b = 0; b < buckets; ++b)
    largest = std::max<std::size_t>(largest, start[b + 1]), start[b + 1] += start[b];
  if (largest > m - m / 8 && depth > 2) {  // barely split: no faster than a comparison sort from here
    std::sort(keys, keys + m, key_less);
    return;
  }
  std::vector<std::uint32_t> cursor(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < m; ++i) tmp[cursor[bucket(keys[i])]++] = keys[i];
  std::copy(tmp, tmp + m, keys);
  for (std::size_t b = 0; b < buckets; ++b)
    sort_row_keys(keys + start[b], start[b + 1] - start[b], tmp + start[b], more, rest, depth + 1);
}

// The rows of f in lexicographic order (equal rows in any order): their keys bucketed by sort_row_keys(),
// which reads a row at random only where the first two features tie. Features that are not all finite get a
// comparison sort of the rows.
std::vector<Index> rows_in_order(const Features& f) {
  const Index n = f.size();
  auto less = [&](Index a, Index b) {
    const auto ra = f.row(a), rb = f.row(b);
    return std::lexicographical_compare(ra.begin(), ra.end(), rb.begin(), rb.end());
  };
  std::vector<Index> order(n);
  const bool finite =
      std::all_of(f.values.begin(), f.values.end(), [](double x) { return std::isfinite(x); });
  if (!finite || n < 64) {
    std::iota(order.begin(), order.end(), Index{0});
    std::sort(order.begin(), order.end(), less);
    return order;
  }
  const auto keys = std::make_unique_for_overwrite<RowKey[]>(n),
             tmp = std::make_unique_for_overwrite<RowKey[]>(n);
  for (Index i = 0; i < n; ++i) {
    const double* x = f.values.data() + std::size_t{i} * f.dimension;
    keys[i] = {x[0], f.dimension > 1 ? x[1] : 0.0, i};
  }
  sort_row_keys(keys.get(), n, tmp.get(), f.dimension > 2, less);
  for (Index i = 0; i < n; ++i) order[i] = keys[i].row;
  return order;
}

Vec3 edge_vector(const TriangleMesh& m, const MeshTopology& t, Index e) {
  return m.positions[t.edges[e][1]] - m.positions[t.edges[e][0]];
}

}  // namespace

Clustering kmeans(const Features& f, const KMeansOptions& options) {
  const Index n = f.size();
  if (options.clusters < 1) throw InvalidArgument("the number of clusters must be at least 1");
  if (n == 0 || f.dimension == 0) throw InvalidArgument("k-means needs at least one vertex and one feature");
  // k-means++ seeding over the points sorted by value, so that the vertex numbering does not matter.
  const std::vector<Index> order = rows_in_order(f);
  std::uint64_t rng = options.seed;
  std::vector<std::vector<double>> centroids;
  std::vector<double> d2(n, INFINITY);
  const Index first = order[static_cast<Index>(splitmix64(rng) % n)];
  centroids.emplace_back(f.row(first).begin(), f.row(first).end());
  while (static_cast<int>(centroids.size()) < options.clusters) {
    double total = 0;
    for (Index i = 0; i < n; ++i) total += (d2[i] = std::min(d2[i], distance2(f.row(order[i]), centroids.back())));
    if (total <= 0) break;  // fewer distinct points than clusters
    double target = uniform01(rng) * total;
    Index pick = order[n - 1];
    for (Index i = 0; i < n; ++i)
      if ((target -= d2[i]) <= 0) {
        pick = order[i];
        break;
      }
    centroids.emplace_back(f.row(pick).begin(), f.row(pick).end());
  }
  Clustering out;
  out.label.assign(n, -1);
  out.iterations = lloyd(f, out.label, centroids, options.max_iterations);

  // Regularisation: merge close clusters, dissolve small ones, then re-assign.
  bool changed = true;
  while (changed && centroids.size() > 1) {
    changed = false;
    std::vector<std::size_t> count(centroids.size(), 0);
    for (int l : out.label) ++count[l];
    int drop = -1;
    for (std::size_t a = 0; a < centroids.size() && drop < 0; ++a)
      for (std::size_t b = a + 1; b < centroids.size() && drop < 0; ++b)
        if (std::sqrt(distance2(centroids[a], centroids[b])) < options.merge_distance)
          drop = static_cast<int>(count[a] < count[b] ? a : b);
    for (std::size_t c = 0; c < centroids.size() && drop < 0; ++c)
      if (static_cast<double>(count[c]) < options.min_fraction * n) drop = static_cast<int>(c);
    if (drop >= 0) {
      centroids.erase(centroids.begin() + drop);
      for (Index v = 0; v < n; ++v) out.label[v] = nearest(f.row(v), centroids);
      recompute(f, out.label, centroids);
      out.iterations += lloyd(f, out.label, centroids, options.max_iterations);
      changed = true;
    }
  }
  // Number clusters by increasing first feature.
  std::vector<int> by_value(centroids.size());
  std::iota(by_value.begin(), by_value.end(), 0);
  std::sort(by_value.begin(), by_value.end(), [&](int a, int b) { return centroids[a][0] < centroids[b][0]; });
  std::vector<int> rank(by_value.size());
  for (std::size_t i = 0; i < by_value.size(); ++i) rank[by_value[i]] = static_cast<int>(i);
  for (int& l : out.label) l = rank[l];
  for (int c : by_value) out.centroid.push_back(centroids[c]);
  out.count = static_cast<int>(centroids.size());
  return out;
}

ClusterCountChoice choose_cluster_count(const Features& f, int max_clusters, std::uint64_t seed) {
  if (max_clusters < 1) throw InvalidArgument("the most clusters to consider must be at least 1");
  const Index all = f.size();
  const int d = f.dimension;
  if (all == 0 || d == 0) throw InvalidArgument("choosing a cluster count needs at least one vertex and one feature");
  // The sample, in sorted order so that the numbering does not matter.
  const std::vector<Index> order = rows_in_order(f);
  const Index step = std::max<Index>(1, all / 100000);
  Features x;
  x.dimension = d;
  for (Index i = 0; i < all; i += step) x.values.insert(x.values.end(), f.row(order[i]).begin(), f.row(order[i]).end());
  const Index n = x.size();
  std::vector<double> mean(d, 0.0), spread(d, 0.0);
  for (Index i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) mean[k] += x.row(i)[k] / n;
  for (Index i = 0; i < n; ++i)
    for (int k = 0; k < d; ++k) spread[k] += (x.row(i)[k] - mean[k]) * (x.row(i)[k] - mean[k]) / n;
  std::vector<double> floor(d);
  for (int k = 0; k < d; ++k) floor[k] = std::max(1e-4 * spread[k], 1e-12);
  ClusterCountChoice out;
  constexpr double kLog2Pi = 1.8378770664093453;
  for (int K = 1; K <= max_clusters; ++K) {
    // Start from k-means without its regularisation, then EM.
    const Clustering start = kmeans(x, {.clusters = K, .seed = seed, .merge_distance = 0, .min_fraction = 0});
    const int k_used = start.count;
    std::vector<double> w(k_used, 0.0), mu(std::size_t(k_used) * d, 0.0), var(std::size_t(k_used) * d, 0.0);
    std::vector<double> resp(std::size_t(n) * k_used, 0.0);
    for (Index i = 0; i < n; ++i) resp[std::size_t(i) * k_used + start.label[i]] = 1;
    double log_likelihood = -INFINITY;
    for (int iteration = 0; iteration < 200; ++iteration) {
      // M step.
      std::fill(w.begin(), w.end(), 0.0), std::fill(mu.begin(), mu.end(), 0.0), std::fill(var.begin(), var.end(), 0.0);
      for (Index i = 0; i < n; ++i)
        for (int c = 0; c < k_used; ++c) {
          const double r = resp[std::size_t(i) * k_used + c];
          w[c] += r;
          for (int k = 0; k < d; ++k) mu[std::size_t(c) * d + k] += r * x.row(i)[k];
        }
      for (int c = 0; c < k_used; ++c)
        for (int k = 0; k < d; ++k) mu[std::size_t(c) * d + k] /= std::max(w[c], 1e-300);
      for (Index i = 0; i < n; ++i)
        for (int c = 0; c < k_used; ++c) {
          const double r = resp[std::size_t(i) * k_used + c];
          for (int k = 0; k < d; ++k) {
            const double e = x.row(i)[k] - mu[std::size_t(c) * d + k];
            var[std::size_t(c) * d + k] += r * e * e;
          }
        }
      for (int c = 0; c < k_used; ++c)
        for (int k = 0; k < d; ++k)
          var[std::size_t(c) * d + k] = std::max(var[std::size_t(c) * d + k] / std::max(w[c], 1e-300), floor[k]);
      for (double& v : w) v /= n;
      // E step, with the log-likelihood (log-sum-exp per point).
      double total = 0;
      std::vector<double> logp(k_used);
      for (Index i = 0; i < n; ++i) {
        double top = -INFINITY;
        for (int c = 0; c < k_used; ++c) {
          double l = w[c] > 0 ? std::log(w[c]) : -INFINITY;
          for (int k = 0; k < d; ++k) {
            const double v = var[std::size_t(c) * d + k], e = x.row(i)[k] - mu[std::size_t(c) * d + k];
            l -= 0.5 * (kLog2Pi + std::log(v) + e * e / v);
          }
          logp[c] = l;
          top = std::max(top, l);
        }
        double sum = 0;
        for (int c = 0; c < k_used; ++c) sum += std::exp(logp[c] - top);
        total += top + std::log(sum);
        for (int c = 0; c < k_used; ++c) resp[std::size_t(i) * k_used + c] = std::exp(logp[c] - top) / sum;
      }
      const bool converged = total - log_likelihood < 1e-7 * n;
      log_likelihood = total;
      if (converged) break;
    }
    const double parameters = k_used * (2.0 * d + 1) - 1;
    out.bic.push_back(-2 * log_likelihood + parameters * std::log(static_cast<double>(n)));
    if (out.bic.back() < out.bic[out.clusters - 1]) out.clusters = K;
  }
  return out;
}

Regions grow_regions(const TriangleMesh& mesh, const MeshTopology& topo, std::span<const int> cluster,
                     const Features& features) {
  const Index nf = mesh.num_faces();
  const int dim = features.dimension;
  std::vector<int> pure(nf, -1);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    if (cluster[t[0]] == cluster[t[1]] && cluster[t[1]] == cluster[t[2]]) pure[f] = cluster[t[0]];
  }
  // Face descriptors: the mean of the vertices' features.
  std::vector<double> desc(std::size_t{nf} * dim, 0.0);
  for (Index f = 0; f < nf; ++f)
    for (Index v : mesh.triangles[f])
      for (int k = 0; k < dim; ++k) desc[std::size_t{f} * dim + k] += features.row(v)[k] / 3.0;

  Regions r;
  r.face_region.assign(nf, -1);
  std::vector<Index> stack;
  std::vector<std::vector<double>> sum;  // per region: sum of face descriptors
  std::vector<std::size_t> size;
  auto new_region = [&] {
    sum.emplace_back(dim, 0.0);
    size.push_back(0);
    return r.count++;
  };
  auto add = [&](Index f, int region) {
    r.face_region[f] = region;
    ++size[region];
    for (int k = 0; k < dim; ++k) sum[region][k] += desc[std::size_t{f} * dim + k];
  };
  // A new region of face s and every unlabelled face reachable through faces with joins(g).
  auto flood = [&](Index s, auto joins) {
    const int region = new_region();
    add(s, region);
    stack.assign(1, s);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const Index g = topo.neighbor_face(f, k);
        if (g != kInvalidIndex && r.face_region[g] < 0 && joins(g)) {
          add(g, region);
          stack.push_back(g);
        }
      }
    }
  };
  // Seeds: connected sets of pure faces of one cluster, found by union-find in one pass over the edges (a
  // walk from face to face jumps across the arrays). Each set's root is its first face, so that the regions
  // are numbered by first face.
  std::vector<Index> parent(nf);
  std::iota(parent.begin(), parent.end(), Index{0});
  auto find = [&](Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];  // path halving
    return x;
  };
  auto join = [&](Index a, Index b) {
    if (pure[a] < 0 || pure[a] != pure[b]) return;
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (Index e = 0; e < topo.num_edges(); ++e)
    if (topo.edge_faces[e][1] != kInvalidIndex) join(topo.edge_faces[e][0], topo.edge_faces[e][1]);
  for (const auto& [e, f] : topo.extra_edge_faces)
    join(topo.edge_faces[e][0], f);  // as neighbor_face() links them
  for (Index f = 0; f < nf; ++f) {
    if (pure[f] < 0) continue;
    const Index root = find(f);
    add(f, root == f ? new_region() : r.face_region[root]);
  }
  std::vector<Index>().swap(parent);
  // Mixed faces, one frontier at a time, against the regions as they were when the frontier started.
  std::vector<Index> wave;
  for (Index f = 0; f < nf; ++f)
    if (r.face_region[f] < 0)
      for (int k = 0; k < 3; ++k) {
        const Index g = topo.neighbor_face(f, k);
        if (g != kInvalidIndex && r.face_region[g] >= 0) {
          wave.push_back(f);
          break;
        }
      }
  std::vector<int> choice;
  std::vector<bool> queued(nf, false);
  while (!wave.empty()) {
    choice.assign(wave.size(), -1);
    for (std::size_t i = 0; i < wave.size(); ++i) {
      const Index f = wave[i];
      double best = INFINITY;
      for (int k = 0; k < 3; ++k) {
        const Index g = topo.neighbor_face(f, k);
        if (g == kInvalidIndex || r.face_region[g] < 0) continue;
        const int reg = r.face_region[g];
        double d = 0;
        for (int c = 0; c < dim; ++c) {
          const double m = sum[reg][c] / static_cast<double>(size[reg]);
          d += (desc[std::size_t{f} * dim + c] - m) * (desc[std::size_t{f} * dim + c] - m);
        }
        if (d < best || (d == best && choice[i] >= 0 && size[reg] > size[choice[i]])) best = d, choice[i] = reg;
      }
    }
    std::vector<Index> next;
    for (std::size_t i = 0; i < wave.size(); ++i) add(wave[i], choice[i]);
    for (Index f : wave)
      for (int k = 0; k < 3; ++k) {
        const Index g = topo.neighbor_face(f, k);
        if (g != kInvalidIndex && r.face_region[g] < 0 && !queued[g]) {
          queued[g] = true;
          next.push_back(g);
        }
      }
    std::sort(next.begin(), next.end());
    wave.swap(next);
  }
  // Components without a seed face: one region each.
  for (Index s = 0; s < nf; ++s)
    if (r.face_region[s] < 0) flood(s, [](Index) { return true; });
  return r;
}

MergeResult merge_regions(const TriangleMesh& mesh, const MeshTopology& topo, const Regions& input,
                          const Features& features, const MergeOptions& options, std::span<const int> vertex_cluster) {
  if (!vertex_cluster.empty() && vertex_cluster.size() != mesh.num_vertices())
    throw InvalidArgument(fmt::format("merge_regions: {} vertex classes for {} vertices", vertex_cluster.size(),
                                      mesh.num_vertices()));
  if (std::any_of(vertex_cluster.begin(), vertex_cluster.end(), [](int k) { return k < 0; }))
    throw InvalidArgument("merge_regions: a vertex class below 0");
  const int n = input.count;
  const int dim = features.dimension;
  std::vector<double> area(n, 0.0), perimeter(n, 0.0);
  std::vector<std::vector<double>> c(n, std::vector<double>(dim, 0.0));
  // Area of each region's corners per class, n x classes.
  const int classes = vertex_cluster.empty() ? 0 : 1 + *std::max_element(vertex_cluster.begin(), vertex_cluster.end());
  std::vector<double> class_area(std::size_t(n) * std::max(classes, 0), 0.0);
  double total_area = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const int r = input.face_region[f];
    const double a = face_area(mesh, f);
    area[r] += a;
    total_area += a;
    for (Index v : mesh.triangles[f]) {
      for (int k = 0; k < dim; ++k) c[r][k] += a * features.row(v)[k] / 3.0;
      if (classes > 0) class_area[std::size_t(r) * classes + vertex_cluster[v]] += a;
    }
  }
  std::vector<int> region_class(n, 0);  // the class of most of each region's corners, by area (ties: the smaller)
  for (int r = 0; r < n && classes > 0; ++r) {
    const auto first = class_area.begin() + std::ptrdiff_t(r) * classes;
    region_class[r] = static_cast<int>(std::max_element(first, first + classes) - first);
  }
  const bool by_class = options.classes_first && classes > 0;
  for (int r = 0; r < n; ++r)
    for (int k = 0; k < dim; ++k) c[r][k] = area[r] > 0 ? c[r][k] / area[r] : 0.0;
  std::vector<std::unordered_map<int, double>> border(n);
  for (Index e = 0; e < topo.num_edges(); ++e) {
    const double len = edge_vector(mesh, topo, e).norm();
    const Index f1 = topo.edge_faces[e][0], f2 = topo.edge_faces[e][1];
    const int a = input.face_region[f1];
    if (f2 == kInvalidIndex) {
      perimeter[a] += len;
      continue;
    }
    const int b = input.face_region[f2];
    if (a == b) continue;
    perimeter[a] += len;
    perimeter[b] += len;
    border[a][b] += len;
    border[b][a] += len;
  }
  const double a_min = options.min_area_fraction * total_area;
  auto small = [&](int i, int j) { return std::min(area[i], area[j]) < a_min; };
  auto dist = [&](int i, int j) {
    double d = distance2(c[i], c[j]) + 1e-10;  // squared: similar regions merge well before dissimilar ones
    d *= std::min(perimeter[i], perimeter[j]) / border[i].at(j);
    if (options.weigh_by_area && total_area > 0) d *= area[i] * area[j] / ((area[i] + area[j]) * total_area);
    if (!options.small_regions_first && small(i, j)) d *= 1e-5;
    return d;
  };
  // Pairs with a region under the minimum area come first (tier 0), whatever their D_ij: a speck of another class
  // is not left beside one region that swallowed the rest.
  struct Entry {
    double d;
    int i, j;
    std::uint32_t vi, vj;
    int tier = 1;
    bool operator>(const Entry& o) const {
      return tier != o.tier ? tier > o.tier : d != o.d ? d > o.d : (i != o.i ? i > o.i : j > o.j);
    }
  };
  auto tier_of = [&](int i, int j) {
    if (options.small_regions_first && small(i, j)) return 0;
    return by_class && region_class[i] != region_class[j] ? 2 : 1;
  };
  std::vector<std::uint32_t> version(n, 0);
  std::vector<bool> alive(n, true);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  std::vector<double> initial;
  for (int i = 0; i < n; ++i)
    for (const auto& [j, len] : border[i])
      if (i < j) {
        const double d = dist(i, j);
        initial.push_back(d);
        heap.push({d, i, j, 0, 0, tier_of(i, j)});
      }
  MergeResult out;
  double threshold = options.threshold;
  if (options.automatic_threshold && !initial.empty()) {
    std::vector<double> s = initial;
    std::sort(s.begin(), s.end());
    const double med = s[s.size() / 2];
    std::vector<double> dev;
    for (double x : s) dev.push_back(std::abs(x - med));
    std::sort(dev.begin(), dev.end());
    threshold = med + 2 * dev[dev.size() / 2];
  }
  out.threshold_used = threshold;
  int count = n;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  while (!heap.empty()) {
    const Entry top = heap.top();
    heap.pop();
    if (!alive[top.i] || !alive[top.j] || version[top.i] != top.vi || version[top.j] != top.vj) continue;
    // Small regions merge whatever the count and the threshold; the others until either stops them.
    if (top.tier > 0 && count <= std::max(options.target_regions, 1)) break;
    if (top.tier > 0 && threshold >= 0 && top.d > threshold) break;
    if (top.tier == 0) {
      ++out.small_merges;
      if (count <= std::max(options.target_regions, 1)) ++out.below_target;
    }
    int keep = top.i, gone = top.j;
    if (area[gone] > area[keep] || (area[gone] == area[keep] && gone < keep)) std::swap(keep, gone);
    // Merge `gone` into `keep`.
    const double shared = border[keep].at(gone);
    for (int k = 0; k < dim; ++k) c[keep][k] = (c[keep][k] * area[keep] + c[gone][k] * area[gone]) / (area[keep] + area[gone]);
    area[keep] += area[gone];
    perimeter[keep] += perimeter[gone] - 2 * shared;
    border[keep].erase(gone);
    for (const auto& [k, len] : border[gone]) {
      if (k == keep) continue;
      border[keep][k] += len;
      border[k].erase(gone);
      border[k][keep] += len;
    }
    border[gone].clear();
    alive[gone] = false;
    parent[gone] = keep;
    ++version[keep];
    --count;
    ++out.merges;
    for (const auto& [k, len] : border[keep]) {
      const int a = std::min(keep, k), b = std::max(keep, k);
      heap.push({dist(a, b), a, b, version[a], version[b], tier_of(a, b)});
    }
  }
  // Relabel: follow merges, then number by first face.
  auto root = [&](int r) {
    while (parent[r] != r) r = parent[r];
    return r;
  };
  std::vector<int> id(n, -1);
  out.regions.face_region.resize(mesh.num_faces());
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const int r = root(input.face_region[f]);
    if (id[r] < 0) id[r] = out.regions.count++;
    out.regions.face_region[f] = id[r];
  }
  out.borders = region_borders(topo, out.regions);
  return out;
}

std::vector<RegionBorder> region_borders(const MeshTopology& topo, const Regions& regions) {
  std::vector<std::pair<int, int>> pairs;  // one per edge between two regions
  for (Index e = 0; e < topo.num_edges(); ++e) {
    const Index f2 = topo.edge_faces[e][1];
    if (f2 == kInvalidIndex) continue;
    const int a = regions.face_region[topo.edge_faces[e][0]], b = regions.face_region[f2];
    if (a != b) pairs.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<RegionBorder> out;
  for (const auto& [a, b] : pairs) {
    if (out.empty() || out.back().a != a || out.back().b != b) out.push_back({a, b, 0});
    ++out.back().edges;
  }
  return out;
}

std::vector<std::array<std::uint8_t, 3>> region_colors(const MeshTopology& topo, const Regions& regions,
                                                       std::uint64_t seed) {
  return region_colors(region_borders(topo, regions), regions.count, seed);
}

std::vector<std::array<std::uint8_t, 3>> region_colors(std::span<const RegionBorder> borders, int region_count,
                                                       std::uint64_t seed) {
  // Well-separated hues (Kelly's colours of maximum contrast, without black and white).
  std::vector<std::array<std::uint8_t, 3>> palette = {
      {255, 179, 0},  {128, 62, 117}, {255, 104, 0},  {166, 189, 215}, {193, 0, 32},   {206, 162, 98},
      {129, 112, 102}, {0, 125, 52},  {246, 118, 142}, {0, 83, 138},   {255, 122, 92}, {83, 55, 122},
      {255, 142, 0},  {179, 40, 81},  {244, 200, 0},  {127, 24, 13},   {147, 170, 0},  {89, 51, 21},
      {241, 58, 19},  {35, 44, 22}};
  std::uint64_t rng = seed;
  for (std::size_t i = palette.size() - 1; i > 0; --i) std::swap(palette[i], palette[splitmix64(rng) % (i + 1)]);
  // Each neighbour counts once per shared edge.
  std::vector<std::vector<std::pair<int, Index>>> adj(region_count);
  for (const RegionBorder& b : borders) {
    if (b.a < 0 || b.a >= b.b || b.b >= region_count)
      throw InvalidArgument(fmt::format("border {}-{} of {} regions", b.a, b.b, region_count));
    adj[b.a].emplace_back(b.b, b.edges);
    adj[b.b].emplace_back(b.a, b.edges);
  }
  std::vector<int> color(region_count, -1), taken(palette.size(), 0);
  std::vector<std::array<std::uint8_t, 3>> out(region_count);
  for (int r = 0; r < region_count; ++r) {
    std::vector<Index> used(palette.size(), 0);
    for (const auto& [s, edges] : adj[r])
      if (color[s] >= 0) used[color[s]] += edges;
    // From this region's seeded start: a colour no region has yet (so that up to 20 regions have 20 colours
    // and a colour names a region), else one no neighbour has, else the one fewest neighbours have.
    const std::size_t start = splitmix64(rng) % palette.size();
    int best = -1;
    for (int pass = 0; pass < 2 && best < 0; ++pass)
      for (std::size_t k = 0; k < palette.size(); ++k) {
        const std::size_t c = (start + k) % palette.size();
        if (used[c] == 0 && (pass == 1 || taken[c] == 0)) {
          best = static_cast<int>(c);
          break;
        }
      }
    if (best < 0) best = static_cast<int>(std::min_element(used.begin(), used.end()) - used.begin());
    color[r] = best;
    ++taken[best];
    out[r] = palette[best];
  }
  return out;
}

}  // namespace rugosa
