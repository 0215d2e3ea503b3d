// Recovery of the 1-to-4 subdivision hierarchy of a semi-regular mesh.
//
// Based on:
//   G. Taubin, "Detecting and reconstructing subdivision connectivity", The Visual Computer 18(5-6), 2002
//   (the covering-mesh test: every coarse triangle is a centre face and its three neighbours);
//   the seeded linear-time crawler of the Wavelet Transform Toolkit (WTT, uvic-aurora), described in
//   ../shared/docs/algorithms.md section 3.2 and reimplemented here from that description.
//
// One level down: guess a centre face (one of a face and its three neighbours is one), then crawl. The centre
// faces of a subdivided mesh are found from one another: around an odd vertex (valence 6) the two centre faces
// sit three faces apart. Every neighbour of a centre face is a corner face owned by it. A crawl is accepted when
// no face is both a centre and a corner, no vertex is both even (a corner's apex) and odd (a centre's vertex),
// every odd vertex is regular, and the coarse faces found across each odd vertex agree on their shared edge.
//
// Speed: on a shuffled file every adjacency lookup would be a cache miss, so such a file is first put in a local
// order (faces and vertices along a space-filling curve, locality.hpp); the crawl takes its seeds in the input's
// order and names input vertices, so the result is the same as in the input's order. Each face keeps its
// vertices, the twins of its half-edges (built by two threads) and its role in one half cache line, and the crawl
// first reads the surroundings of a batch of centre faces (independent loads that the processor overlaps) before
// it decides on them one by one. The coarse levels get their twins from the crawl itself: no level's adjacency is
// built twice.

#include "half_edges.hpp"
#include "hierarchy_internal.hpp"
#include "locality.hpp"
#include "parallel.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <cassert>
#include <numeric>
#include <thread>

namespace rugosa {
namespace {

// Half-edge h = 3 f + k of a level runs from tris[f][k] to tris[f][(k + 1) % 3]. twin[h] is the other half-edge
// of its edge, with kFlipped set when both run the same way (their faces disagree on orientation), or kNoTwin on a
// boundary edge.
constexpr Index kNoTwin = kInvalidIndex;
constexpr Index kFlipped = detail::kSameWay;
constexpr Index kMaxFaces = detail::kMaxPairedFaces;  // half-edge ids stay below the flag bit

using detail::next_half;
using detail::prev_half;

// A face of a level during recovery, in input vertex ids, with everything the crawl reads and writes of it in
// one half cache line: on a shuffled mesh each face costs one miss, not three.
struct alignas(32) Face {
  Triangle tri;
  std::array<Index, 3> twin;
  Index role;  // kUnvisited, kCorner, or (a centre face) its coarse face
};
using LevelView = std::span<Face>;
using Faces = std::vector<Face, detail::UninitializedAllocator<Face>>;  // filled by two threads (parallel.hpp)

// Facts about the vertices that hold at every level: an even vertex keeps its number of faces and its
// boundary status when its level is subdivided. The crawl reads only `kind`, a byte per vertex (a quarter of
// `faces`, so more of it stays in the caches), through a copy that also holds each vertex's class (see
// kClass).
struct VertexFacts {
  enum : std::uint8_t { kBoundary = 1, kRegular = 2 };
  std::vector<Index> faces;        // faces around each vertex
  std::vector<std::uint8_t> kind;  // kBoundary: on a boundary edge; kRegular: 6 faces inside, 3 on the boundary
  bool boundary(Index v) const { return kind[v] & kBoundary; }
  bool regular(Index v) const { return kind[v] & kRegular; }
  Index valence(Index v) const { return faces[v] + boundary(v); }
};

constexpr Index kUnvisited = kInvalidIndex;
constexpr Index kCorner = kInvalidIndex - 1;

// The faces `tris` with the twins of their half-edges, their vertex facts and their number of edges; empty when an
// edge has more than two faces.
Faces input_faces(std::span<const Triangle> tris, Index nv, VertexFacts& facts, Index& edges) {
  const Index nf = static_cast<Index>(tris.size());
  constexpr std::size_t kMinParallel = std::size_t{1} << 16;
  facts.faces.assign(nv, 0);
  facts.kind.assign(nv, 0);
  // The twins first, on their own, and the faces after the pairing has freed its buckets: the faces then take
  // the buckets' memory instead of fresh pages (about 20 bytes a face less at the peak than faces and buckets
  // side by side), for one more sequential pass.
  auto twins = std::make_unique_for_overwrite<Index[]>(std::size_t{3} * nf);  // the pairing writes each one
  const detail::CrowdedEdges crowded =
      detail::pair_half_edges(tris, nv, facts.faces, {twins.get(), std::size_t{3} * nf});
  if (detail::any_crowded(crowded)) return {};
  Faces faces(nf);
  // Boundary vertices are marked on the way; both threads may mark one (with the same value).
  auto mark_boundary = [&](Index v) {
    std::atomic_ref<std::uint8_t>(facts.kind[v]).store(VertexFacts::kBoundary, std::memory_order_relaxed);
  };
  std::atomic<std::size_t> boundary_halves{0};
  detail::for_two_halves(nf, kMinParallel, [&](std::size_t first, std::size_t last) {
    std::size_t boundary = 0;
    for (std::size_t f = first; f < last; ++f) {
      faces[f] = {tris[f], {twins[3 * f], twins[3 * f + 1], twins[3 * f + 2]}, kUnvisited};
      for (int k = 0; k < 3; ++k)
        if (twins[3 * f + k] == kNoTwin) {
          mark_boundary(tris[f][k]);
          mark_boundary(tris[f][(k + 1) % 3]);
          ++boundary;
        }
    }
    boundary_halves += boundary;
  });
  edges = static_cast<Index>((std::size_t{3} * nf + boundary_halves) / 2);
  twins.reset();
  detail::for_two_halves(nv, kMinParallel, [&](std::size_t first, std::size_t last) {
    for (std::size_t v = first; v < last; ++v)
      if (facts.faces[v] == (facts.kind[v] ? 3u : 6u)) facts.kind[v] |= VertexFacts::kRegular;
  });
  return faces;
}

// A vertex's state during one level's crawl: its VertexFacts::kind bits, and its class in the bits above
// them. One byte array for both: the crawl reads a vertex's kind and class together (two arrays of #V bytes
// did not fit the second-level cache together at 655k vertices).
enum : std::uint8_t { kUnclassified = 0, kEven = 4, kOdd = 8, kClass = kEven | kOdd };
static_assert((kClass & (VertexFacts::kBoundary | VertexFacts::kRegular)) == 0);

// One level down, in input vertex ids: coarse face r = (A, B, C) with the twins of its half-edges, its
// children in the finer level (corner at A, at B, at C, centre) and its odd vertices on AB, BC, CA; and its
// number of edges.
struct CoarseStep {
  Faces faces;
  Index edges = 0;
  std::vector<std::array<Index, 4>, detail::UninitializedAllocator<std::array<Index, 4>>> children;
  std::vector<std::array<Index, 3>, detail::UninitializedAllocator<std::array<Index, 3>>> odd;

  void truncate(std::size_t n) {
    faces.resize(n);
    children.resize(n);
    odd.resize(n);
  }
};

// Walking around a vertex: `half` is a half-edge at the vertex, `leaves` whether it starts there, `flipped`
// whether its face is oriented against the face the walk started in, `turned` whether any face it crossed
// into was oriented against the one before.
struct Rotation {
  Index half;
  bool leaves;
  bool flipped;
  bool turned;
};

// Crosses rotation.half (whose twin is t) into the next face and takes that face's other half-edge at the vertex.
bool cross(Rotation& r, Index t) {
  if (t == kNoTwin) return false;
  const bool flip = (t & kFlipped) != 0;
  t &= ~kFlipped;
  const bool t_leaves = flip ? r.leaves : !r.leaves;
  r.half = t_leaves ? prev_half(t) : next_half(t);
  r.leaves = !t_leaves;
  r.flipped ^= flip;
  r.turned |= flip;
  return true;
}

// What the crawl reads around a centre face before it decides anything (only reads, so that a batch of them
// overlaps its cache misses).
struct Surroundings {
  std::array<Index, 3> corner;         // the face across edge k, or kInvalidIndex
  std::array<Index, 3> apex;           // its vertex off edge k
  std::array<Index, 3> across;         // the face three faces around vertex k
  std::array<std::uint8_t, 3> left_at; // the step (1 to 3) at which that walk left the mesh; 0: it did not
  std::array<std::uint8_t, 3> slot;    // vertex k's corner in `across`
  std::array<bool, 3> flipped;         // `across` is oriented against the centre face
  bool turned;                         // some two faces the walks crossed between disagree on orientation
};

constexpr std::size_t kBatch = 32;

Index twin_of(const LevelView& L, Index h) { return L[h / 3].twin[h % 3]; }

// Each step of the walks first asks for the faces the next step reads, for the whole batch (prefetches do not wait),
// so that the batch's misses overlap instead of as many as the processor's window holds.
void survey(const LevelView& L, std::span<const Index> centres, Surroundings* out) {
  std::array<std::array<Rotation, 3>, kBatch> rot;
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (const Index t = L[centres[i]].twin[k]; t != kNoTwin) __builtin_prefetch(&L[(t & ~kFlipped) / 3]);
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Index h = 3 * centres[i] + static_cast<Index>(k);
      Surroundings& s = out[i];
      rot[i][k] = {h, true, false, false};
      s.left_at[k] = 0;
      const Index t = L[centres[i]].twin[k];
      if (!cross(rot[i][k], t)) {
        s.corner[k] = kInvalidIndex;
        s.left_at[k] = 1;
        continue;
      }
      const Index g = (t & ~kFlipped) / 3;
      s.corner[k] = g;
      s.apex[k] = L[g].tri[prev_half(t & ~kFlipped) % 3];
    }
  for (std::uint8_t step = 2; step <= 3; ++step)
    for (std::size_t i = 0; i < centres.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (out[i].left_at[k] == 0) {
          if (!cross(rot[i][k], twin_of(L, rot[i][k].half)))
            out[i].left_at[k] = step;
          else if (step == 2)
            __builtin_prefetch(&L[rot[i][k].half / 3]);
        }
  for (std::size_t i = 0; i < centres.size(); ++i) {
    out[i].turned = false;
    for (int k = 0; k < 3; ++k) {
      const Rotation& r = rot[i][k];
      out[i].across[k] = r.half / 3;
      __builtin_prefetch(&L[r.half / 3]);  // settle() reads its role: one miss per face, overlapped
      out[i].slot[k] = static_cast<std::uint8_t>(r.leaves ? r.half % 3 : next_half(r.half) % 3);
      out[i].flipped[k] = r.flipped;
      out[i].turned |= r.turned;
    }
  }
}

// survey() for a batch whose walks all cross twins of the same orientation and none leaves the mesh, as in a
// closed, consistently oriented mesh; false (and `out` unspecified) when one does not, for survey() to redo
// the batch. The walks' state is then just a face and a slot: each step reads the twin of the slot after the
// one it came in by (the half-edge that leaves the vertex), and needs none of cross()'s cases.
bool survey_oriented(const LevelView& L, std::span<const Index> centres, Surroundings* out) {
  constexpr std::array<std::uint8_t, 3> kNext = {1, 2, 0}, kPrev = {2, 0, 1};
  std::array<std::array<Index, 3>, kBatch> at;  // the twin the walk crosses next
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Index t = L[centres[i]].twin[k];
      if (t >= kFlipped) return false;  // kNoTwin, or flipped
      __builtin_prefetch(&L[t / 3]);
      at[i][k] = t;
    }
  for (std::size_t i = 0; i < centres.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const Index t = at[i][k], g = t / 3, e = t - 3 * g;
      out[i].corner[k] = g;
      out[i].apex[k] = L[g].tri[kPrev[e]];
      const Index u = L[g].twin[kNext[e]];
      if (u >= kFlipped) return false;
      __builtin_prefetch(&L[u / 3]);
      at[i][k] = u;
    }
  for (std::size_t i = 0; i < centres.size(); ++i) {
    Surroundings& s = out[i];
    for (int k = 0; k < 3; ++k) {
      const Index u = at[i][k], x = u / 3;
      const Index w = L[x].twin[kNext[u - 3 * x]];
      if (w >= kFlipped) return false;
      const Index across = w / 3;
      __builtin_prefetch(&L[across]);  // settle() reads its role: one miss per face, overlapped
      s.across[k] = across;
      s.slot[k] = kNext[w - 3 * across];
      s.left_at[k] = 0;
      s.flipped[k] = false;
    }
    s.turned = false;
  }
  return true;
}

class Crawler {
 public:
  // `vstate` is scratch space of #V entries: facts.kind, all kUnclassified. Fine face f and vertex v are face
  // face_at[f] and vertex vertex_at[v] of the input (empty: f and v); the crawls take their seeds in the
  // input's face order and failures name input vertices, so that the order of `fine` does not matter.
  Crawler(LevelView fine, const VertexFacts& facts, std::vector<std::uint8_t>& vstate,
          std::span<const Index> face_at, std::span<const Index> vertex_at)
      : fine_(fine), facts_(facts), vstate_(vstate), face_at_(face_at), vertex_at_(vertex_at) {}

  // One level down on every component; false (with `reason`) if a component has none. `components` counts them.
  bool run(CoarseStep& out, std::string& reason, Index& components) {
    const Index nf = static_cast<Index>(fine_.size());
    if (nf == 0 || nf % 4 != 0) {
      reason = nf == 0 ? "no faces" : fmt::format("{} face{} is not a multiple of 4", nf, nf == 1 ? "" : "s");
      return false;
    }
    // Coarse faces are written at their ids and centres queued at theirs (less than a quarter of the faces
    // each, or the level is not subdivided), then cut to size: no push_back's checks in the crawl's innermost
    // steps.
    out.faces.resize(nf / 4);
    out.children.resize(nf / 4);
    out.odd.resize(nf / 4);
    queue_.resize(nf / 4);
    end_ = 0;
    components = 0;
    std::vector<Index> fine_face;  // face_at's inverse, made when a second seed is needed
    for (Index i = 0; i < nf && 4 * end_ < nf; ++i) {
      Index f = i;
      if (!face_at_.empty() && i == 0) {
        f = static_cast<Index>(std::find(face_at_.begin(), face_at_.end(), Index{0}) - face_at_.begin());
      } else if (!face_at_.empty()) {
        if (fine_face.empty()) {
          fine_face.resize(nf);
          for (Index g = 0; g < nf; ++g) fine_face[face_at_[g]] = g;
        }
        f = fine_face[i];
      }
      if (fine_[f].role != kUnvisited) continue;  // a successful crawl covers its whole component
      bool found = crawl(f, out);
      for (int k = 0; k < 3 && !found; ++k)
        if (fine_[f].twin[k] != kNoTwin) found = crawl((fine_[f].twin[k] & ~kFlipped) / 3, out);
      if (!found) {
        out.truncate(end_);
        reason = explain_failure(f);
        return false;
      }
      turned_ |= crawl_turned_;
      ++components;
    }
    out.truncate(end_);
    out.edges = static_cast<Index>((std::size_t{3} * end_ + boundary_halves_) / 2);
    return true;
  }

  // Whether some successful crawl of run() crossed between two faces that disagree on orientation.
  bool turned() const { return turned_; }

 private:
  // One component from `seed`: the centre face at place q of the queue makes coarse face first_ + q.
  bool crawl(Index seed, CoarseStep& out) {
    first_ = end_;
    crawl_turned_ = false;
    crawl_boundary_halves_ = 0;
    pending_ = confirmed_ = 0;
    queued_ = 0;
    touched_vertices_.clear();
    fine_[seed].role = first_;
    queue_[queued_++] = seed;
    std::array<Surroundings, kBatch> batch;
    for (Index qi = 0; qi < queued_;) {
      const Index n = std::min(static_cast<Index>(kBatch), queued_ - qi);
      if (!survey_oriented(fine_, {queue_.data() + qi, n}, batch.data()))
        survey(fine_, {queue_.data() + qi, n}, batch.data());
      for (Index i = 0; i < n; ++i)
        if (!settle(queue_[qi + i], batch[i], out)) return undo(out, qi + i);
      qi += n;
    }
    end_ = first_ + queued_;
    if (confirmed_ != pending_) return undo(out, queued_);
    boundary_halves_ += crawl_boundary_halves_;
    return true;
  }

  bool classify(Index v, std::uint8_t c) {
    std::uint8_t& state = vstate_[v];
    const std::uint8_t have = state & kClass;
    if (have == c) return true;
    if (have != kUnclassified) return false;  // both even and odd
    state |= c;
    touched_vertices_.push_back(v);
    return true;
  }

  // Takes centre face c as the centre of coarse face fine_[c].role, its neighbours as its corners, and the faces
  // across its vertices as centres too.
  bool settle(Index c, const Surroundings& s, CoarseStep& out) {
    const Index id = fine_[c].role;
    assert(id >= first_ && id < first_ + queued_);
    crawl_turned_ |= s.turned;
    const Triangle& t = fine_[c].tri;
    claimed_ = 0;
    for (int k = 0; k < 3; ++k)
      if (!(vstate_[t[k]] & VertexFacts::kRegular)) return false;
    for (int k = 0; k < 3; ++k) {
      const Index g = s.corner[k];
      if (g == kInvalidIndex || fine_[g].role != kUnvisited) return false;  // a centre face has three corner faces
      fine_[g].role = kCorner;
      claimed_corners_[claimed_++] = g;
    }
    const Index A = s.apex[2], B = s.apex[0], C = s.apex[1];
    if (A == B || B == C || C == A) return false;
    for (int k = 0; k < 3; ++k)
      if (!classify(t[k], kOdd)) return false;
    if (!classify(A, kEven) || !classify(B, kEven) || !classify(C, kEven)) return false;
    std::array<Index, 3> twins, across;  // across: the coarse face of each twin
    for (int k = 0; k < 3; ++k) {
      // On the boundary: three faces (corner, centre, corner), and the walk leaves after the corner.
      if (vstate_[t[k]] & VertexFacts::kBoundary) {
        if (s.left_at[k] != 2) return false;
        twins[k] = across[k] = kNoTwin;
        ++crawl_boundary_halves_;
        continue;
      }
      if (s.left_at[k] != 0) return false;
      Index& role = fine_[s.across[k]].role;
      if (role == kCorner) return false;
      if (role == kUnvisited) {
        if (first_ + queued_ == queue_.size()) return false;  // more coarse faces than a quarter of the faces
        role = first_ + queued_;
        queue_[queued_++] = s.across[k];
      }
      twins[k] = (3 * role + s.slot[k]) | (s.flipped[k] ? kFlipped : 0);
      across[k] = role;
    }
    // Coarse half-edge k runs from corner k to k + 1 and holds odd vertex t[k]: its twin is the coarse half-edge
    // of the same odd vertex in the other coarse face.
    out.faces[id] = {{A, B, C}, twins, kUnvisited};
    out.children[id] = {s.corner[2], s.corner[0], s.corner[1], c};
    out.odd[id] = t;
    return twins_agree(out, id, across, s.slot);
  }

  // The coarse faces of a crawl must pair up on their edges: the twin of a half-edge's twin is itself, on the
  // same two vertices. Each pair is checked when the later of its two faces is settled (the other's is
  // written then); a half-edge whose twin is in a later face is counted as pending, and each check confirms
  // one (the twin of the half-edge checked, which is pending: two confirmed half-edges have different twins).
  // All pairs agree when the crawl ends with as many confirmed as pending.
  // `across` and `slots`: where the twins of coarse face id's half-edges are (kNoTwin: none).
  bool twins_agree(const CoarseStep& out, Index id, const std::array<Index, 3>& across,
                   const std::array<std::uint8_t, 3>& slots) {
    const Face& face = out.faces[id];
    for (int k = 0; k < 3; ++k) {
      const Index other = across[k], t = face.twin[k];
      if (other == kNoTwin) continue;
      if (other > id) {
        ++pending_;
        continue;
      }
      if (other < first_) return false;
      const Face& q = out.faces[other];
      const int slot = slots[k];
      if (q.twin[slot] != ((3 * id + static_cast<Index>(k)) | (t & kFlipped))) return false;
      const Index a = face.tri[k], b = face.tri[(k + 1) % 3], c = q.tri[slot],
                  d = q.tri[slot == 2 ? 0 : slot + 1];
      if ((t & kFlipped) ? (a != c || b != d) : (a != d || b != c)) return false;
      confirmed_ += other < id;
    }
    return true;
  }

  // Takes back what the current crawl marked: the faces of its first `settled` centres (their children), the
  // centres queued after them, and the corners that the centre that failed had claimed.
  bool undo(const CoarseStep& out, Index settled) {
    for (Index r = first_; r < first_ + settled; ++r)
      for (Index f : out.children[r]) fine_[f].role = kUnvisited;
    for (Index q = settled; q < queued_; ++q) fine_[queue_[q]].role = kUnvisited;
    if (settled < queued_)
      for (int i = 0; i < claimed_; ++i) fine_[claimed_corners_[i]].role = kUnvisited;
    for (Index v : touched_vertices_) vstate_[v] &= ~kClass;
    end_ = first_;
    return false;
  }

  std::string explain_failure(Index face) const {
    std::vector<Index> comp = {face};  // the component of `face`, by a walk over twins (only on failure)
    std::vector<bool> seen(fine_.size(), false);
    seen[face] = true;
    for (std::size_t i = 0; i < comp.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const Index t = fine_[comp[i]].twin[k];
        if (t == kNoTwin || seen[(t & ~kFlipped) / 3]) continue;
        seen[(t & ~kFlipped) / 3] = true;
        comp.push_back((t & ~kFlipped) / 3);
      }
    if (comp.size() % 4 != 0) return fmt::format("a component has {} faces, not a multiple of 4", comp.size());
    std::sort(comp.begin(), comp.end(), [&](Index a, Index b) { return input_face(a) < input_face(b); });
    for (Index f : comp)
      for (int k = 0; k < 3; ++k) {
        const Index a = fine_[f].tri[k], b = fine_[f].tri[(k + 1) % 3];
        if (input_vertex(a) < input_vertex(b) && !facts_.regular(a) && !facts_.regular(b))
          return fmt::format("vertices {} and {} are adjacent and both irregular (valences {} and {})",
                             input_vertex(a), input_vertex(b), facts_.valence(a), facts_.valence(b));
      }
    return "its faces do not group into quadrisected triangles";
  }

  Index input_face(Index f) const { return face_at_.empty() ? f : face_at_[f]; }
  Index input_vertex(Index v) const { return vertex_at_.empty() ? v : vertex_at_[v]; }

  LevelView fine_;
  const VertexFacts& facts_;
  std::vector<std::uint8_t>& vstate_;
  std::span<const Index> face_at_, vertex_at_;
  std::vector<Index> queue_;  // the current crawl's centre faces, by coarse id - first_
  std::vector<Index> touched_vertices_;
  std::array<Index, 3> claimed_corners_{};  // by the centre being settled
  int claimed_ = 0;
  Index queued_ = 0;
  Index first_ = 0;  // the first coarse face of the current crawl
  Index end_ = 0;    // the coarse faces made so far
  std::size_t boundary_halves_ = 0, crawl_boundary_halves_ = 0;  // coarse ones: of all crawls, of this one
  std::size_t pending_ = 0, confirmed_ = 0;                      // coarse twins of this crawl (twins_agree)
  bool crawl_turned_ = false, turned_ = false;
};

// detail::single_oriented_fans() over the faces of a level (twins from pairing or from a crawl).
bool single_oriented_fans(LevelView faces, const VertexFacts& facts) {
  return detail::single_oriented_fans(
      static_cast<Index>(3 * faces.size()), static_cast<Index>(facts.faces.size()), facts.faces,
      [&](Index half) { return faces[half / 3].twin[half % 3]; },
      [&](Index half) { return faces[half / 3].tri[half % 3]; },
      [&](Index half) { __builtin_prefetch(&faces[half / 3]); });
}

// The coarsening steps of `finest`, fine to coarse, and why they stopped. `components` is the number of
// components the first step found (0 if it failed). `fans_pass`, when given, tells whether the fan walks are
// known to pass on `finest`: no step crossed between faces of opposite orientation and they pass on the
// coarsest level (recover_hierarchy_ordered says why); false says nothing. `finest` is in `order` (see
// Crawler); the steps are in input face and vertex ids.
std::vector<CoarseStep> coarsen_all(LevelView finest, const detail::LocalOrder& order,
                                    const VertexFacts& facts, int max_levels, std::string& reason,
                                    Index& components, bool* fans_pass = nullptr) {
  std::vector<CoarseStep> steps;
  std::vector<std::uint8_t> vstate = facts.kind;
  reason.clear();
  components = 0;
  bool turned = false;
  LevelView level = finest;
  // The first step's children (input faces) and odd vertices go to input ids on a second thread while the
  // coarser levels are crawled: those crawls read neither (they read the first step's faces, in `order`'s
  // vertex ids).
  std::jthread first_in_input_ids;
  auto first_to_input_ids = [&order](std::span<std::array<Index, 4>> children,
                                     std::span<std::array<Index, 3>> odd) {
    for (auto& four : children)
      for (Index& f : four) f = order.face_at[f];
    for (auto& three : odd)
      for (Index& v : three) v = order.vertex_at[v];
  };
  while (max_levels < 0 || static_cast<int>(steps.size()) < max_levels) {
    CoarseStep step;
    std::string why;
    Index found = 0;
    // The coarse levels come out in crawl order, which does not depend on `order`; their vertices are in its ids.
    const std::span<const Index> face_at = steps.empty() ? order.face_at : std::span<const Index>{};
    Crawler crawler(level, facts, vstate, face_at, order.vertex_at);
    if (!crawler.run(step, why, found)) {
      reason = steps.empty() ? why : "the base mesh is not subdivided: " + why;
      break;
    }
    turned |= crawler.turned();
    if (steps.empty()) components = found;
    std::copy(facts.kind.begin(), facts.kind.end(), vstate.begin());
    steps.push_back(std::move(step));
    level = steps.back().faces;  // moving a step keeps its buffers
    if (steps.size() == 1 && !order.empty()) {
      const std::span<std::array<Index, 4>> children = steps[0].children;
      const std::span<std::array<Index, 3>> odd = steps[0].odd;
      if (children.size() < (std::size_t{1} << 14))
        first_to_input_ids(children, odd);
      else
        first_in_input_ids = std::jthread(first_to_input_ids, children, odd);
    }
  }
  if (fans_pass) *fans_pass = !steps.empty() && !turned && single_oriented_fans(steps.back().faces, facts);
  if (first_in_input_ids.joinable()) first_in_input_ids.join();
  if (!order.empty())
    for (std::size_t j = 0; j < steps.size(); ++j) {
      CoarseStep& step = steps[j];
      detail::for_two_halves(step.faces.size(), Index{1} << 14, [&](std::size_t first, std::size_t last) {
        for (std::size_t r = first; r < last; ++r)
          for (int k = 0; k < 3; ++k) {
            step.faces[r].tri[k] = order.vertex_at[step.faces[r].tri[k]];
            if (j > 0) step.odd[r][k] = order.vertex_at[step.odd[r][k]];
          }
      });
    }
  return steps;
}

// The depth of a mesh given by its faces alone, in vertex ids below nv.
int depth_of(std::span<const Triangle> tris, Index nv) {
  VertexFacts facts;
  Index edges = 0;
  Faces faces = input_faces(tris, nv, facts, edges);
  std::string reason;
  Index components = 0;
  return static_cast<int>(coarsen_all(faces, detail::LocalOrder{}, facts, -1, reason, components).size());
}

// Each component's own depth, in the order of their first faces; `whole_depth` when there is one component.
std::vector<int> component_depths(const TriangleMesh& mesh, int whole_depth) {
  const FaceComponents comps = face_components(build_topology(mesh));
  if (comps.count <= 1) return std::vector<int>(comps.count, whole_depth);
  std::vector<std::vector<Triangle>> parts(comps.count);
  for (Index f = 0; f < mesh.num_faces(); ++f) parts[comps.component_of_face[f]].push_back(mesh.triangles[f]);
  std::vector<int> depths;
  std::vector<Index> local(mesh.num_vertices(), kInvalidIndex);
  for (auto& part : parts) {
    Index used = 0;  // compact vertex ids, so that many small components cost their own size
    for (Triangle& t : part)
      for (Index& v : t) {
        if (local[v] == kInvalidIndex) local[v] = used++;
        v = local[v];
      }
    std::fill(local.begin(), local.end(), kInvalidIndex);
    depths.push_back(depth_of(part, used));
  }
  return depths;
}

// Why level j of a canonical hierarchy cannot be a coarse mesh, or empty. `odd` is the number of odd vertices
// the step to level j + 1 removed, one per coarse edge.
std::string coarse_mesh_problem(const EdgeNumbering& edges, std::size_t odd) {
  if (edges.max_faces_per_edge > 2) return "the coarser mesh would have an edge with more than two faces";
  if (edges.edges.size() != odd) return "the coarser mesh would not have one edge per removed vertex";
  return {};
}

// Fills h with the canonical levels of `steps` (fine to coarse) over `mesh`, emptying each step once it is read.
// Returns -1, or the level whose coarse mesh is not valid (with the reason in `why`); then h is incomplete, and
// only the steps finer than that level are left as they were.
int build_canonical(SubdivisionHierarchy& h, const TriangleMesh& mesh, std::vector<CoarseStep>& steps,
                    Index input_edges, std::string& why) {
  const Index nv = mesh.num_vertices();
  const Index nf = mesh.num_faces();
  const int J = static_cast<int>(steps.size());
  h.levels.assign(J + 1, {});
  h.vertex_rank.assign(nv, kInvalidIndex);
  h.vertex_order.clear();
  h.vertex_order.reserve(nv);
  // Base vertices in order of first use by the base faces; then isolated vertices at the end of level 0.
  const Index base_faces = J > 0 ? static_cast<Index>(steps[J - 1].faces.size()) : nf;
  auto base = [&](Index f) -> const Triangle& { return J > 0 ? steps[J - 1].faces[f].tri : mesh.triangles[f]; };
  for (Index f = 0; f < base_faces; ++f)
    for (Index v : base(f))
      if (h.vertex_rank[v] == kInvalidIndex) {
        h.vertex_rank[v] = static_cast<Index>(h.vertex_order.size());
        h.vertex_order.push_back(v);
      }
  auto ranked = [&](const Triangle& t) { return Triangle{h.vertex_rank[t[0]], h.vertex_rank[t[1]], h.vertex_rank[t[2]]}; };
  h.levels[0].triangles.reserve(base_faces);
  for (Index f = 0; f < base_faces; ++f) h.levels[0].triangles.push_back(ranked(base(f)));
  std::vector<Index> canon_to_step(base_faces);  // canonical face of the current level -> face of its step
  std::iota(canon_to_step.begin(), canon_to_step.end(), Index{0});

  for (int j = 0; j < J; ++j) {
    HierarchyLevel& level = h.levels[j];
    level.num_vertices = static_cast<Index>(h.vertex_order.size());
    const CoarseStep& step = steps[J - 1 - j];
    // A level made by subdivision has its edges numbered from the coarser level's, without a sort.
    EdgeNumbering numbering =
        j == 0 ? number_edges(level.triangles, level.num_vertices)
               : number_subdivided_edges(h.levels[j - 1].triangles, h.levels[j - 1].num_vertices,
                                         h.levels[j - 1].edges, h.levels[j - 1].face_edges);
    why = coarse_mesh_problem(numbering, step.edges);
    if (!why.empty()) return j;
    level.num_edges = static_cast<Index>(numbering.edges.size());
    h.vertex_order.resize(std::size_t{level.num_vertices} + level.num_edges, kInvalidIndex);
    std::vector<Index> next(std::size_t{4} * level.triangles.size());
    // Two halves of the faces on two threads. The two faces of an edge both name its odd vertex, with the same
    // number: relaxed atomic stores make the double write well-defined and cost nothing more than plain ones.
    // The step's faces come in crawl order, not in this one: each is fetched a few faces ahead.
    constexpr std::size_t kAhead = 8;
    detail::for_two_halves(level.triangles.size(), Index{1} << 15, [&](std::size_t first, std::size_t last) {
      for (std::size_t f = first; f < last; ++f) {
        if (f + kAhead < last) {
          const Index ahead = canon_to_step[f + kAhead];
          __builtin_prefetch(&step.faces[ahead]);
          __builtin_prefetch(&step.children[ahead]);
          __builtin_prefetch(&step.odd[ahead]);
        }
        const Index r = canon_to_step[f];
        const Triangle& canon = level.triangles[f];
        const Triangle& rec = step.faces[r].tri;
        // The canonical triangle is the recovered one turned, and maybe reflected: found from two corners.
        const Index a0 = h.vertex_order[canon[0]], a1 = h.vertex_order[canon[1]];
        const int s0 = rec[0] == a0 ? 0 : rec[1] == a0 ? 1 : 2;
        const bool same_turn = rec[s0 == 2 ? 0 : s0 + 1] == a1;
        for (int k = 0; k < 3; ++k) {
          const int s = same_turn ? (s0 + k) % 3 : (s0 + 3 - k) % 3;  // rec[s] is canonical corner k
          next[4 * f + k] = step.children[r][s];
          // Canonical edge k, from corner k to k + 1: the recovered edge from rec[s] on, or the one into it.
          const int slot = same_turn ? s : (s + 2) % 3;
          assert(rec[s] == h.vertex_order[canon[k]]);
          assert(rec[same_turn ? (s + 1) % 3 : slot] == h.vertex_order[canon[(k + 1) % 3]]);
          const Index odd = step.odd[r][slot];
          const Index id = level.num_vertices + numbering.face_edges[f][k];
          std::atomic_ref<Index>(h.vertex_order[id]).store(odd, std::memory_order_relaxed);
        }
        next[4 * f + 3] = step.children[r][3];
      }
    });
    // Each step is read once: its memory goes to the finer level's faces. (A failure at a finer level drops the
    // steps of this one and coarser.)
    steps[J - 1 - j] = CoarseStep{};
    h.levels[j + 1].triangles =
        subdivide_1to4(level.triangles, level.num_vertices, numbering.face_edges, level.num_edges).triangles;
    level.edges = std::move(numbering.edges);
    level.face_edges = std::move(numbering.face_edges);
    canon_to_step = std::move(next);
  }
  // The ranks of the odd vertices, from their order (the base's are set).
  const Index ranked_first = h.levels[0].num_vertices;
  detail::for_two_halves(h.vertex_order.size() - ranked_first, Index{1} << 16, [&](std::size_t first, std::size_t last) {
    for (std::size_t i = ranked_first + first; i < ranked_first + last; ++i)
      h.vertex_rank[h.vertex_order[i]] = static_cast<Index>(i);
  });
  // Vertices in no face go last, so that every input vertex has a rank.
  for (Index v = 0; v < nv; ++v)
    if (h.vertex_rank[v] == kInvalidIndex) {
      h.vertex_rank[v] = static_cast<Index>(h.vertex_order.size());
      h.vertex_order.push_back(v);
    }
  HierarchyLevel& finest = h.levels[J];
  finest.num_vertices = static_cast<Index>(h.vertex_order.size());
  // E' = 2E + 3F for one 1-to-4 step: no adjacency of the finest level is needed.
  finest.num_edges = J == 0 ? input_edges
                            : 2 * h.levels[J - 1].num_edges + 3 * static_cast<Index>(h.levels[J - 1].triangles.size());
  h.face_order = std::move(canon_to_step);
#ifndef NDEBUG
  // The canonical finest level is the input's faces (as vertex sets, in the same orientation).
  for (Index f = 0; f < nf; ++f) {
    Triangle a = finest.triangles[f], b = ranked(mesh.triangles[h.face_order[f]]);
    while (a[0] != b[0]) std::rotate(a.begin(), a.begin() + 1, a.end());
    assert(a == b || (a[1] == b[2] && a[2] == b[1]));
  }
#else
  (void)nf;
#endif
  return -1;
}

// \throw MeshError with validate()'s first problem unless `mesh` is a manifold triangle mesh as far as its
// connectivity goes (coordinates do not matter to recovery: they are judged with all positions at the origin).
void refuse_nonmanifold(const TriangleMesh& mesh) {
  const TriangleMesh connectivity{std::vector<Vec3>(mesh.num_vertices(), Vec3::Zero()), mesh.triangles};
  const ValidationReport r = validate(connectivity);
  if (!r.manifold()) throw NotManifold("", r.first_problem, r.repairable());
}

}  // namespace

SubdivisionHierarchy recover_hierarchy(const TriangleMesh& mesh, const HierarchyOptions& options) {
  return detail::recover_hierarchy_ordered(mesh, options, true);
}

SubdivisionHierarchy detail::recover_hierarchy_ordered(const TriangleMesh& mesh, const HierarchyOptions& options,
                                                       bool allow_local_order) {
  if (mesh.num_faces() > kMaxFaces)
    throw MeshError(fmt::format("{} faces are more than hierarchy recovery handles ({})", mesh.num_faces(), kMaxFaces));
  // The manifold test runs on the twins that recovery builds anyway; validate() only for a mesh it cannot clear.
  const Index nv = mesh.num_vertices();
  bool clear = detail::proper_faces(mesh.triangles, nv);
  // A shuffled file is crawled in a local order (the same result, fewer cache misses); the seeds of the crawl
  // follow the input's order, so the result is the same.
  detail::LocalOrder order =
      clear && allow_local_order ? detail::local_order(mesh.triangles, mesh.positions) : detail::LocalOrder{};
  const std::span<const Triangle> paired = order.empty() ? std::span<const Triangle>(mesh.triangles) : order.faces;
  VertexFacts facts;
  Faces faces;
  Index input_edges = 0;
  if (clear) faces = input_faces(paired, nv, facts, input_edges);
  clear = clear && faces.size() == mesh.num_faces();
  SubdivisionHierarchy h;
  Index components = 0;
  std::vector<CoarseStep> steps;
  bool crawled = false;
  if (clear && options.check_manifold) {
    // The fan walks need not run on the input when they pass on the coarsest level that the crawl reached and
    // no crawl crossed between faces of opposite orientation. Why: take a step from M^(j+1) to M^j. Each face
    // of M^(j+1) is a centre or a corner, each vertex odd or even. An inner odd vertex has 6 faces (it is
    // regular), and the walks of its two centres (two: one would fail twins_agree unless a crossing turned)
    // through the corners each claimed close a cycle of 6 distinct faces; a boundary one has 3 faces in a
    // row. The faces at an even vertex A are its corners, one per face of M^j at A (the same count), and two
    // are neighbours across (A, odd m) exactly when their coarse faces are twins across m's edge: A's fan in
    // M^(j+1) is its fan in M^j. So one fan of all faces, without a turn, at every vertex of M^j gives the
    // same at every vertex of M^(j+1), and down to the input. There, neighbours have different third
    // vertices: a centre's is odd and its corner's even, and two corners with the same one would put four
    // faces on an edge, which the pairing refused. Otherwise (no level, or a turn) the walks run on the
    // input; the crawl's result is used only when they pass, or when validate() finds the orientation to be
    // the mesh's only fault (the same faces, the same crawl).
    bool fans_pass = false;
    steps = coarsen_all(faces, order, facts, options.max_levels, h.stop_reason, components, &fans_pass);
    crawled = true;
    clear = fans_pass || single_oriented_fans(faces, facts);
  }
  if (!clear) {
    refuse_nonmanifold(mesh);  // returns for a mesh whose only fault is orientation
    if (faces.size() != mesh.num_faces()) faces = input_faces(paired, nv, facts, input_edges);
  }
  if (!crawled) steps = coarsen_all(faces, order, facts, options.max_levels, h.stop_reason, components);
  // Done with the crawl's inputs: their memory (about 40 bytes a face) serves the canonical levels, which would
  // otherwise take fresh pages.
  faces = Faces();
  facts = VertexFacts{};
  order = detail::LocalOrder{};
  // Checked from the base up: a coarse mesh that is not valid ends the hierarchy just above it.
  for (std::string why; true;) {
    const int bad = build_canonical(h, mesh, steps, input_edges, why);
    if (bad < 0) break;
    steps.resize(steps.size() - 1 - bad);
    h.stop_reason = steps.empty() ? why : "the base mesh is not subdivided: " + why;
  }
  // Each component's own depth, when there are several (the whole mesh gets the smallest). The crawl counted the
  // components unless its first step failed.
  h.component_levels = components == 1 ? std::vector<int>{h.depth()} : component_depths(mesh, h.depth());
  return h;
}

std::vector<Vec3> level_ordered_positions(const SubdivisionHierarchy& h, const TriangleMesh& mesh) {
  std::vector<Vec3> p(h.vertex_order.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = mesh.positions[h.vertex_order[i]];
  return p;
}

MeshTopology level_topology(const SubdivisionHierarchy& h, int j, bool vertex_rings) {
  if (j < 0 || j > h.depth())
    throw InvalidArgument(fmt::format("level {} does not exist (the mesh has levels 0 to {})", j, h.depth()));
  const HierarchyLevel& L = h.levels[j];
  if (L.face_edges.size() != L.triangles.size() || L.edges.size() != L.num_edges)
    return build_topology(L.triangles, L.num_vertices);
  return build_topology(L.triangles, L.num_vertices, L.edges, L.face_edges, vertex_rings);
}

TriangleMesh level_mesh(const SubdivisionHierarchy& h, const TriangleMesh& mesh, int j) {
  if (j < 0 || j > h.depth())
    throw InvalidArgument(fmt::format("level {} does not exist (the mesh has levels 0 to {})", j, h.depth()));
  TriangleMesh m;
  m.triangles = h.levels[j].triangles;
  m.positions.resize(h.levels[j].num_vertices);
  for (Index i = 0; i < m.num_vertices(); ++i) m.positions[i] = mesh.positions[h.vertex_order[i]];
  return m;
}

}  // namespace rugosa
