// Wavelet roughness measures (Roudet, Dupont & Baskurt, SPIE VCIP 2007, section 3.3.1): the norm and the polar
// angle of the wavelet coefficients, per edge of M^j, averaged per vertex and normalised per level.
// Exact forms where the paper is silent: ../shared/docs/algorithms.md section 5.

#include "fast_math.hpp"
#include "parallel.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/roughness.hpp>

#include <fmt/format.h>
// GCC on x86-64: the wide vector versions below (target clones, AVX2 intrinsics, the load-time choice).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RUGOSA_X86_VECTORS 1
#include <immintrin.h>
#endif
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>

namespace rugosa {

namespace {
constexpr std::size_t kMinParallel = 1 << 15;  // below this many items the hand-over costs more than it saves
// The same where one hand-over to the helper serves more work per item: several steps, or two lists a pass.
constexpr std::size_t kMinParallelSteps = 1 << 14;
constexpr const char* kNames[] = {"norm", "log_norm", "angle_half", "angle_full", "kmin", "kmax",
                                  "curvature_deviation", "smoothing_difference", "normal_roughness"};

// Wide vector versions where the processor has them, chosen when the library is loaded. The file is compiled
// without contracted multiply-adds (src/CMakeLists.txt), so every version gives the same bits as the baseline.
#ifdef RUGOSA_X86_VECTORS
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

// face_normal() of `count` faces (zero for a degenerate face), from flat positions (x, y, z per vertex), into
// flat normals, with one division rather than three. Indexed loads rather than pointers, so that GCC makes
// gathers of them.
RUGOSA_WIDE_VECTORS
void unit_face_normals(std::size_t count, const Index* __restrict corners, const double* __restrict positions,
                       double* __restrict normals) {
  for (std::size_t f = 0; f < count; ++f) {
    const std::size_t a = 3 * std::size_t{corners[3 * f]}, b = 3 * std::size_t{corners[3 * f + 1]},
                      c = 3 * std::size_t{corners[3 * f + 2]};
    const double ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1],
                 uz = positions[b + 2] - positions[a + 2];
    const double vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1],
                 vz = positions[c + 2] - positions[a + 2];
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    const double inverse_any = 1.0 / len, inverse = len > 0.0 ? inverse_any : 0.0;  // one division, no branch
    normals[3 * f] = nx * inverse;
    normals[3 * f + 1] = ny * inverse;
    normals[3 * f + 2] = nz * inverse;
  }
}

#ifdef RUGOSA_X86_VECTORS
// (x, y, z, _) of four faces -> the x, y and z of the four.
[[gnu::target("avx2"), gnu::always_inline]] inline void transpose_xyz(const __m256d* r, __m256d& x,
                                                                      __m256d& y, __m256d& z) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  x = _mm256_permute2f128_pd(t0, t2, 0x20);
  z = _mm256_permute2f128_pd(t0, t2, 0x31);
  y = _mm256_permute2f128_pd(t1, t3, 0x20);
}
// unit_face_normals() four faces at a time, for the processors that have AVX2. GCC's own vector code for that
// loop emulates its gathers with about 75 instructions a face, and the loop is bound by them, not by its
// random reads: here each corner is one masked 4-double load, the edge vectors of four faces are transposed
// into x, y and z vectors, and the normals are interleaved back with permutes and blends (0.79 against 1.15
// ms at 327,680 faces). The same operations as the portable loop, lane by lane, so the same bits.
[[gnu::target("avx2")]] void unit_face_normals_avx2(std::size_t count, const Index* __restrict corners,
                                                    const double* __restrict positions,
                                                    double* __restrict normals) {
  const __m256i xyz = _mm256_set_epi64x(0, -1, -1, -1);
  std::size_t f = 0;
  for (; f + 4 <= count; f += 4) {
    __m256d u[4], v[4];
    for (int k = 0; k < 4; ++k) {
      const Index* c = corners + 3 * (f + k);
      const __m256d a = _mm256_maskload_pd(positions + 3 * std::size_t{c[0]}, xyz);
      const __m256d b = _mm256_maskload_pd(positions + 3 * std::size_t{c[1]}, xyz);
      const __m256d d = _mm256_maskload_pd(positions + 3 * std::size_t{c[2]}, xyz);
      u[k] = _mm256_sub_pd(b, a);
      v[k] = _mm256_sub_pd(d, a);
    }
    __m256d ux, uy, uz, vx, vy, vz;
    transpose_xyz(u, ux, uy, uz);
    transpose_xyz(v, vx, vy, vz);
    const __m256d nx = _mm256_sub_pd(_mm256_mul_pd(uy, vz), _mm256_mul_pd(uz, vy));
    const __m256d ny = _mm256_sub_pd(_mm256_mul_pd(uz, vx), _mm256_mul_pd(ux, vz));
    const __m256d nz = _mm256_sub_pd(_mm256_mul_pd(ux, vy), _mm256_mul_pd(uy, vx));
    const __m256d len = _mm256_sqrt_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, nx), _mm256_mul_pd(ny, ny)), _mm256_mul_pd(nz, nz)));
    const __m256d inverse = _mm256_and_pd(_mm256_div_pd(_mm256_set1_pd(1.0), len),
                                          _mm256_cmp_pd(len, _mm256_setzero_pd(), _CMP_GT_OQ));
    const __m256d x = _mm256_mul_pd(nx, inverse), y = _mm256_mul_pd(ny, inverse),
                  z = _mm256_mul_pd(nz, inverse);
    // (x0 y0 z0 x1) (y1 z1 x2 y2) (z2 x3 y3 z3)
    const __m256d A = _mm256_blend_pd(
        _mm256_blend_pd(_mm256_permute4x64_pd(x, 0b01000000), _mm256_permute4x64_pd(y, 0b00000000), 0b0010),
        _mm256_permute4x64_pd(z, 0b00000000), 0b0100);
    const __m256d B = _mm256_blend_pd(
        _mm256_blend_pd(_mm256_permute4x64_pd(y, 0b10000001), _mm256_permute4x64_pd(z, 0b00000100), 0b0010),
        _mm256_permute4x64_pd(x, 0b00100000), 0b0100);
    const __m256d C = _mm256_blend_pd(
        _mm256_blend_pd(_mm256_permute4x64_pd(z, 0b11000010), _mm256_permute4x64_pd(x, 0b00001100), 0b0010),
        _mm256_permute4x64_pd(y, 0b00110000), 0b0100);
    double* out = normals + 3 * f;
    _mm256_storeu_pd(out, A);
    _mm256_storeu_pd(out + 4, B);
    _mm256_storeu_pd(out + 8, C);
  }
  if (f < count) unit_face_normals(count - f, corners + 3 * f, positions, normals + 3 * f);
}
#endif

// For `count` edges: |g|^2, g . n and |g x n|^2, with g the coefficient (flat) and n the sum of the unit normals
// of the edge's two faces (`faces`, two per edge; a boundary edge's second face is a zero normal).
RUGOSA_WIDE_VECTORS
void edge_components(std::size_t count, const double* __restrict coefficients, const Index* __restrict faces,
                     const double* __restrict normals, double* __restrict norm2, double* __restrict along,
                     double* __restrict across2) {
  for (std::size_t e = 0; e < count; ++e) {
    const std::size_t f0 = 3 * std::size_t{faces[2 * e]}, f1 = 3 * std::size_t{faces[2 * e + 1]};
    const double nx = normals[f0] + normals[f1], ny = normals[f0 + 1] + normals[f1 + 1],
                 nz = normals[f0 + 2] + normals[f1 + 2];
    const double gx = coefficients[3 * e], gy = coefficients[3 * e + 1], gz = coefficients[3 * e + 2];
    const double cx = gy * nz - gz * ny, cy = gz * nx - gx * nz, cz = gx * ny - gy * nx;
    norm2[e] = gx * gx + gy * gy + gz * gz;
    along[e] = gx * nx + gy * ny + gz * nz;
    across2[e] = cx * cx + cy * cy + cz * cz;
  }
}

// The smallest and largest value, as plain comparisons (not minmax_element) in eight running lanes, so that
// it vectorises and no comparison waits for the one before. The minimum and maximum of a set do not depend on
// the order in which it is scanned.
RUGOSA_WIDE_VECTORS
std::pair<double, double> min_max(const double* values, std::size_t count) {
  constexpr std::size_t kLanes = 8;
  std::array<double, kLanes> lo, hi;
  lo.fill(values[0]);
  hi.fill(values[0]);
  std::size_t i = 0;
  for (; i + kLanes <= count; i += kLanes)
    for (std::size_t k = 0; k < kLanes; ++k) {
      lo[k] = values[i + k] < lo[k] ? values[i + k] : lo[k];
      hi[k] = values[i + k] > hi[k] ? values[i + k] : hi[k];
    }
  for (; i < count; ++i) {
    lo[0] = values[i] < lo[0] ? values[i] : lo[0];
    hi[0] = values[i] > hi[0] ? values[i] : hi[0];
  }
  for (std::size_t k = 1; k < kLanes; ++k) {
    lo[0] = lo[k] < lo[0] ? lo[k] : lo[0];
    hi[0] = hi[k] > hi[0] ? hi[k] : hi[0];
  }
  return {lo[0], hi[0]};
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

// Two doubles side by side, added lane by lane (each lane's sum has the bits of a scalar sum).
using Pair = double __attribute__((vector_size(16)));

// The same for two lists whose sums lie side by side, into two arrays.
RUGOSA_WIDE_VECTORS
void pair_sums_to_means(const Index* __restrict offsets, std::size_t count, const Pair* __restrict sums,
                        double* __restrict mean0, double* __restrict mean1) {
  for (std::size_t v = 0; v < count; ++v) {
    const Index valence = offsets[v + 1] - offsets[v];
    const double s0 = sums[v][0], s1 = sums[v][1];
    const double m0 = s0 / static_cast<double>(valence), m1 = s1 / static_cast<double>(valence);
    mean0[v] = valence > 0 ? m0 : s0;
    mean1[v] = valence > 0 ? m1 : s1;
  }
}
}  // namespace

const char* measure_name(Measure m) { return kNames[static_cast<int>(m)]; }

Measure parse_measure(const std::string& name) {
  for (int i = 0; i < static_cast<int>(std::size(kNames)); ++i)
    if (name == kNames[i]) return static_cast<Measure>(i);
  throw InvalidArgument("unknown measure '" + name +
                        "' (norm, log_norm, angle_half, angle_full, kmin, kmax, curvature_deviation, smoothing_difference, "
                        "normal_roughness)");
}

std::vector<Measure> all_measures() {
  std::vector<Measure> m;
  for (int i = 0; i <= static_cast<int>(Measure::NormalRoughness); ++i) m.push_back(static_cast<Measure>(i));
  return m;
}

bool is_wavelet_measure(Measure m) { return static_cast<int>(m) <= static_cast<int>(Measure::AngleFull); }

std::vector<double> normal_roughness(const TriangleMesh& level, const MeshTopology& topo,
                                     std::span<const Vec3> smooth_details) {
  if (smooth_details.size() != topo.num_edges())
    throw InvalidArgument(fmt::format("normal_roughness: {} details for {} edges", smooth_details.size(),
                                      topo.num_edges()));
  std::vector<Vec3> face_normal(level.num_faces());
  for (Index f = 0; f < level.num_faces(); ++f) {
    const Triangle& t = level.triangles[f];
    face_normal[f] = (level.positions[t[1]] - level.positions[t[0]]).cross(level.positions[t[2]] - level.positions[t[0]]);
    const double n = face_normal[f].norm();
    if (n > 0) face_normal[f] /= n;
  }
  std::vector<double> edge_value(topo.num_edges());
  for (Index e = 0; e < topo.num_edges(); ++e) {
    const auto [a, b] = topo.edges[e];
    const double length = (level.positions[a] - level.positions[b]).norm();
    Vec3 n = face_normal[topo.edge_faces[e][0]];
    if (topo.edge_faces[e][1] != kInvalidIndex) n += face_normal[topo.edge_faces[e][1]];
    const double nn = n.norm();
    edge_value[e] = length > 0 && nn > 0 ? std::abs(smooth_details[e].dot(n / nn)) / length : 0.0;
  }
  // Each vertex's edge values side by side (the adjacency's offsets, which it has even without its vertex rings),
  // then the median of each (the lower middle for an even count).
  const std::vector<Index>& offset = topo.vertex_edge_offsets;
  std::vector<double> values(offset.back());
  std::vector<Index> fill(offset.begin(), offset.end() - 1);
  for (Index e = 0; e < topo.num_edges(); ++e)
    for (Index v : topo.edges[e]) values[fill[v]++] = edge_value[e];
  std::vector<double> median(level.num_vertices(), 0.0);
  for (Index v = 0; v < level.num_vertices(); ++v) {
    const auto first = values.begin() + offset[v], last = values.begin() + offset[v + 1];
    if (first == last) continue;
    const auto middle = first + (last - first - 1) / 2;
    std::nth_element(first, middle, last);
    median[v] = *middle;
  }
  return median;
}

WaveletEdgeMeasures wavelet_edge_measures(const TriangleMesh& level, const MeshTopology& topo,
                                          std::span<const Vec3> coefficients, double length_scale, double stretch,
                                          std::span<const Measure> only) {
  if (coefficients.size() != topo.num_edges())
    throw InvalidArgument(fmt::format("{} coefficients for {} edges", coefficients.size(), topo.num_edges()));
  if (!(length_scale > 0)) throw InvalidArgument("the length scale must be positive");
  const std::size_t n = coefficients.size();
  WaveletEdgeMeasures m;
  const std::array<std::vector<double>*, 4> outputs{&m.norm, &m.log_norm, &m.angle_half, &m.angle_full};
  std::array<bool, 4> wanted{};  // in Measure order: norm, log_norm, angle_half, angle_full
  for (int i = 0; i < 4; ++i)
    wanted[i] = only.empty() || std::find(only.begin(), only.end(), static_cast<Measure>(i)) != only.end();
  if (n == 0) return m;
  // Unit face normals (each face serves three edges), flat, and a zero one after them that stands for the
  // missing face of a boundary edge. Not zeroed first: every entry is written (at 327k faces, 7.9 MB less).
  static_assert(sizeof(Triangle) == 3 * sizeof(Index) && sizeof(Vec3) == 3 * sizeof(double));
  const std::size_t nf = level.num_faces();
  const auto face_normals = std::make_unique_for_overwrite<double[]>(3 * (nf + 1));
  std::fill(face_normals.get() + 3 * nf, face_normals.get() + 3 * (nf + 1), 0.0);
  // Three steps, each split in two parts; one hand-over to the helper for all three.
  auto zero_outputs = [&](int part) {
    for (int i = 2 * part; i < 2 * part + 2; ++i)
      if (wanted[i]) outputs[i]->resize(n);
  };
  auto normals = [&](int part) {
#ifdef RUGOSA_X86_VECTORS
    static const auto face_normals_kernel =
        __builtin_cpu_supports("avx2") ? unit_face_normals_avx2 : unit_face_normals;
#else
    constexpr auto face_normals_kernel = unit_face_normals;
#endif
    const auto [first, last] = detail::half_of(nf, part);
    constexpr std::size_t kBlock = 256;  // the corners of a block's faces are fetched before the arithmetic
    for (std::size_t begin = first; begin < last; begin += kBlock) {
      const std::size_t count = std::min(begin + kBlock, last) - begin;
      for (std::size_t f = begin; f < begin + count; ++f)
        for (Index v : level.triangles[f]) __builtin_prefetch(&level.positions[v]);
      face_normals_kernel(count, level.triangles[begin].data(), level.positions.front().data(),
                          face_normals.get() + 3 * begin);
    }
  };
  auto measures = [&](int part) {
    const auto [first, last] = detail::half_of(n, part);
    // In blocks that stay in the first-level cache: the faces of the block's edges (their normals fetched on the
    // way: they lie far apart), the coefficient's components along and across the edge normal, the measures.
    constexpr std::size_t kBlock = 512;
    std::array<Index, 2 * kBlock> faces;
    std::array<std::array<double, kBlock>, 4> unwanted;  // where the measures that are not asked for go
    for (std::size_t begin = first; begin < last; begin += kBlock) {
      std::array<double*, 4> out;
      for (int i = 0; i < 4; ++i) out[i] = wanted[i] ? outputs[i]->data() + begin : unwanted[i].data();
      const std::size_t count = std::min(begin + kBlock, last) - begin;
      for (std::size_t i = 0; i < count; ++i) {
        const auto [f0, f1] = topo.edge_faces[begin + i];
        faces[2 * i] = f0;
        faces[2 * i + 1] = f1 == kInvalidIndex ? static_cast<Index>(nf) : f1;
        __builtin_prefetch(&face_normals[3 * std::size_t{faces[2 * i]}]);
        __builtin_prefetch(&face_normals[3 * std::size_t{faces[2 * i + 1]}]);
      }
      // The edge normal is the sum of the two unit face normals; its length does not change the angle.
      edge_components(count, coefficients[begin].data(), faces.data(), face_normals.get(), out[0], out[2],
                      out[3]);
      finish_edge_measures(count, 1.0 / length_scale, stretch / length_scale, 1e-12 * length_scale, out[0], out[1],
                           out[2], out[3]);
    }
  };
  detail::run_two_parts_in_steps(n >= kMinParallelSteps, zero_outputs, normals, measures);
  return m;
}

CoefficientScale parse_coefficient_scale(const std::string& name) {
  if (name == "local") return CoefficientScale::Local;
  if (name == "paper") return CoefficientScale::Paper;
  throw InvalidArgument("unknown coefficient scale '" + name + "' (local or paper)");
}

const char* coefficient_scale_name(CoefficientScale s) { return s == CoefficientScale::Paper ? "paper" : "local"; }

std::vector<Vec3> locally_scaled_coefficients(const TriangleMesh& level, const MeshTopology& topo,
                                              std::span<const Vec3> coefficients) {
  if (coefficients.size() != topo.num_edges())
    throw InvalidArgument(fmt::format("{} coefficients for {} edges", coefficients.size(), topo.num_edges()));
  const std::size_t n = coefficients.size();
  std::vector<Vec3> scaled(n);
  if (n == 0) return scaled;
  // Squared lengths first (kept in the output's first component) and each half's sum of lengths, in a fixed
  // order, so that the mean has the same bits on one thread or two; then the factors.
  std::array<double, 2> half{};
  detail::run_two_parts(n >= kMinParallel, [&](int part) {
    const auto [first, last] = detail::half_of(n, part);
    double sum = 0;
    for (std::size_t e = first; e < last; ++e) {
      const double l2 = (level.positions[topo.edges[e][0]] - level.positions[topo.edges[e][1]]).squaredNorm();
      scaled[e].x() = l2;
      sum += std::sqrt(l2);
    }
    half[part] = sum;
  });
  const double mean = (half[0] + half[1]) / static_cast<double>(n);
  const double mean2 = mean * mean, floor2 = 1e-6 * mean2;
  detail::for_two_halves(n, kMinParallel, [&](std::size_t first, std::size_t last) {
    for (std::size_t e = first; e < last; ++e) {
      const double factor = mean2 > 0 ? mean2 / std::max(scaled[e].x(), floor2) : 1.0;
      scaled[e] = coefficients[e] * factor;
    }
  });
  return scaled;
}

double edge_length_correlation(const TriangleMesh& level, const MeshTopology& topo,
                               std::span<const double> vertex_values) {
  if (vertex_values.size() != level.num_vertices())
    throw InvalidArgument(fmt::format("edge_length_correlation: {} values for {} vertices", vertex_values.size(),
                                      level.num_vertices()));
  std::vector<double> log_length(level.num_vertices(), 0.0);
  std::vector<Index> count(level.num_vertices(), 0);
  for (const auto& [a, b] : topo.edges) {
    const double l = (level.positions[a] - level.positions[b]).norm();
    if (!(l > 0)) continue;
    log_length[a] += std::log(l), log_length[b] += std::log(l);
    ++count[a], ++count[b];
  }
  double n = 0, sx = 0, sy = 0;
  for (Index v = 0; v < level.num_vertices(); ++v)
    if (count[v]) log_length[v] /= count[v], sx += log_length[v], sy += vertex_values[v], ++n;
  if (n < 2) return 0.0;
  const double mx = sx / n, my = sy / n;
  double xy = 0, xx = 0, yy = 0;
  for (Index v = 0; v < level.num_vertices(); ++v)
    if (count[v]) {
      const double dx = log_length[v] - mx, dy = vertex_values[v] - my;
      xy += dx * dy, xx += dx * dx, yy += dy * dy;
    }
  return xx > 0 && yy > 0 ? xy / std::sqrt(xx * yy) : 0.0;
}

double mean_half_edge_length(const TriangleMesh& mesh) {
  // Each half of the faces (one per thread) in four running sums, added at the end in a fixed order: the
  // additions do not wait on one another, and the result does not depend on whether the threads run. The
  // corners of a block of faces are fetched before its arithmetic (in a file's order they lie far apart).
  const std::size_t nf = mesh.num_faces();
  if (nf == 0) return 0.0;
  std::array<double, 2> half{};
  detail::run_two_parts(nf >= kMinParallel, [&](int part) {
    const auto [first, last] = detail::half_of(nf, part);
    constexpr std::size_t kBlock = 256;
    std::array<double, 4> sum{};
    for (std::size_t begin = first; begin < last; begin += kBlock) {
      const std::size_t end = std::min(begin + kBlock, last);
      for (std::size_t f = begin; f < end; ++f)
        for (Index v : mesh.triangles[f]) __builtin_prefetch(&mesh.positions[v]);
      for (std::size_t f = begin; f < end; ++f) {
        const Triangle& t = mesh.triangles[f];
        const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
        sum[f % 4] += ((b - a).norm() + (c - b).norm()) + (a - c).norm();
      }
    }
    half[part] = (sum[0] + sum[1]) + (sum[2] + sum[3]);
  });
  return (half[0] + half[1]) / (3.0 * static_cast<double>(nf));
}

double roughness_length_scale(const TriangleMesh& mesh) {
  const double l = mean_half_edge_length(mesh), lowest = std::ldexp(1.0, -200),
               highest = std::ldexp(1.0, 200);
  const auto coincide = [&](const Triangle& t) {
    return mesh.positions[t[0]] == mesh.positions[t[1]] && mesh.positions[t[0]] == mesh.positions[t[2]];
  };
  if (l == 0 && std::all_of(mesh.triangles.begin(), mesh.triangles.end(), coincide))
    throw MeshError("every edge has zero length (the vertices of each face coincide)");
  if (!(l >= lowest && l <= highest))  // also NaN and infinity
    throw MeshError(
        fmt::format("mean edge length {:.3g}: the roughness measures need it between {:.2g} and {:.2g} "
                    "(scale the mesh)",
                    l, lowest, highest));
  return l;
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
  std::vector<std::vector<double>> out(values.size());
  // Each edge adds its value to both ends, in edge order, so that each vertex sums its edges in the order of
  // its list (vertex_edges is in edge order), as a gather would. The smaller end's sum is carried in a
  // register through its run of edges (edges come in runs of one smaller end): read at the run's start,
  // stored at its end, so that the order of the additions is the same, and the next edge does not wait for
  // the last one's store. Two lists per pass over the edges, their sums side by side (one cache line for both
  // at the larger end, which is read at random); one thread per half of the lists.
  const std::size_t nv = topo.num_vertices(), ne = topo.edges.size(), half = (values.size() + 1) / 2;
  auto add_to_both_ends = [&]<typename T>(T* sums, auto value_of) {
    if (ne == 0) return;
    Index run = topo.edges[0][0];
    T carried = sums[run];
    for (std::size_t e = 0; e < ne; ++e) {
      const auto [a, b] = topo.edges[e];
      const T x = value_of(e);
      if (a != run) {
        sums[run] = carried;
        run = a;
        carried = sums[run];
      }
      carried += x;
      if (b != a) sums[b] += x;  // a degenerate face's edge is on its vertex's list once
    }
    sums[run] = carried;
  };
  detail::run_two_parts(ne >= kMinParallelSteps && values.size() > 1, [&](int part) {
    const std::size_t first = part == 0 ? 0 : half, last = part == 0 ? half : values.size();
    std::unique_ptr<Pair[]> pairs;
    for (std::size_t i = first; i < last; i += 2) {
      const double* in0 = values[i].data();
      out[i].resize(nv);
      if (i + 1 < last) {
        const double* in1 = values[i + 1].data();
        out[i + 1].resize(nv);
        if (!pairs) pairs = std::make_unique_for_overwrite<Pair[]>(nv);
        std::fill(pairs.get(), pairs.get() + nv, Pair{0.0, 0.0});
        add_to_both_ends(pairs.get(), [&](std::size_t e) { return Pair{in0[e], in1[e]}; });
        pair_sums_to_means(topo.vertex_edge_offsets.data(), nv, pairs.get(), out[i].data(),
                           out[i + 1].data());
      } else {
        add_to_both_ends(out[i].data(), [&](std::size_t e) { return in0[e]; });
        divide_by_valence(topo.vertex_edge_offsets.data(), nv, out[i].data());
      }
    }
  });
  return out;
}

std::vector<double> normalize_min_max(std::span<const double> values) {
  std::vector<double> out(values.size(), 0.0);
  if (values.empty()) return out;
  const auto [lo, hi] = min_max(values.data(), values.size());
  if (!(hi - lo > 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi)}))) return out;
  scale_to_unit(values.data(), values.size(), lo, hi - lo, out.data());
  return out;
}

std::vector<std::vector<double>> normalize_each_min_max(std::span<const std::vector<double>> lists) {
  std::vector<std::vector<double>> out(lists.size());
  std::size_t total = 0;
  for (const std::vector<double>& list : lists) total += list.size();
  const std::size_t half = (lists.size() + 1) / 2;  // one thread per half of the lists
  detail::run_two_parts(total >= 2 * kMinParallel && lists.size() > 1, [&](int part) {
    for (std::size_t i = part == 0 ? 0 : half, last = part == 0 ? half : lists.size(); i < last; ++i)
      out[i] = normalize_min_max(lists[i]);
  });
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
  bool need_wavelet = false, need_curvature = false, need_smooth = false;
  for (Measure m : measures) {
    need_smooth |= m == Measure::NormalRoughness;
    need_wavelet |= is_wavelet_measure(m);
    need_curvature |= m == Measure::KMin || m == Measure::KMax || m == Measure::CurvatureDeviation;
  }
  const bool only_wavelet = std::all_of(measures.begin(), measures.end(),
                                        [](Measure m) { return is_wavelet_measure(m) || m == Measure::NormalRoughness; });
  out.topology = level_topology(h, j, options.vertex_rings || !only_wavelet);
  const MeshTopology& topo = out.topology;

  const double length_scale = options.length_scale > 0 ? options.length_scale : roughness_length_scale(input);
  WaveletEdgeMeasures w;
  if (need_wavelet) {
    const bool local = options.scale == CoefficientScale::Local;
    const std::vector<Vec3> scaled = local ? locally_scaled_coefficients(out.mesh, topo, d.coefficients[j])
                                           : std::vector<Vec3>();
    w = wavelet_edge_measures(out.mesh, topo, local ? std::span<const Vec3>(scaled) : d.coefficients[j],
                              length_scale, options.stretch, measures);
  }
  CurvatureTensors k;
  if (need_curvature) k = curvature_tensors(out.mesh, topo, options.curvature);
  WaveletDecomposition own_smooth;
  const WaveletDecomposition* smooth = options.smooth_analysis;
  if (need_smooth && !smooth) {
    own_smooth = LiftingTransform(h, {.predict = Prediction::Zorin}).analyze(level_ordered_positions(h, input), false);
    smooth = &own_smooth;
  }
  // Edge values first, so that edge_to_vertex_means() makes the wavelet measures' vertex means together.
  out.edge.resize(measures.size());
  out.vertex.resize(measures.size());
  std::vector<std::span<const double>> edge_values;
  std::vector<std::size_t> edge_columns;
  // Values are moved out at their last use (curvature_deviation still needs the curvatures), copied before.
  auto needed_later = [&](std::size_t i, Measure m) {
    return std::find(measures.begin() + static_cast<std::ptrdiff_t>(i) + 1, measures.end(), m) != measures.end();
  };
  auto take = [&](std::vector<double>& values, std::size_t i) {
    const bool later = needed_later(i, measures[i]) ||
                       ((measures[i] == Measure::KMin || measures[i] == Measure::KMax) &&
                        needed_later(i, Measure::CurvatureDeviation));
    return later ? values : std::move(values);
  };
  for (std::size_t i = 0; i < measures.size(); ++i) {
    switch (measures[i]) {
      case Measure::Norm: out.edge[i] = take(w.norm, i); break;
      case Measure::LogNorm: out.edge[i] = take(w.log_norm, i); break;
      case Measure::AngleHalf: out.edge[i] = take(w.angle_half, i); break;
      case Measure::AngleFull: out.edge[i] = take(w.angle_full, i); break;
      case Measure::KMin: out.vertex[i] = take(k.kmin, i); break;
      case Measure::KMax: out.vertex[i] = take(k.kmax, i); break;
      case Measure::CurvatureDeviation: out.vertex[i] = curvature_deviation(out.mesh, topo, k, options.deviation); break;
      case Measure::SmoothingDifference: out.vertex[i] = smoothing_difference(out.mesh, topo, options.smoothing); break;
      case Measure::NormalRoughness: out.vertex[i] = normal_roughness(out.mesh, topo, smooth->coefficients[j]); break;
    }
    if (is_wavelet_measure(measures[i])) {
      edge_values.emplace_back(out.edge[i]);
      edge_columns.push_back(i);
    }
  }
  std::vector<std::vector<double>> means = edge_to_vertex_means(topo, edge_values);
  for (std::size_t c = 0; c < edge_columns.size(); ++c) out.vertex[edge_columns[c]] = std::move(means[c]);
  if (!options.keep_edge_values) {
    edge_values.clear();
    for (std::vector<double>& edge : out.edge) edge = std::vector<double>();
  }
  out.normalized = normalize_each_min_max(out.vertex);
  return out;
}

}  // namespace rugosa
