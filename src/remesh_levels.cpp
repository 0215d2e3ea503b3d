// One round of semi-regular remeshing: 1-to-4 splitting with the new vertices on the input surface.
//   Guskov, Vidimce, Sweldens & Schroeder, "Normal meshes", SIGGRAPH 2000 (new vertices found along the normal
//     from a subdivision prediction, with the closest point as a fallback);
//   Zorin, Schroeder & Sweldens, "Interpolating subdivision for meshes with arbitrary topology", SIGGRAPH 1996
//     (Prediction::Zorin, the paper's normal meshes; by default the prediction is the analysis's own, Midpoint,
//     so that its coefficients are the normal offsets).
// The step-back order, the 84-degree margin, the look-ahead and the final untangling are rugosa's; why is in
// docs/design.md.

#include "parallel.hpp"
#include "remesh_internal.hpp"

#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>

namespace rugosa::detail {
namespace {

// Where a new vertex goes, from the most faithful to the safest (RemeshResult counts them).
enum class Placement : int { AlongNormal, Closest, Relaxed, Quarter, Half, Prediction, Midpoint };

}  // namespace

void refine_level(TriangleMesh& current, const Surface& surface, int level, const RemeshOptions& options,
                  const std::vector<std::uint8_t>& kept_base, RemeshResult& r) {
  const LiftingOptions prediction{.predict = options.predict};
  const SubdivisionHierarchy h = hierarchy_from_base(current.triangles, current.num_vertices(), 1);
  const LiftingTransform transform(h, prediction);
  WaveletDecomposition d;
  d.base = current.positions;
  d.coefficients = {std::vector<Vec3>(h.levels[0].edges.size(), Vec3::Zero())};
  std::vector<Vec3> x = transform.synthesize(d);
  const std::vector<Vec3> predicted = x;
  const Index nv = current.num_vertices();
  const auto& edges = h.levels[0].edges;
  const auto& fine = h.levels[1].triangles;
  const double reach = 0.5 * mean_half_edge_length(current);

  // Each new vertex along the normal of its edge (the mean of its two faces' normals in M^level), else at the
  // closest point.
  const MeshTopology topo = build_topology(current.triangles, nv);
  std::vector<Vec3> closest(edges.size()), edge_normal(edges.size());
  std::vector<Placement> placement(edges.size(), Placement::AlongNormal);
  detail::for_two_halves(edges.size(), kMinParallel, [&](std::size_t first, std::size_t last) {
    Index hint = kInvalidIndex;  // consecutive edges are mostly near each other
    for (std::size_t e = first; e < last; ++e) {
      Vec3 n = Vec3::Zero();
      for (Index f : topo.edge_faces[e])
        if (f != kInvalidIndex) n += raw_normal(current.positions, current.triangles[f]).normalized();
      const Vec3 p = predicted[nv + e];
      edge_normal[e] = n;
      // A boundary edge's new vertex onto the input's boundary (the prediction follows the boundary curve),
      // where that is near; as the closest point, so that a fold steps it back to the prediction's side.
      const std::optional<Vec3> rim =
          topo.is_boundary_edge(e) ? surface.closest_on_boundary(p) : std::nullopt;
      if (rim && (*rim - p).norm() <= reach) {
        x[nv + e] = closest[e] = *rim;
        placement[e] = Placement::Closest;
        continue;
      }
      const Surface::Hit near = surface.closest_facing(p, n, hint);
      hint = near.face;
      closest[e] = near.point;
      const auto hit = n.squaredNorm() > 0 ? surface.along(p, n.normalized(), reach) : std::nullopt;
      x[nv + e] = hit ? *hit : closest[e];
      placement[e] = hit ? Placement::AlongNormal : Placement::Closest;
    }
  });
  double mean_area2 = 0;
  for (const Triangle& t : fine) mean_area2 += raw_normal(predicted, t).squaredNorm();
  const double min_area2 = 1e-24 * mean_area2 / std::max<std::size_t>(1, fine.size());
  // A face folds when it turns more than about 84 degrees (kMinCos) from the input's normal at the point nearest
  // its centroid (the quality report counts it as flipped beyond 90), or has no area.
  // Below the finest level a face is checked at the centroids its descendants would have at their edges'
  // midpoints, where they lie in its plane (the last placement they can fall back to), up to kLookAhead levels.
  // Faces that descend from a kept base face look down to the finest level (the canonical numbering puts the
  // children of face f at 4f to 4f + 3, so face f of this level descends from base face f >> 2 (level + 1)). Why:
  // a face that passes there has children at its midpoints, in its plane, that pass there too, so a kept base face
  // that passes (an input face does) leaves no descendant folding; with one level of look-ahead a descendant can be
  // left with no placement that passes (docs/design.md).
  const int remaining = options.levels - 1 - level;
  auto depth_of = [&](Index f) {
    const bool kept = !kept_base.empty() && kept_base[f >> (2 * (level + 1))];
    return kept ? remaining : std::min(remaining, kLookAhead);
  };
  std::vector<std::size_t> first_sample(fine.size() + 1, 0);  // face f's samples: first_sample[f] to [f + 1]
  for (Index f = 0; f < fine.size(); ++f)
    first_sample[f + 1] = first_sample[f] + (std::size_t{1} << (2 * depth_of(f)));
  std::vector<Vec3> reference(first_sample.back());
  // The input face each sample was nearest to when last refreshed: the next query's hint. The repairs below
  // move vertices a little at a time and refresh the same faces again and again (on a mesh with many folds,
  // such as CGAL's cheese.off, tens of millions of queries), and a query whose hint is already the nearest
  // face only has to rule the others out. The answer does not depend on the hint.
  std::vector<Index> sample_face(first_sample.back(), kInvalidIndex);
  auto refresh = [&](Index f, Index hint = kInvalidIndex) {
    thread_local std::vector<Vec3> points;
    const Triangle& t = fine[f];
    descendant_centroids(x[t[0]], x[t[1]], x[t[2]], depth_of(f), points);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::size_t i = first_sample[f] + k;
      const Surface::Hit hit =
          surface.closest(points[k], sample_face[i] != kInvalidIndex ? sample_face[i] : hint);
      reference[i] = surface.normal_at(hit);
      sample_face[i] = hint = hit.face;
    }
    return hint;
  };
  auto face_folds = [&](Index f) {
    for (std::size_t k = first_sample[f]; k < first_sample[f + 1]; ++k)
      if (folds(x, fine[f], reference[k], min_area2, kMinCos)) return true;
    return false;
  };
  detail::for_two_halves(fine.size(), kMinParallel, [&](std::size_t first, std::size_t last) {
    Index hint = kInvalidIndex;  // siblings are neighbours
    for (std::size_t f = first; f < last; ++f) hint = refresh(static_cast<Index>(f), hint);
  });
  std::vector<Index> work;
  for (Index f = 0; f < fine.size(); ++f)
    if (face_folds(f)) work.push_back(f);
  // The new vertices of a folding face step back, one placement per round, until no face folds: to the closest
  // point, to the surface point nearest their neighbours' centroid (boundary vertices skip this), a quarter and
  // half the way from there to the prediction, the prediction, and their edge's midpoint. A face whose new
  // vertices are all at midpoints lies in its parent's plane, so it folds only where its parent does. Each
  // vertex steps back at most six times.
  const MeshTopology fine_topo = build_topology(fine, static_cast<Index>(x.size()));
  auto on_boundary = [&](Index v) {
    const auto star = fine_topo.edges_of(v);
    return std::any_of(star.begin(), star.end(), [&](Index e) { return fine_topo.is_boundary_edge(e); });
  };
  auto neighbour_centroid = [&](Index v) {
    Vec3 c = Vec3::Zero();
    const auto star = fine_topo.edges_of(v);
    for (Index e : star) c += x[fine_topo.other_vertex(e, v)];
    return Vec3(c / static_cast<double>(star.size()));
  };
  std::vector<Index> around;  // the faces around a vertex, filled by faces_around()
  auto faces_around = [&](Index v) {
    around.clear();
    for (Index s : fine_topo.edges_of(v))
      for (Index g : fine_topo.edge_faces[s])
        if (g != kInvalidIndex && std::find(around.begin(), around.end(), g) == around.end()) around.push_back(g);
  };
  // The faces around any of `vertices`, sorted, into `out`.
  auto faces_around_all = [&](const auto& vertices, std::vector<Index>& out) {
    out.clear();
    for (Index v : vertices) {
      faces_around(v);
      out.insert(out.end(), around.begin(), around.end());
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  };
  std::vector<int> moved_in(edges.size(), -1);
  std::vector<Index> moved;
  for (int round = 0; !work.empty(); ++round) {
    moved.clear();
    for (Index f : work) {
      if (!face_folds(f)) continue;
      for (Index v : fine[f]) {
        const Index e = v - nv;
        if (v < nv || placement[e] == Placement::Midpoint || moved_in[e] == round) continue;
        moved_in[e] = round;
        placement[e] = static_cast<Placement>(static_cast<int>(placement[e]) + 1);
        if (placement[e] == Placement::Relaxed && on_boundary(v)) placement[e] = Placement::Quarter;
        switch (placement[e]) {
          case Placement::Closest: x[v] = closest[e]; break;
          case Placement::Relaxed:
            x[v] = closest[e] = surface.closest_facing(neighbour_centroid(v), edge_normal[e]).point;
            break;
          case Placement::Quarter: x[v] = 0.75 * closest[e] + 0.25 * predicted[v]; break;
          case Placement::Half: x[v] = 0.5 * closest[e] + 0.5 * predicted[v]; break;
          case Placement::Prediction: {
            // Over a coarse base the prediction can overshoot the surface by more than the midpoint lies
            // off it (CGAL's joint.off: 8% of the diagonal); then straight to the midpoint, the last step.
            const Vec3 midpoint = (x[edges[e][0]] + x[edges[e][1]]) / 2.0;
            const Vec3& p = predicted[v];
            const bool nearer = (surface.closest(p).point - p).squaredNorm() <=
                                (surface.closest(midpoint).point - midpoint).squaredNorm();
            if (!nearer) placement[e] = Placement::Midpoint;
            x[v] = nearer ? p : midpoint;
            break;
          }
          default: x[v] = (x[edges[e][0]] + x[edges[e][1]]) / 2.0; break;
        }
        moved.push_back(v);
      }
    }
    faces_around_all(moved, work);
    for (Index g : work) refresh(g);
  }
  // Neighbours settle after a vertex stepped back, so a surface point that folded then may not any more: each
  // vertex left off the surface takes its last surface point again where none of its faces folds there.
  for (int pass = 0; pass < 2; ++pass) {
    for (Index e = 0; e < edges.size(); ++e) {
      if (placement[e] < Placement::Quarter) continue;
      const Index v = nv + e;
      const Vec3 before = x[v];
      x[v] = closest[e];
      faces_around(v);
      for (Index g : around) refresh(g);
      if (std::none_of(around.begin(), around.end(), [&](Index g) { return face_folds(g); })) {
        placement[e] = on_boundary(v) ? Placement::Closest : Placement::Relaxed;
        continue;
      }
      x[v] = before;
      for (Index g : around) refresh(g);
    }
  }
  // At the finest level nothing descends from a face any more, and any vertex may move (the hierarchy is in the
  // connectivity): a vertex of a face that still folds goes to the surface point nearest its neighbours'
  // centroid, or to that centroid, where fewer of its faces fold there. Boundary vertices stay.
  if (level + 1 == options.levels) {
    // The folding faces among `faces`, where a descendant of a kept base face weighs more than all others: none of
    // them folds after the step-back, and a move below must not trade one of them for others.
    auto folding_weight = [&](const std::vector<Index>& faces) {
      std::size_t weight = 0;
      for (Index g : faces)
        if (face_folds(g)) weight += !kept_base.empty() && kept_base[g >> (2 * (level + 1))] ? faces.size() + 1 : 1;
      return weight;
    };
    for (int pass = 0; pass < 8; ++pass) {
      std::vector<Index> stuck;
      for (Index f = 0; f < fine.size(); ++f)
        if (face_folds(f)) stuck.insert(stuck.end(), fine[f].begin(), fine[f].end());
      std::sort(stuck.begin(), stuck.end());
      stuck.erase(std::unique(stuck.begin(), stuck.end()), stuck.end());
      bool changed = false;
      for (Index v : stuck) {
        if (on_boundary(v)) continue;
        faces_around(v);
        auto folding = [&] {
          return folding_weight(around);
        };
        const auto before_count = folding();
        if (before_count == 0) continue;
        const Vec3 before = x[v];
        const Vec3 c = neighbour_centroid(v);
        Vec3 facing = Vec3::Zero(), own = Vec3::Zero();  // the input's normals where v's faces are; their own
        for (Index g : around) {
          facing += reference[first_sample[g]];  // the finest level: one sample per face
          own += raw_normal(x, fine[g]);
        }
        bool better = false;
        // On the surface first; last, on the side of a thin part that v's faces face (their nearest input point
        // may be on its far side, whose normal opposes theirs).
        for (const Vec3& candidate : {surface.closest_facing(c, facing).point, c, surface.closest_facing(before, own).point,
                                      surface.closest_facing(c, own).point}) {
          x[v] = candidate;
          for (Index g : around) refresh(g);
          if ((better = folding() < before_count)) break;
        }
        if (better) {
          changed = true;
          continue;
        }
        x[v] = before;
        for (Index g : around) refresh(g);
      }
      if (!changed) break;
    }
    // A face that still folds may lie across a part thinner than itself, where no single vertex unfolds it: its
    // vertices move together to the input's side that their faces face, from where they are, else from their
    // neighbours' centroids, where fewer faces fold. (Moving the vertices of all folding faces around it
    // together, or repeating this, was measured no better.)
    std::vector<Index> region;
    std::array<Vec3, 3> before;
    for (Index f = 0; f < fine.size(); ++f) {
      if (!face_folds(f)) continue;
      const Triangle t = fine[f];
      faces_around_all(t, region);
      auto folding = [&] { return folding_weight(region); };
      const auto before_count = folding();
      for (int k = 0; k < 3; ++k) before[k] = x[t[k]];
      bool better = false;
      for (int from_centroid = 0; from_centroid < 2 && !better; ++from_centroid) {
        std::array<Vec3, 3> target = before;
        for (int k = 0; k < 3; ++k) {
          if (on_boundary(t[k])) continue;
          faces_around(t[k]);
          Vec3 own = Vec3::Zero();
          for (Index g : around) own += raw_normal(x, fine[g]);
          target[k] = surface.closest_facing(from_centroid ? neighbour_centroid(t[k]) : before[k], own).point;
        }
        for (int k = 0; k < 3; ++k) x[t[k]] = target[k];
        for (Index g : region) refresh(g);
        if ((better = folding() < before_count)) break;
        for (int k = 0; k < 3; ++k) x[t[k]] = before[k];
        for (Index g : region) refresh(g);
      }
    }
    // Last, for strips that still fold over a thin part: each such face, with four rings of vertices around
    // it (boundary vertices stay), is smoothed off the surface, every vertex to its neighbours' centroid at
    // once, up to 30 times; the iteration where the fewest of the faces around them fold is kept (none if no
    // iteration folds fewer). Measured in docs/benchmarks.md. Each try refreshes the faces around the patch
    // 30 times, and most tries change nothing (on CGAL's cheese.off, 95% of 11,000 tries, 150 s): the tries
    // stop once they have refreshed 16 times as many faces as the level has, or 2^23 on a smaller level
    // (about 1,500 tries of 200 faces; the demo meshes need at most 2.4 million, bones.off), so that such a
    // level takes tens of seconds, not minutes (cheese.off's finest: 23 s). Counted in faces, not time, so
    // that the result does not depend on the machine.
    constexpr int kSmoothRings = 4, kSmoothIterations = 30;
    const std::size_t smooth_budget = std::max<std::size_t>(16 * fine.size(), std::size_t{1} << 23);
    std::size_t refreshed = 0;
    std::vector<Index> patch;
    std::vector<Vec3> best, next;
    for (Index f = 0; f < fine.size() && refreshed < smooth_budget; ++f) {
      if (!face_folds(f)) continue;
      const Triangle t = fine[f];
      patch.assign(t.begin(), t.end());
      for (int ring = 0; ring < kSmoothRings; ++ring) {
        faces_around_all(patch, region);
        for (Index g : region) patch.insert(patch.end(), fine[g].begin(), fine[g].end());
        std::sort(patch.begin(), patch.end());
        patch.erase(std::unique(patch.begin(), patch.end()), patch.end());
      }
      patch.erase(std::remove_if(patch.begin(), patch.end(), on_boundary), patch.end());
      faces_around_all(patch, region);
      auto folding = [&] {
        return folding_weight(region);
      };
      auto best_count = folding();
      best.clear();
      for (Index v : patch) best.push_back(x[v]);
      for (int it = 0; it < kSmoothIterations && best_count > 0; ++it) {
        next.clear();
        for (Index v : patch) next.push_back(neighbour_centroid(v));
        for (std::size_t i = 0; i < patch.size(); ++i) x[patch[i]] = next[i];
        for (Index g : region) refresh(g);
        refreshed += region.size();
        if (const auto c = folding(); c < best_count) {
          best_count = c;
          best = next;
        }
      }
      for (std::size_t i = 0; i < patch.size(); ++i) x[patch[i]] = best[i];
      for (Index g : region) refresh(g);
    }
  }
  for (const Placement p : placement) {
    switch (p) {
      case Placement::AlongNormal: ++r.along_normal; break;
      case Placement::Closest: ++r.closest_point; break;
      case Placement::Relaxed: ++r.relaxed; break;
      case Placement::Quarter:
      case Placement::Half:
      case Placement::Prediction: ++r.kept_prediction; break;
      case Placement::Midpoint: ++r.midpoint; break;
    }
  }
  current.positions = std::move(x);
  current.triangles = fine;
}

}  // namespace rugosa::detail
