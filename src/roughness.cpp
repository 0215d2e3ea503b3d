// Wavelet roughness measures (Roudet, Dupont & Baskurt, SPIE VCIP 2007, section 3.3.1): the norm and the polar
// angle of the wavelet coefficients, per edge of M^j, averaged per vertex and normalised per level.
// Exact forms where the paper is silent: ../shared/docs/algorithms.md section 5.

#include "fast_math.hpp"
#include "parallel.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/roughness.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <utility>

namespace rugosa {

namespace {
constexpr std::size_t kMinParallel = 1 << 15;  // below this many items a thread costs more than it saves
constexpr const char* kNames[] = {"norm", "log_norm", "angle_half", "angle_full", "kmin", "kmax",
                                  "curvature_deviation", "smoothing_difference"};

// Wide vector versions where the processor has them, chosen when the library is loaded. The file is compiled
// without contracted multiply-adds (src/CMakeLists.txt), so every version gives the same bits as the baseline.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RUGOSA_WIDE_VECTORS [[gnu::target_clones("avx512f", "avx2", "default")]]
#else
#define RUGOSA_WIDE_VECTORS
#endif

// The arithmetic of wavelet_edge_measures() on `count` edges. In: norm = |g|^2, angle_half = g . n (along the
// edge normal n), angle_full = |g x n|^2 (across it). Out: the four measures. No branch, so that it vectorises.
RUGOSA_WIDE_VECTORS
void finish_edge_measures(std::size_t count, double inverse_scale, double factor, double tiny, double* __restrict norm,
                          double* __restrict log_norm, double* __restrict angle_half, double* __restrict angle_full) {
  for (std::size_t e = 0; e < count; ++e) {
    const double len = std::sqrt(norm[e]);
    const bool directed = len > tiny;  // below `tiny` a coefficient has no direction to measure
    norm[e] = len * inverse_scale;
    log_norm[e] = detail::log1p_nonnegative(factor * len);
    // atan2 rather than acos: acos loses half the digits near 0 and pi. Inward details (along < 0) have the
    // full angle pi minus the folded one. Both are 0 without a direction (or without an edge normal).
    const double along_any = angle_half[e], across_any = std::sqrt(angle_full[e]);  // both computed: no branch
    const double along = directed ? along_any : 0.0, across = directed ? across_any : 0.0;
    const double half = detail::atan2_first_quadrant(across, std::fabs(along));
    const double inward = std::numbers::pi - half;
    angle_half[e] = half;
    angle_full[e] = along < 0 ? inward : half;
  }
}

// The smallest and largest value, as plain comparisons (not minmax_element) so that it vectorises.
RUGOSA_WIDE_VECTORS
std::pair<double, double> min_max(const double* values, std::size_t count) {
  double lo = values[0], hi = values[0];
  for (std::size_t i = 0; i < count; ++i) {
    lo = values[i] < lo ? values[i] : lo;
    hi = values[i] > hi ? values[i] : hi;
  }
  return {lo, hi};
}

RUGOSA_WIDE_VECTORS
void scale_to_unit(const double* __restrict values, std::size_t count, double lo, double range, double* __restrict out) {
  for (std::size_t i = 0; i < count; ++i) out[i] = (values[i] - lo) / range;
}

// Sums to means: sum[v] / (number of edges at v), for the vertices that have edges.
RUGOSA_WIDE_VECTORS
void divide_by_valence(const Index* __restrict offsets, std::size_t count, double* __restrict sum) {
  for (std::size_t v = 0; v < count; ++v) {
    const Index valence = offsets[v + 1] - offsets[v];
    const double mean = sum[v] / static_cast<double>(valence);  // both computed and one kept: no branch
    sum[v] = valence > 0 ? mean : sum[v];
  }
}
}  // namespace

const char* measure_name(Measure m) { return kNames[static_cast<int>(m)]; }

Measure parse_measure(const std::string& name) {
  for (int i = 0; i < 8; ++i)
    if (name == kNames[i]) return static_cast<Measure>(i);
  throw InvalidArgument("unknown measure '" + name +
                        "' (norm, log_norm, angle_half, angle_full, kmin, kmax, curvature_deviation, smoothing_difference)");
}

std::vector<Measure> all_measures() {
  std::vector<Measure> m;
  for (int i = 0; i < 8; ++i) m.push_back(static_cast<Measure>(i));
  return m;
}

bool is_wavelet_measure(Measure m) { return static_cast<int>(m) <= static_cast<int>(Measure::AngleFull); }

WaveletEdgeMeasures wavelet_edge_measures(const TriangleMesh& level, const MeshTopology& topo,
                                          std::span<const Vec3> coefficients, double length_scale, double stretch) {
  if (coefficients.size() != topo.num_edges())
    throw InvalidArgument(fmt::format("{} coefficients for {} edges", coefficients.size(), topo.num_edges()));
  if (!(length_scale > 0)) throw InvalidArgument("the length scale must be positive");
  const std::size_t n = coefficients.size();
  WaveletEdgeMeasures m;
  m.norm.resize(n);
  m.log_norm.resize(n);
  m.angle_half.resize(n);
  m.angle_full.resize(n);
  std::vector<Vec3> face_normals(level.num_faces());  // each face serves three edges
  detail::for_two_halves(face_normals.size(), kMinParallel, [&](std::size_t first, std::size_t last) {
    for (std::size_t f = first; f < last; ++f) {  // face_normal(), with one division rather than three
      constexpr std::size_t kAhead = 16;  // a face's vertices are far apart in memory: fetch them early
      if (f + kAhead < last)
        for (Index v : level.triangles[f + kAhead]) __builtin_prefetch(&level.positions[v]);
      const Triangle& t = level.triangles[f];
      const Vec3& a = level.positions[t[0]];
      const Vec3 normal = (level.positions[t[1]] - a).cross(level.positions[t[2]] - a);
      const double len = normal.norm(), inverse = len > 0.0 ? 1.0 / len : 0.0;
      face_normals[f] = normal * inverse;
    }
  });
  detail::for_two_halves(n, kMinParallel, [&](std::size_t first, std::size_t last) {
    // In blocks that stay in the first-level cache: a gather pass that reads the coefficients and the face normals
    // (scattered in memory), then the arithmetic, vectorised.
    constexpr std::size_t kBlock = 512;
    for (std::size_t begin = first; begin < last; begin += kBlock) {
      const std::size_t end = std::min(begin + kBlock, last);
      for (std::size_t e = begin; e < end; ++e) {
        constexpr std::size_t kAhead = 16;  // the face normals of an edge are far apart: fetch them early
        if (e + kAhead < last)
          for (Index f : topo.edge_faces[e + kAhead])
            if (f != kInvalidIndex) __builtin_prefetch(&face_normals[f]);
        const Vec3& g = coefficients[e];
        // The edge normal is the sum of the two unit face normals; its length does not change the angle.
        Vec3 normal = face_normals[topo.edge_faces[e][0]];
        if (topo.edge_faces[e][1] != kInvalidIndex) normal += face_normals[topo.edge_faces[e][1]];
        // For the arithmetic: squared norm, component along the normal, squared component across it.
        m.norm[e] = g.squaredNorm();
        m.angle_half[e] = g.dot(normal);
        m.angle_full[e] = g.cross(normal).squaredNorm();
      }
      finish_edge_measures(end - begin, 1.0 / length_scale, stretch / length_scale, 1e-12 * length_scale,
                           m.norm.data() + begin, m.log_norm.data() + begin, m.angle_half.data() + begin,
                           m.angle_full.data() + begin);
    }
  });
  return m;
}

double mean_half_edge_length(const TriangleMesh& mesh) {
  double sum = 0;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) sum += (mesh.positions[t[k]] - mesh.positions[t[(k + 1) % 3]]).norm();
  return mesh.num_faces() ? sum / (3.0 * mesh.num_faces()) : 0.0;
}

std::vector<double> edge_to_vertex_mean(const MeshTopology& topo, std::span<const double> values) {
  const std::span<const double> one[] = {values};
  return std::move(edge_to_vertex_means(topo, one).front());
}

std::vector<std::vector<double>> edge_to_vertex_means(const MeshTopology& topo,
                                                      std::span<const std::span<const double>> values) {
  for (const std::span<const double>& v : values)
    if (v.size() != topo.num_edges())
      throw InvalidArgument(fmt::format("{} edge values for {} edges", v.size(), topo.num_edges()));
  std::vector<std::vector<double>> out(values.size(), std::vector<double>(topo.num_vertices(), 0.0));
  // Each edge adds its value to both ends, in edge order: the reads are sequential, the smaller ends nearly so,
  // and each vertex sums its edges in the order of its list (vertex_edges is in edge order), as a gather would.
  // One thread per half of the value lists.
  const std::size_t half = (values.size() + 1) / 2;
  detail::run_two_parts(topo.num_edges() >= kMinParallel && values.size() > 1, [&](int part) {
    const std::size_t first = part == 0 ? 0 : half, last = part == 0 ? half : values.size();
    for (std::size_t i = first; i < last; i += 2) {  // two lists per pass over the edges
      const double* in0 = values[i].data();
      double* sum0 = out[i].data();
      if (i + 1 < last) {
        const double* in1 = values[i + 1].data();
        double* sum1 = out[i + 1].data();
        for (std::size_t e = 0; e < topo.edges.size(); ++e) {
          const auto [a, b] = topo.edges[e];
          sum0[a] += in0[e];
          sum1[a] += in1[e];
          if (b == a) continue;  // a degenerate face's edge is on its vertex's list once
          sum0[b] += in0[e];
          sum1[b] += in1[e];
        }
      } else {
        for (std::size_t e = 0; e < topo.edges.size(); ++e) {
          const auto [a, b] = topo.edges[e];
          sum0[a] += in0[e];
          if (b != a) sum0[b] += in0[e];
        }
      }
    }
    for (std::size_t i = first; i < last; ++i)
      divide_by_valence(topo.vertex_edge_offsets.data(), topo.num_vertices(), out[i].data());
  });
  return out;
}

std::vector<double> normalize_min_max(std::span<const double> values) {
  std::vector<double> out(values.size(), 0.0);
  if (values.empty()) return out;
  const auto [lo, hi] = min_max(values.data(), values.size());
  if (hi - lo <= 0) return out;
  scale_to_unit(values.data(), values.size(), lo, hi - lo, out.data());
  return out;
}

LevelRoughness level_roughness(const SubdivisionHierarchy& h, const TriangleMesh& input,
                               const WaveletDecomposition& d, int j, const std::vector<Measure>& measures,
                               const RoughnessOptions& options) {
  if (j < 0 || j >= h.depth())
    throw InvalidArgument(fmt::format("level {} has no coefficients (levels 0 to {} do)", j, h.depth() - 1));
  LevelRoughness out;
  out.level = j;
  out.measures = measures;
  out.mesh.triangles = h.levels[j].triangles;
  out.mesh.positions = d.approximations[j];
  out.topology = build_topology(out.mesh);
  const MeshTopology& topo = out.topology;

  const double length_scale = options.length_scale > 0 ? options.length_scale : mean_half_edge_length(input);
  bool need_wavelet = false, need_curvature = false;
  for (Measure m : measures) {
    need_wavelet |= is_wavelet_measure(m);
    need_curvature |= m == Measure::KMin || m == Measure::KMax || m == Measure::CurvatureDeviation;
  }
  WaveletEdgeMeasures w;
  if (need_wavelet) w = wavelet_edge_measures(out.mesh, topo, d.coefficients[j], length_scale, options.stretch);
  CurvatureTensors k;
  if (need_curvature) k = curvature_tensors(out.mesh, topo, options.curvature);
  // Edge values first, so that the wavelet measures' vertex means take one pass over the adjacency.
  out.edge.resize(measures.size());
  out.vertex.resize(measures.size());
  std::vector<std::span<const double>> edge_values;
  std::vector<std::size_t> edge_columns;
  for (std::size_t i = 0; i < measures.size(); ++i) {
    switch (measures[i]) {
      case Measure::Norm: out.edge[i] = w.norm; break;
      case Measure::LogNorm: out.edge[i] = w.log_norm; break;
      case Measure::AngleHalf: out.edge[i] = w.angle_half; break;
      case Measure::AngleFull: out.edge[i] = w.angle_full; break;
      case Measure::KMin: out.vertex[i] = k.kmin; break;
      case Measure::KMax: out.vertex[i] = k.kmax; break;
      case Measure::CurvatureDeviation: out.vertex[i] = curvature_deviation(out.mesh, topo, k, options.deviation); break;
      case Measure::SmoothingDifference: out.vertex[i] = smoothing_difference(out.mesh, topo, options.smoothing); break;
    }
    if (is_wavelet_measure(measures[i])) {
      edge_values.emplace_back(out.edge[i]);
      edge_columns.push_back(i);
    }
  }
  std::vector<std::vector<double>> means = edge_to_vertex_means(topo, edge_values);
  for (std::size_t c = 0; c < edge_columns.size(); ++c) out.vertex[edge_columns[c]] = std::move(means[c]);
  for (const std::vector<double>& vertex : out.vertex) out.normalized.push_back(normalize_min_max(vertex));
  return out;
}

}  // namespace rugosa
