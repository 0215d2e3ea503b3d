#pragma once
// Pairing the half-edges of an indexed triangle mesh, for the passes that need twins but not the full
// MeshTopology (hierarchy recovery, the manifold check): half-edges are bucketed on their smaller endpoint (a
// counting sort, each half of the faces by its own thread), and in each bucket (about 6 entries) every half-edge
// finds its partner by comparing with all the others (a large bucket is sorted instead), each half of the vertex
// range by its own thread. Memory while pairing: 8 bytes per half-edge and 20 per vertex, nothing kept.

#include "parallel.hpp"

#include <rugosa/mesh.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cassert>
#include <memory>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

namespace rugosa::detail {

/// Set in the half-edge ids given to pair_half_edges' callback when both half-edges run the same way.
constexpr Index kSameWay = Index{1} << 31;
/// Meshes up to this many faces keep half-edge ids (3 f + k) below kSameWay.
constexpr Index kMaxPairedFaces = (kSameWay - 1) / 3;

/// The next and the previous half-edge of h's face (half-edge h = 3 f + k).
inline Index next_half(Index h) { return h % 3 == 2 ? h - 2 : h + 1; }
inline Index prev_half(Index h) { return h % 3 == 0 ? h + 2 : h - 1; }

/// True when every index is below nv and no face repeats a vertex: what pair_half_edges needs, checked cheaply.
inline bool proper_faces(std::span<const Triangle> tris, Index nv) {
  return std::all_of(tris.begin(), tris.end(), [nv](const Triangle& t) {
    return t[0] < nv && t[1] < nv && t[2] < nv && t[0] != t[1] && t[1] != t[2] && t[2] != t[0];
  });
}

/// Where pair_half_edges found an edge with more than two half-edges (at most one per half of the vertices).
using CrowdedEdges = std::array<std::array<Index, 2>, 2>;
inline bool any_crowded(const CrowdedEdges& c) { return c[0][0] != kInvalidIndex || c[1][0] != kInvalidIndex; }

/// Half-edge h = 3 f + k runs from tris[f][k] to tris[f][(k + 1) % 3]. Calls pair(h, t) and pair(t, h) for the two
/// half-edges of every edge that has exactly two, with kSameWay or-ed into the second argument when they run the
/// same way (their faces disagree on orientation); calls nothing for boundary edges. Counts the corners at every
/// vertex into corners_at (size nv). Returns, for each half of the vertex range, an edge {lo, hi} with more than two
/// half-edges, or {kInvalidIndex, kInvalidIndex}. `pair` runs on two threads for large meshes: it must only
/// write the slots of its first argument. \pre every index < nv, tris.size() <= kMaxPairedFaces.
template <typename Pair>
CrowdedEdges pair_half_edges(std::span<const Triangle> tris, Index nv, std::span<Index> corners_at, Pair pair) {
  struct Keyed {
    Index hi;    // larger endpoint; the bucket is the smaller one
    Index half;  // half-edge id, | kSameWay when it runs from hi to the bucket's vertex
  };
  struct Count {
    Index bucket;  // half-edges whose smaller endpoint is the vertex, then the part's cursor into them
    Index corner;  // faces at the vertex
  };
  assert(corners_at.size() == nv && tris.size() <= kMaxPairedFaces);
  const Index nf = static_cast<Index>(tris.size());
  const bool parallel = nf >= (Index{1} << 16);
  CrowdedEdges crowded{{{kInvalidIndex, kInvalidIndex}, {kInvalidIndex, kInvalidIndex}}};
  // A counting sort of the half-edges on their smaller endpoint, each half of the faces counted and placed by its
  // own thread (a bucket holds the first half's half-edges, then the second's: face order), then each half of
  // the buckets sorted by its own thread.
  auto faces_of = [nf](int part) { return std::array<Index, 2>{part == 0 ? 0 : nf / 2, part == 0 ? nf / 2 : nf}; };
  std::array<std::vector<Count>, 2> counts;
  run_two_parts(parallel, [&](int part) {
    counts[part].assign(nv, Count{0, 0});
    Count* c = counts[part].data();
    const auto [first, last] = faces_of(part);
    for (Index f = first; f < last; ++f) {
      const Triangle& t = tris[f];
      for (int k = 0; k < 3; ++k) {
        ++c[t[k]].corner;
        ++c[std::min(t[k], t[(k + 1) % 3])].bucket;
      }
    }
  });
  std::vector<Index> offsets(std::size_t{nv} + 1);
  Index sum = 0;
  for (Index v = 0; v < nv; ++v) {
    Count &c0 = counts[0][v], &c1 = counts[1][v];
    offsets[v] = sum;
    corners_at[v] = c0.corner + c1.corner;
    sum += std::exchange(c0.bucket, sum);
    sum += std::exchange(c1.bucket, sum);
  }
  offsets[nv] = sum;
  const auto keys = std::make_unique_for_overwrite<Keyed[]>(sum);
  run_two_parts(parallel, [&](int part) {
    Count* c = counts[part].data();
    const auto [first, last] = faces_of(part);
    for (Index f = first; f < last; ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = tris[f][k], b = tris[f][(k + 1) % 3];
        keys[c[std::min(a, b)].bucket++] = {std::max(a, b), (3 * f + static_cast<Index>(k)) | (a > b ? kSameWay : 0)};
      }
  });
  std::array<std::vector<Count>, 2>().swap(counts);
  const Index split = parallel ? nv / 2 : nv;
  constexpr std::ptrdiff_t kSmallBucket = 12;
  run_two_parts(parallel, [&](int part) {
    for (Index v = part == 0 ? 0 : split, end = part == 0 ? split : nv; v < end; ++v) {
      Keyed* first = keys.get() + offsets[v];
      Keyed* last = keys.get() + offsets[v + 1];
      const std::ptrdiff_t n = last - first;
      if (n <= kSmallBucket) {
        // Each half-edge looks for its partner among all of the bucket's: a fixed pattern of comparisons, where
        // sorting about six random keys would mispredict a branch at every other step.
        for (std::ptrdiff_t i = 0; i < n; ++i) {
          const Index hi = first[i].hi;
          std::ptrdiff_t partner = i;
          int count = 0;
          for (std::ptrdiff_t j = 0; j < n; ++j) {
            const bool same = first[j].hi == hi;
            count += same;
            partner = same && j != i ? j : partner;
          }
          if (count == 2) {
            const Index a = first[i].half, b = first[partner].half;
            pair(a & ~kSameWay, (b & ~kSameWay) | ((a ^ b) & kSameWay ? 0 : kSameWay));
          } else if (count > 2 && crowded[part][0] == kInvalidIndex) {
            crowded[part] = {v, hi};
          }
        }
        continue;
      }
      for (Keyed* i = first + 1; i < last; ++i)
        for (Keyed* j = i; j > first && j->hi < (j - 1)->hi; --j) std::swap(*j, *(j - 1));
      for (Keyed* run = first; run != last;) {
        Keyed* run_end = run + 1;
        while (run_end != last && run_end->hi == run->hi) ++run_end;
        if (run_end - run == 2) {
          const Index same_way = (run[0].half ^ run[1].half) & kSameWay ? 0 : kSameWay;
          pair(run[0].half & ~kSameWay, (run[1].half & ~kSameWay) | same_way);
          pair(run[1].half & ~kSameWay, (run[0].half & ~kSameWay) | same_way);
        } else if (run_end - run > 2 && crowded[part][0] == kInvalidIndex) {
          crowded[part] = {v, run->hi};
        }
        run = run_end;
      }
    }
  });
  return crowded;
}

/// After pair_half_edges, over n_half = 3 #F half-edges whose twins twin(h) are known (kInvalidIndex on a
/// boundary): true when no twins run the same way, no two neighbouring faces have the same third vertex (a
/// duplicate face), and the corners at every vertex form one fan (rotating from one corner reaches all
/// corners_at[v] of them). from(h) is the vertex half-edge h starts at. With the twins of a mesh that has no
/// crowded edge and no degenerate face, this is validate()'s manifold test with consistent orientation. Runs
/// on two threads for large meshes. ahead(h) is called a while before twin() or from() read half-edge h's
/// face: a prefetch of what they read there overlaps the walks' cache misses.
template <typename Twin, typename From, typename Ahead>
bool single_oriented_fans(Index n_half, Index nv, std::span<const Index> corners_at, Twin twin, From from,
                          Ahead ahead) {
  constexpr Index kNoTwin = kInvalidIndex;
  const auto opposite = [&](Index h) { return from(prev_half(h)); };  // the face's vertex off half-edge h
  // One corner per vertex starts its walk (any one: the two threads may race to write it).
  std::vector<Index> first_corner(nv, kInvalidIndex);
  for_two_halves(n_half, Index{1} << 18, [&](std::size_t first, std::size_t last) {
    for (Index h = static_cast<Index>(first); h < last; ++h)
      std::atomic_ref<Index>(first_corner[from(h)]).store(h, std::memory_order_relaxed);
  });
  // Every interior edge at a vertex is crossed by the vertex's walk, which checks the twins' orientation and
  // third vertices on the way. The walks start in face order, so that consecutive walks visit nearby faces (in
  // vertex order they did not on files written level by level, whose vertex numbers jump between levels: 10-18%
  // slower), and kWalks of them advance in turn, a step in two rounds: one reads the twin and
  // asks for the face across it, the next crosses into that face. On a shuffled mesh every face is a cache miss,
  // and this way the misses of all walks are under way together.
  constexpr int kWalks = 16;
  struct Walk {
    Index start = kInvalidIndex, at = 0, seen = 0, corners = 0;
    Index next = kNoTwin;  // the twin to cross in the next round, or kNoTwin: read it from `at`'s face first
    bool forwards = true;
  };
  std::atomic<bool> ok{true};
  for_two_halves(n_half, Index{1} << 18, [&](std::size_t first, std::size_t last) {
    std::array<Walk, kWalks> walks;
    Index h0 = static_cast<Index>(first);
    int active = 0;
    auto finish = [&](Walk& w, bool good) {
      if (!good || w.seen != w.corners) ok.store(false, std::memory_order_relaxed);
      w.start = kInvalidIndex;
      --active;
    };
    // Crosses from half-edge x to its twin t: false when they run the same way or their faces are duplicates.
    auto crossable = [&](Index x, Index t) { return (t & kSameWay) == 0 && opposite(x) != opposite(t); };
    // Crosses w.next; false when the walk ended.
    auto cross = [&](Walk& w) {
      const Index t = std::exchange(w.next, kNoTwin);
      if (w.forwards) {  // across the half-edge coming into the vertex
        if (!crossable(prev_half(w.at), t)) return finish(w, false), false;
        if (t == w.start) return finish(w, true), false;
        w.at = t;
      } else {
        if (!crossable(w.at, t)) return finish(w, false), false;
        w.at = next_half(t);
      }
      if (++w.seen > w.corners) return finish(w, false), false;
      return true;
    };
    // Reads the twin that w crosses next, from `at`'s face.
    auto look = [&](Walk& w) {
      if (w.forwards) {
        w.next = twin(prev_half(w.at));
        if (w.next == kNoTwin) {  // open fan: go back from the start to the boundary's other side
          w.forwards = false;
          w.at = w.start;
        }
      }
      if (!w.forwards) {
        w.next = twin(w.at);
        if (w.next == kNoTwin) return finish(w, true);
      }
      ahead(w.next & ~kSameWay);
    };
    while (ok.load(std::memory_order_relaxed)) {
      for (Walk& w : walks) {
        if (w.start == kInvalidIndex) {  // take the next vertex in a face
          while (h0 < last && first_corner[from(h0)] != h0) ++h0;
          if (h0 == last) continue;
          w = {h0, h0, 1, corners_at[from(h0)], kNoTwin, true};
          ++h0;
          ++active;
          continue;
        }
        if (w.next != kNoTwin && !cross(w)) continue;
        look(w);
      }
      if (active == 0 && h0 == last) break;
    }
  });
  return ok.load();
}

}  // namespace rugosa::detail
