// Lifting-scheme wavelets on semi-regular meshes.
//
// Based on:
//   W. Sweldens, "The lifting scheme: a construction of second generation wavelets", SIAM J. Math. Anal. 1998;
//   P. Schroeder & W. Sweldens, "Spherical wavelets", SIGGRAPH 1995 (mean-preserving update weights);
//   M. Lounsbery, T. DeRose & J. Warren, "Multiresolution analysis for surfaces of arbitrary topological type",
//   ACM TOG 1997 (inner product, least-squares update);
//   N. Dyn, D. Levin & J. Gregory, "A butterfly subdivision scheme", ACM TOG 1990;
//   D. Zorin, P. Schroeder & W. Sweldens, "Interpolating subdivision for meshes with arbitrary topology",
//   SIGGRAPH 1996;
//   C. Roudet, F. Dupont & A. Baskurt, "Multiresolution mesh segmentation based on surface roughness and
//   wavelet analysis", SPIE VCIP 2007 (the comparison of P and U; the smaller-stencil idea).
// Formulas, boundary rules and the sign of the update: ../shared/docs/algorithms.md sections 1 and 2.

#include "parallel.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <numeric>

namespace rugosa {
namespace {

// Accumulates a stencil, merging repeated vertices (reflected wings may repeat an endpoint).
struct StencilBuilder {
  std::vector<Index> v;
  std::vector<double> w;
  void add(Index vertex, double weight) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] == vertex) {
        w[i] += weight;
        return;
      }
    v.push_back(vertex);
    w.push_back(weight);
  }
  void clear() {
    v.clear();
    w.clear();
  }
};

// Connectivity queries on M^j for the stencils.
class LevelGeometry {
 public:
  LevelGeometry(const SubdivisionHierarchy& h, int j) : tris_(h.levels[j].triangles), topo_(level_topology(h, j)) {
    boundary_edges_.assign(h.levels[j].num_vertices, {kInvalidIndex, kInvalidIndex});
    for (Index e = 0; e < topo_.num_edges(); ++e)
      if (topo_.is_boundary_edge(e))
        for (Index v : topo_.edges[e]) {
          auto& b = boundary_edges_[v];
          (b[0] == kInvalidIndex ? b[0] : b[1]) = e;
        }
  }
  const MeshTopology& topo() const { return topo_; }
  bool on_boundary(Index v) const { return boundary_edges_[v][0] != kInvalidIndex; }
  Index valence(Index v) const { return topo_.valence(v); }
  bool regular(Index v) const { return on_boundary(v) || valence(v) == 6; }  // boundary counts as regular

  // The vertex of face f not on edge (p, q).
  Index apex(Index f, Index p, Index q) const {
    for (Index v : tris_[f])
      if (v != p && v != q) return v;
    return kInvalidIndex;
  }
  int edge_slot(Index f, Index p, Index q) const {
    const Triangle& t = tris_[f];
    for (int k = 0; k < 3; ++k)
      if ((t[k] == p && t[(k + 1) % 3] == q) || (t[k] == q && t[(k + 1) % 3] == p)) return k;
    return -1;
  }
  // The face across edge (p, q) from face f, or kInvalidIndex.
  Index across(Index f, Index p, Index q) const {
    const int k = edge_slot(f, p, q);
    return k < 0 ? kInvalidIndex : topo_.neighbor_face(f, k);
  }
  // The boundary neighbour of boundary vertex v that is not `other`.
  Index next_on_boundary(Index v, Index other) const {
    for (Index e : boundary_edges_[v]) {
      if (e == kInvalidIndex) continue;
      const Index w = topo_.other_vertex(e, v);
      if (w != other) return w;
    }
    return other;
  }
  // Vertices around interior vertex v in order, starting with w; empty if the fan is not a closed cycle.
  std::vector<Index> ring(Index v, Index w, Index start_face) const {
    std::vector<Index> r = {w};
    Index f = start_face, prev = w;
    for (Index guard = 0; guard < valence(v) + 1; ++guard) {
      const Index next = apex(f, v, prev);
      if (next == w) return r;
      r.push_back(next);
      const Index g = across(f, v, next);
      if (g == kInvalidIndex) return {};
      f = g;
      prev = next;
    }
    return {};
  }

 private:
  const std::vector<Triangle>& tris_;
  MeshTopology topo_;
  std::vector<std::array<Index, 2>> boundary_edges_;
};

// Zorin's one-sided weights around an extraordinary vertex of valence k: s_0 .. s_{k-1}; the centre gets 3/4.
std::vector<double> zorin_weights(std::size_t k) {
  if (k == 3) return {5.0 / 12, -1.0 / 12, -1.0 / 12};
  if (k == 4) return {3.0 / 8, 0.0, -1.0 / 8, 0.0};
  std::vector<double> s(k);
  for (std::size_t j = 0; j < k; ++j) {
    const double a = 2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(k);
    s[j] = (0.25 + std::cos(a) + 0.5 * std::cos(2 * a)) / static_cast<double>(k);
  }
  return s;
}

// The 8-point Butterfly (with reflected wings where a wing face is missing), or the 4-point rule on a boundary edge.
void butterfly(const LevelGeometry& g, Index a0, Index a1, Index f1, Index f2, StencilBuilder& out) {
  if (f2 == kInvalidIndex) {  // boundary edge: 4-point curve rule along the boundary
    out.add(a0, 9.0 / 16);
    out.add(a1, 9.0 / 16);
    out.add(g.next_on_boundary(a0, a1), -1.0 / 16);
    out.add(g.next_on_boundary(a1, a0), -1.0 / 16);
    return;
  }
  out.add(a0, 0.5);
  out.add(a1, 0.5);
  for (Index f : {f1, f2}) {
    const Index b = g.apex(f, a0, a1);
    out.add(b, 0.125);
    for (Index a : {a0, a1}) {  // the wing across edge (a, b)
      const Index other = a == a0 ? a1 : a0;
      const Index h = g.across(f, a, b);
      if (h != kInvalidIndex) {
        out.add(g.apex(h, a, b), -1.0 / 16);
      } else {  // reflect the inner vertex across the wing edge: c = a + b - other
        out.add(a, -1.0 / 16);
        out.add(b, -1.0 / 16);
        out.add(other, 1.0 / 16);
      }
    }
  }
}

// Zorin's one-sided stencil around extraordinary interior vertex v (valence k), w the other end of the edge.
bool one_sided(const LevelGeometry& g, Index v, Index w, Index f1, double scale, StencilBuilder& out) {
  const std::vector<Index> ring = g.ring(v, w, f1);
  if (ring.size() != g.valence(v) || ring.size() < 3) return false;
  const std::vector<double> s = zorin_weights(ring.size());
  for (std::size_t j = 0; j < ring.size(); ++j) out.add(ring[j], scale * s[j]);
  out.add(v, scale * 0.75);
  return true;
}

// rugosa's compact one-sided stencil: only the edge's two faces (v, w and the apexes b0, b1). Weights are the
// 4-point rule with linear precision in Zorin's characteristic map (ring vertex j at angle 2 pi j / k on the
// unit circle around v): b0, b1 get 1/8, w gets 1/2 - cos(2 pi / k) / 4, v gets (1 + cos(2 pi / k)) / 4.
// They sum to 1, and at valence 6 they are the regular 3/8, 3/8, 1/8, 1/8 mask.
void compact_one_sided(const LevelGeometry& g, Index v, Index w, Index f1, Index f2, double scale,
                       StencilBuilder& out) {
  const double c = std::cos(2 * std::numbers::pi / static_cast<double>(g.valence(v)));
  out.add(v, scale * 0.25 * (1 + c));
  out.add(w, scale * (0.5 - 0.25 * c));
  out.add(g.apex(f1, v, w), scale * 0.125);
  out.add(g.apex(f2, v, w), scale * 0.125);
}

void build_stencil(const LevelGeometry& g, Prediction p, Index e, StencilBuilder& out) {
  const MeshTopology& t = g.topo();
  const Index a0 = t.edges[e][0], a1 = t.edges[e][1];
  const Index f1 = t.edge_faces[e][0], f2 = t.edge_faces[e][1];
  out.clear();
  assert(p != Prediction::Midpoint);  // built without adjacency in the LiftingTransform constructor
  const bool interior = f2 != kInvalidIndex;
  if (p == Prediction::Butterfly || !interior || (g.regular(a0) && g.regular(a1))) {
    butterfly(g, a0, a1, f1, f2, out);
    return;
  }
  const bool x0 = !g.regular(a0), x1 = !g.regular(a1);
  const double scale = (x0 && x1) ? 0.5 : 1.0;  // both extraordinary: the mean of the two one-sided results
  if (p == Prediction::Compact) {
    if (x0) compact_one_sided(g, a0, a1, f1, f2, scale, out);
    if (x1) compact_one_sided(g, a1, a0, f1, f2, scale, out);
    return;
  }
  bool ok = true;
  if (x0) ok = ok && one_sided(g, a0, a1, f1, scale, out);
  if (x1) ok = ok && one_sided(g, a1, a0, f1, scale, out);
  if (!ok) {  // a fan that is not a cycle (cannot happen on a manifold): fall back to the 8-point stencil
    out.clear();
    butterfly(g, a0, a1, f1, f2, out);
  }
}

}  // namespace

Prediction parse_prediction(const std::string& s) {
  if (s == "midpoint") return Prediction::Midpoint;
  if (s == "butterfly") return Prediction::Butterfly;
  if (s == "zorin") return Prediction::Zorin;
  if (s == "compact") return Prediction::Compact;
  throw InvalidArgument("unknown prediction '" + s + "' (midpoint, butterfly, zorin, compact)");
}
Update parse_update(const std::string& s) {
  if (s == "none") return Update::None;
  if (s == "mean") return Update::Mean;
  if (s == "lsq") return Update::LeastSquares;
  throw InvalidArgument("unknown update '" + s + "' (none, mean, lsq)");
}
LiftingOrder parse_order(const std::string& s) {
  if (s == "pu") return LiftingOrder::PredictUpdate;
  if (s == "up") return LiftingOrder::UpdatePredict;
  throw InvalidArgument("unknown lifting order '" + s + "' (pu, up)");
}
const char* to_string(Prediction p) {
  constexpr const char* n[] = {"midpoint", "butterfly", "zorin", "compact"};
  return n[static_cast<int>(p)];
}
const char* to_string(Update u) {
  constexpr const char* n[] = {"none", "mean", "lsq"};
  return n[static_cast<int>(u)];
}
const char* to_string(LiftingOrder o) { return o == LiftingOrder::PredictUpdate ? "pu" : "up"; }

namespace {
// 1 + S_v, S_v = sum of s_{v,m} over the edges at v, in edge order.
std::vector<double> update_totals(const std::vector<std::array<Index, 2>>& edges,
                                  const std::vector<double>& update, Index num_even) {
  std::vector<double> totals(num_even, 0.0);
  for (Index e = 0; e < edges.size(); ++e)
    for (int k = 0; k < 2; ++k) totals[edges[e][k]] += update[2 * e + k];
  for (double& t : totals) t += 1.0;
  return totals;
}
}  // namespace

LiftingTransform::LiftingTransform(const SubdivisionHierarchy& h, const LiftingOptions& options) : options_(options) {
  if (options.update == Update::LeastSquares && options.predict != Prediction::Midpoint)
    throw InvalidArgument("the lsq update is derived for midpoint prediction only (use --update mean)");
  const int J = h.depth();
  levels_.resize(J);
  StencilBuilder sb;
  for (int j = 0; j < J; ++j) {
    Level& L = levels_[j];
    const HierarchyLevel& hl = h.levels[j];
    L.num_even = hl.num_vertices;
    L.num_odd = static_cast<Index>(hl.edges.size());
    L.edges = hl.edges;
    if (options.predict == Prediction::Midpoint) {
      // Two ends of the edge, one half each: no adjacency needed (the default pipeline's case).
      L.offsets.resize(std::size_t{L.num_odd} + 1);
      L.vertices.resize(2 * std::size_t{L.num_odd});
      L.weights.assign(2 * std::size_t{L.num_odd}, 0.5);
      for (Index e = 0; e < L.num_odd; ++e) {
        L.offsets[e] = 2 * e;
        L.vertices[2 * e] = L.edges[e][0];
        L.vertices[2 * e + 1] = L.edges[e][1];
      }
      L.offsets[L.num_odd] = 2 * L.num_odd;
    } else {
      const LevelGeometry g(h, j);
      assert(g.topo().edges == hl.edges);
      L.offsets.assign(1, 0);
      for (Index e = 0; e < L.num_odd; ++e) {
        build_stencil(g, options.predict, e, sb);
        L.vertices.insert(L.vertices.end(), sb.v.begin(), sb.v.end());
        L.weights.insert(L.weights.end(), sb.w.begin(), sb.w.end());
        L.offsets.push_back(static_cast<Index>(L.vertices.size()));
      }
    }
    if (options.update == Update::LeastSquares) {
      // 0-disk least squares for hat functions (algorithms.md 2.2): alpha_a = 5/4 (n_b - 1) / (n_a n_b - 1).
      std::vector<Index> valence(L.num_even, 0);
      for (const auto& e : L.edges) ++valence[e[0]], ++valence[e[1]];
      L.update.resize(2 * std::size_t{L.num_odd});
      for (Index e = 0; e < L.num_odd; ++e) {
        const double na = valence[L.edges[e][0]], nb = valence[L.edges[e][1]];
        L.update[2 * e] = 1.25 * (nb - 1) / (na * nb - 1);
        L.update[2 * e + 1] = 1.25 * (na - 1) / (na * nb - 1);
      }
    }
  }
  if (options.update == Update::Mean) {
    // Integrals from the finest level down: I_J = 1 per vertex; I_j(k) = I_{j+1}(k) + sum_m h_{k,m} I_{j+1}(m).
    std::vector<double> fine(h.levels[J].num_vertices, 1.0);
    for (int j = J - 1; j >= 0; --j) {
      Level& L = levels_[j];
      std::vector<double> coarse(fine.begin(), fine.begin() + L.num_even);
      for (Index e = 0; e < L.num_odd; ++e)
        for (Index i = L.offsets[e]; i < L.offsets[e + 1]; ++i)
          coarse[L.vertices[i]] += L.weights[i] * fine[L.num_even + e];
      L.update.resize(2 * std::size_t{L.num_odd});
      for (Index e = 0; e < L.num_odd; ++e)
        for (int k = 0; k < 2; ++k) L.update[2 * e + k] = fine[L.num_even + e] / (2 * coarse[L.edges[e][k]]);
      L.integral = coarse;
      fine = std::move(coarse);
    }
  }
  // The update-first order divides by 1 + S_v, which depends on the connectivity only.
  if (options.update != Update::None && options.order == LiftingOrder::UpdatePredict)
    for (Level& L : levels_) L.update_total = update_totals(L.edges, L.update, L.num_even);
}

Stencil LiftingTransform::stencil(int j, Index e) const {
  const Level& L = levels_[j];
  Stencil s;
  s.vertices.assign(L.vertices.begin() + L.offsets[e], L.vertices.begin() + L.offsets[e + 1]);
  s.weights.assign(L.weights.begin() + L.offsets[e], L.weights.begin() + L.offsets[e + 1]);
  return s;
}

namespace {
// P_m(x_even): the same code in analysis and synthesis, so that both get the same bits.
inline Vec3 prediction(const std::vector<Index>& offsets, const std::vector<Index>& vertices,
                       const std::vector<double>& weights, std::span<const Vec3> x, Index e) {
  Vec3 p = Vec3::Zero();
  for (Index i = offsets[e]; i < offsets[e + 1]; ++i) p += weights[i] * x[vertices[i]];
  return p;
}

// The value y at or next to y0 (a few units in the last place) for which rebuild(y) == want, where rebuild is
// what synthesis computes from y and is non-decreasing in it; y0 when there is none (rebuild skips `want`).
template <typename Rebuild>
double rebuildable(double want, double y0, Rebuild rebuild) {
  double y = y0;
  for (int step = 0; step < 4; ++step) {
    const double r = rebuild(y);
    if (r == want) return y;
    if (!(r == r)) break;  // NaN
    y = std::nextafter(y, r < want ? HUGE_VAL : -HUGE_VAL);
  }
  return y0;
}

// U_v = sum of s_{v,m} x_m over the edges at v (odd vertex m = num_even + e), in edge order: analysis and
// synthesis add in the same order, so they get the same bits.
std::vector<Vec3> update_sums(const std::vector<std::array<Index, 2>>& edges,
                              const std::vector<double>& update, std::span<const Vec3> x, Index num_even) {
  std::vector<Vec3> sums(num_even, Vec3::Zero());
  for (Index e = 0; e < edges.size(); ++e)
    for (int k = 0; k < 2; ++k) sums[edges[e][k]] += update[2 * e + k] * x[num_even + e];
  return sums;
}
}  // namespace

// x_m += sign * P_m(x_even) for every odd vertex of the level.
void LiftingTransform::predict(const Level& L, std::span<Vec3> x, double sign) const {
  const Index n = L.num_odd;
  detail::run_two_parts(options_.threads > 1 && n > (1u << 15), [&](int part) {
    const auto [first, last] = detail::half_of(n, part);
    for (Index e = static_cast<Index>(first); e < static_cast<Index>(last); ++e)
      x[L.num_even + e] += sign * prediction(L.offsets, L.vertices, L.weights, x, e);
  });
}

// Analysis without update, closed loop: gamma_m = x_m - P_m, and x_m replaced by what synthesis rebuilds from
// gamma_m, gamma_m + P_m. That is x_m itself unless x_m - P_m is not a double (x_m under half of P_m, say),
// where no coefficient gives x_m back; the finer levels are then predicted from the rebuilt x_m, as synthesis
// will predict them, so that such a coordinate costs only itself. The vertices so replaced are added to
// `replaced` (index, input position), one list per part.
void LiftingTransform::predict_closed_loop(
    const Level& L, std::span<Vec3> x, double scale, std::span<Vec3> coefficients,
    std::array<std::vector<std::pair<Index, Vec3>>, 2>& replaced) const {
  const Index n = L.num_odd;
  detail::run_two_parts(options_.threads > 1 && n > (1u << 15), [&](int part) {
    const auto [first, last] = detail::half_of(n, part);
    for (Index e = static_cast<Index>(first); e < static_cast<Index>(last); ++e) {
      const Vec3 p = prediction(L.offsets, L.vertices, L.weights, x, e);
      Vec3& x_m = x[L.num_even + e];
      const Vec3 gamma = x_m - p, rebuilt = gamma + p;
      if (rebuilt != x_m) [[unlikely]] {
        replaced[part].emplace_back(L.num_even + e, x_m);
        x_m = rebuilt;
      }
      coefficients[e] = scale * gamma;
    }
  });
}

WaveletDecomposition LiftingTransform::analyze(std::span<const Vec3> positions) const {
  return analyze(std::vector<Vec3>(positions.begin(), positions.end()));
}

WaveletDecomposition LiftingTransform::analyze(std::vector<Vec3> x, bool keep_input) const {
  const int J = depth();
  WaveletDecomposition d;
  d.approximations.resize(J + 1);
  d.coefficients.resize(J);
  auto scale_of = [&](int j) { return options_.normalize ? std::ldexp(1.0, -(J - 1 - j)) : 1.0; };
  if (options_.update == Update::None) {  // coarse to fine: the even vertices are never changed
    std::array<std::vector<std::pair<Index, Vec3>>, 2> replaced;
    for (int j = 0; j < J; ++j) {
      d.coefficients[j].resize(levels_[j].num_odd);
      predict_closed_loop(levels_[j], x, scale_of(j), d.coefficients[j], replaced);
    }
    // The approximations are the input's vertices, as they are without update.
    for (const auto& list : replaced)
      for (const auto& [m, input] : list) x[m] = input;
    for (int j = 0; j < J; ++j) d.approximations[j].assign(x.begin(), x.begin() + levels_[j].num_even);
    d.base = J > 0 ? d.approximations.front() : x;
    if (keep_input) d.approximations[J] = std::move(x);
    return d;
  }
  if (keep_input) d.approximations[J] = x;
  const bool pu = options_.order == LiftingOrder::PredictUpdate;
  for (int j = J - 1; j >= 0; --j) {
    const Level& L = levels_[j];
    // Each update is chosen, within a few units in the last place, so that synthesis gives x_v back.
    if (!pu) {
      // lambda_v = (x_v + T_v) / (1 + S_v), T_v = sum s x_m, S_v = sum s: a weighted average, so affine
      // invariant. Synthesis: x_v = (1 + S_v) lambda_v - T_v.
      const std::vector<Vec3> sum = update_sums(L.edges, L.update, x, L.num_even);
      for (Index v = 0; v < L.num_even; ++v) {
        const double w = L.update_total[v];
        for (int c = 0; c < 3; ++c) {
          const double t = sum[v][c];
          x[v][c] = rebuildable(x[v][c], (x[v][c] + t) / w, [&](double y) { return w * y - t; });
        }
      }
    }
    predict(L, x, -1.0);
    if (pu) {
      // lambda_v = x_v + U_v, U_v = sum s gamma_m. Synthesis: x_v = lambda_v - U_v.
      const std::vector<Vec3> sum = update_sums(L.edges, L.update, x, L.num_even);
      for (Index v = 0; v < L.num_even; ++v)
        for (int c = 0; c < 3; ++c) {
          const double u = sum[v][c];
          x[v][c] = rebuildable(x[v][c], x[v][c] + u, [&](double y) { return y - u; });
        }
    }
    const double scale = scale_of(j);
    d.coefficients[j].resize(L.num_odd);
    for (Index e = 0; e < L.num_odd; ++e) d.coefficients[j][e] = scale * x[L.num_even + e];
    x.resize(L.num_even);
    d.approximations[j] = x;
  }
  d.base = x;
  return d;
}

std::vector<Vec3> LiftingTransform::synthesize(const WaveletDecomposition& d) const {
  const int J = depth();
  if (static_cast<int>(d.coefficients.size()) != J)
    throw InvalidArgument(fmt::format("{} coefficient levels for a {}-level hierarchy", d.coefficients.size(), J));
  if (J > 0 && d.base.size() != levels_[0].num_even)
    throw InvalidArgument(fmt::format("{} base positions for {} base vertices", d.base.size(), levels_[0].num_even));
  std::vector<Vec3> x = d.base;
  const bool pu = options_.order == LiftingOrder::PredictUpdate;
  for (int j = 0; j < J; ++j) {
    const Level& L = levels_[j];
    if (d.coefficients[j].size() != L.num_odd)
      throw InvalidArgument(fmt::format("level {} has {} coefficients for {} edges", j, d.coefficients[j].size(), L.num_odd));
    const double scale = options_.normalize ? std::ldexp(1.0, J - 1 - j) : 1.0;
    x.resize(std::size_t{L.num_even} + L.num_odd);
    for (Index e = 0; e < L.num_odd; ++e) x[L.num_even + e] = scale * d.coefficients[j][e];
    if (!L.update.empty() && pu) {
      const std::vector<Vec3> sum = update_sums(L.edges, L.update, x, L.num_even);
      for (Index v = 0; v < L.num_even; ++v) x[v] -= sum[v];
    }
    predict(L, x, +1.0);
    if (!L.update.empty() && !pu) {
      const std::vector<Vec3> sum = update_sums(L.edges, L.update, x, L.num_even);
      for (Index v = 0; v < L.num_even; ++v) x[v] = L.update_total[v] * x[v] - sum[v];
    }
  }
  return x;
}

WaveletDecomposition analyze(const SubdivisionHierarchy& h, const TriangleMesh& mesh, const LiftingOptions& options) {
  return LiftingTransform(h, options).analyze(level_ordered_positions(h, mesh));
}

SubdivisionHierarchy hierarchy_from_base(const std::vector<Triangle>& base, Index base_vertices, int levels) {
  SubdivisionHierarchy h;
  h.levels.resize(levels + 1);
  h.levels[0].triangles = base;
  for (int j = 0; j <= levels; ++j) {
    HierarchyLevel& L = h.levels[j];
    L.num_vertices = j == 0 ? base_vertices : h.levels[j - 1].num_vertices + static_cast<Index>(h.levels[j - 1].edges.size());
    const MeshTopology topo = build_topology(L.triangles, L.num_vertices);
    L.num_edges = topo.num_edges();
    if (j < levels) {
      L.edges = topo.edges;
      L.face_edges = topo.face_edges;
      h.levels[j + 1].triangles = subdivide_1to4(L.triangles, L.num_vertices, topo).triangles;
    }
  }
  const Index nv = h.levels[levels].num_vertices;
  h.vertex_order.resize(nv);
  std::iota(h.vertex_order.begin(), h.vertex_order.end(), Index{0});
  h.vertex_rank = h.vertex_order;
  h.face_order.resize(h.levels[levels].triangles.size());
  std::iota(h.face_order.begin(), h.face_order.end(), Index{0});
  h.component_levels = {levels};
  return h;
}

}  // namespace rugosa
