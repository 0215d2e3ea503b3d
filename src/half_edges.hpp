#pragma once
// Pairing the half-edges of an indexed triangle mesh, for the passes that need twins but not the full
// MeshTopology (hierarchy recovery, the manifold check): half-edges are bucketed on their smaller endpoint (a
// counting sort, each half of the faces by its own thread), and in each bucket (about 6 entries) every
// half-edge finds its partner by comparing with all the others (a large bucket is sorted instead), each half
// of the vertex range by its own thread (half_edges.cpp). Memory while pairing: 8 bytes per half-edge (12 with
// the AVX-512 kernel, which stores each bucket's twins at its slots first) and 20 per vertex, nothing kept.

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

/// How pair_half_edges matches the half-edges in each bucket: `fastest` takes the AVX-512 kernel when the
/// processor has it (AVX-512 F and CD), `portable` the plain C++ one. Both give the same twins (tested).
enum class PairingKernel { fastest, portable };

/// Half-edge h = 3 f + k runs from tris[f][k] to tris[f][(k + 1) % 3]. Writes twins[h] = t and twins[t] = h
/// for the two half-edges of every edge that has exactly two, with kSameWay or-ed into the value when they
/// run the same way (their faces disagree on orientation), and twins[h] = kInvalidIndex for a boundary one.
/// Counts the corners at every vertex into corners_at (size nv). Returns, for each half of the vertex range,
/// an edge {lo, hi} with more than two half-edges, or {kInvalidIndex, kInvalidIndex}; when there is one,
/// `twins` is unspecified. Runs on two threads for large meshes. \pre every index < nv, no face repeats a
/// vertex, tris.size() <= kMaxPairedFaces, twins.size() == 3 tris.size().
CrowdedEdges pair_half_edges(std::span<const Triangle> tris, Index nv, std::span<Index> corners_at,
                             std::span<Index> twins, PairingKernel kernel = PairingKernel::fastest);

/// Whether PairingKernel::fastest runs the AVX-512 kernel on this processor.
bool pairing_has_simd_kernel();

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
