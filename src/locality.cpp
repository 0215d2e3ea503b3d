// Space-filling-curve orders for cache locality:
//   G. M. Morton, "A computer oriented geodetic data base and a new technique in file sequencing", IBM, 1966
//   (the Z-order curve: interleaved bits of the quantised coordinates).
// Both orders are one counting sort each (cells, then first vertices): linear time, no comparison sort.

#include "locality.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

namespace rugosa::detail {
namespace {

constexpr std::size_t kMinFaces = std::size_t{1} << 16;  // below this, every array fits the caches
constexpr int kAxisBits = 10;                            // 2^30 cells at most
constexpr Index kPerCell = 16;

// The low 10 bits of x, moved to every third bit.
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x30000ffu;
  x = (x | (x << 8)) & 0x300f00fu;
  x = (x | (x << 4)) & 0x30c30c3u;
  x = (x | (x << 2)) & 0x9249249u;
  return x;
}

// Whether the faces and the vertices already come in a local order, from 2^14 faces, one at a pseudo-random place
// in each of as many equal stretches (evenly spaced ones could all fall on the same place of a periodic pattern):
// at least half of them share a vertex with the next face, and at least a tenth of their edges join vertices
// whose numbers differ by less than 1/256 of the vertex count (files written level by level have a quarter to a
// half of them so, the edges between two new vertices; a file with shuffled vertices about 1%).
bool already_local(std::span<const Triangle> tris, std::size_t nv) {
  const std::size_t samples = 1 << 14, stretch = (tris.size() - 1) / samples, near = nv / 256;
  std::size_t sharing = 0, short_edges = 0;
  for (std::size_t s = 0; s < samples; ++s) {
    const std::size_t f = s * stretch + (s * 2654435761u) % stretch;
    const Triangle &a = tris[f], &b = tris[f + 1];
    sharing += std::any_of(a.begin(), a.end(), [&](Index v) { return v == b[0] || v == b[1] || v == b[2]; });
    for (int k = 0; k < 3; ++k) short_edges += (a[k] > a[(k + 1) % 3] ? a[k] - a[(k + 1) % 3] : a[(k + 1) % 3] - a[k]) < near;
  }
  return 2 * sharing >= samples && 10 * short_edges >= 3 * samples;
}

}  // namespace

LocalOrder local_order(std::span<const Triangle> tris, std::span<const Vec3> positions) {
  LocalOrder order;
  if (tris.size() < kMinFaces || already_local(tris, positions.size())) return order;
  const std::size_t nv = positions.size(), nf = tris.size();
  std::array<Vec3, 2> lo, hi;
  run_two_parts(true, [&](int part) {
    Vec3 low = Vec3::Constant(INFINITY), high = Vec3::Constant(-INFINITY);  // not lo[part]: one cache line
    const auto [first, last] = half_of(nv, part);
    for (std::size_t v = first; v < last; ++v)
      if (positions[v].allFinite()) {
        low = low.cwiseMin(positions[v]);
        high = high.cwiseMax(positions[v]);
      }
    lo[part] = low;
    hi[part] = high;
  });
  const Vec3 low = lo[0].cwiseMin(lo[1]), extent = hi[0].cwiseMax(hi[1]) - low;
  // About kPerCell vertices per cell, in input order inside one: the cells are small enough for locality, and
  // the counts of both sorts (per cell, then per group of kPerCell ranks) stay in the second-level cache, where one
  // count per vertex would not (measured: the faces' sort took half the time, the recovery after it a little more).
  int bits = 1;
  while (bits < 3 * kAxisBits && (std::size_t{1} << bits) < nv / kPerCell) ++bits;
  const double per_axis = double(1 << kAxisBits);
  Vec3 scale;
  for (int a = 0; a < 3; ++a) scale[a] = extent[a] > 0 ? per_axis / extent[a] : 0.0;
  std::vector<Index> cell(nv);
  for_two_halves(nv, 0, [&](std::size_t first, std::size_t last) {
    for (std::size_t v = first; v < last; ++v) {
      std::uint32_t code = 0;
      if (positions[v].allFinite())
        for (int a = 0; a < 3; ++a) {
          const double q = (positions[v][a] - low[a]) * scale[a];  // NaN for an infinite extent: cell 0
          code |= spread_bits(static_cast<std::uint32_t>(q > 0 ? std::min(q, per_axis - 1) : 0.0)) << a;
        }
      cell[v] = code >> (3 * kAxisBits - bits);
    }
  });
  order.vertex_rank.resize(nv);
  order.vertex_at.resize(nv);
  counting_sort(nv, std::size_t{1} << bits, true, [&](std::size_t v) { return cell[v]; },
                [&](std::size_t v, Index slot) {
                  order.vertex_rank[v] = slot;
                  order.vertex_at[slot] = static_cast<Index>(v);
                });
  // Faces by their first vertex's rank (a bucket per kPerCell ranks), in input order within a bucket.
  const auto& rank = order.vertex_rank;
  order.face_at.resize(nf);
  order.faces.resize(nf);
  counting_sort(nf, nv / kPerCell + 1, true, [&](std::size_t f) { return rank[tris[f][0]] / kPerCell; },
                [&](std::size_t f, Index slot) {
                  order.face_at[slot] = static_cast<Index>(f);
                  order.faces[slot] = {rank[tris[f][0]], rank[tris[f][1]], rank[tris[f][2]]};
                });
  return order;
}

}  // namespace rugosa::detail
