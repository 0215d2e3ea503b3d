// Wavelet roughness measures (Roudet, Dupont & Baskurt, SPIE VCIP 2007, section 3.3.1): the norm and the polar
// angle of the wavelet coefficients, per edge of M^j, averaged per vertex and normalised per level.
// Exact forms where the paper is silent: ../shared/docs/algorithms.md section 5.

#include "parallel.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/roughness.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace rugosa {

namespace {
constexpr std::size_t kMinParallel = 1 << 15;  // below this many items a thread costs more than it saves
constexpr const char* kNames[] = {"norm", "log_norm", "angle_half", "angle_full", "kmin", "kmax",
                                  "curvature_deviation", "smoothing_difference"};
}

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
    for (std::size_t f = first; f < last; ++f) face_normals[f] = face_normal(level, static_cast<Index>(f));
  });
  detail::for_two_halves(n, kMinParallel, [&](std::size_t first, std::size_t last) {
    constexpr std::size_t kAhead = 16;  // the face normals of an edge are far apart: fetch them early
    for (std::size_t e = first; e < last; ++e) {
      if (e + kAhead < last)
        for (Index f : topo.edge_faces[e + kAhead])
          if (f != kInvalidIndex) __builtin_prefetch(&face_normals[f]);
      const Vec3& g = coefficients[e];
      const double len = g.norm();
      m.norm[e] = len / length_scale;
      m.log_norm[e] = std::log1p(stretch * len / length_scale);
      // The edge normal is the sum of the two unit face normals; its length does not change the angle.
      Vec3 normal = face_normals[topo.edge_faces[e][0]];
      if (topo.edge_faces[e][1] != kInvalidIndex) normal += face_normals[topo.edge_faces[e][1]];
      if (len <= 1e-12 * length_scale || normal.squaredNorm() == 0) {
        m.angle_half[e] = m.angle_full[e] = 0.0;  // no direction to measure
        continue;
      }
      // atan2 rather than acos: acos loses half the digits near 0 and pi. The folded angle is pi minus the full
      // one for inward details (atan2(y, -x) = pi - atan2(y, x) for y >= 0), so one atan2 serves both.
      const double along = g.dot(normal), full = std::atan2(g.cross(normal).norm(), along);
      m.angle_full[e] = full;
      m.angle_half[e] = along >= 0 ? full : std::numbers::pi - full;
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
  std::vector<double> out(topo.num_vertices(), 0.0);
  detail::for_two_halves(out.size(), kMinParallel, [&](std::size_t first, std::size_t last) {
    for (std::size_t v = first; v < last; ++v) {
      const auto edges = topo.edges_of(static_cast<Index>(v));
      if (edges.empty()) continue;
      double s = 0;
      for (Index e : edges) s += values[e];
      out[v] = s / static_cast<double>(edges.size());
    }
  });
  return out;
}

std::vector<double> normalize_min_max(std::span<const double> values) {
  std::vector<double> out(values.size(), 0.0);
  if (values.empty()) return out;
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double range = *hi - *lo;
  if (range <= 0) return out;
  for (std::size_t i = 0; i < values.size(); ++i) out[i] = (values[i] - *lo) / range;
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
  for (Measure m : measures) {
    std::vector<double> edge, vertex;
    switch (m) {
      case Measure::Norm: edge = w.norm; break;
      case Measure::LogNorm: edge = w.log_norm; break;
      case Measure::AngleHalf: edge = w.angle_half; break;
      case Measure::AngleFull: edge = w.angle_full; break;
      case Measure::KMin: vertex = k.kmin; break;
      case Measure::KMax: vertex = k.kmax; break;
      case Measure::CurvatureDeviation: vertex = curvature_deviation(out.mesh, topo, k, options.deviation); break;
      case Measure::SmoothingDifference: vertex = smoothing_difference(out.mesh, topo, options.smoothing); break;
    }
    if (!edge.empty()) vertex = edge_to_vertex_mean(topo, edge);
    out.normalized.push_back(normalize_min_max(vertex));
    out.edge.push_back(std::move(edge));
    out.vertex.push_back(std::move(vertex));
  }
  return out;
}

}  // namespace rugosa
