// Nearest points on triangle meshes.
//   Ericson, "Real-Time Collision Detection", Morgan Kaufmann 2005, 5.1.5 (point to triangle) and 6 (BVHs);
//   the traversal visits the nearer child first and prunes boxes farther than the best distance so far.

#include "closest_point.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <limits>

namespace rugosa::detail {
namespace {

constexpr std::uint32_t kLeafSize = 4;

Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (!(len2 > 0)) return a;
  return a + std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) * ab;
}

// A triangle without area is its three edges.
Vec3 closest_on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  std::array<Vec3, 3> q{closest_on_segment(p, a, b), closest_on_segment(p, b, c), closest_on_segment(p, c, a)};
  auto nearer = [&](const Vec3& x, const Vec3& y) { return (x - p).squaredNorm() < (y - p).squaredNorm(); };
  return *std::min_element(q.begin(), q.end(), nearer);
}

}  // namespace

// In an edge region the denominator is the edge's squared length: zero when two corners coincide, and then the
// triangle has no area.
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return d1 - d3 > 0 ? Vec3(a + (d1 / (d1 - d3)) * ab) : closest_on_edges(p, a, b, c);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return d2 - d6 > 0 ? Vec3(a + (d2 / (d2 - d6)) * ac) : closest_on_edges(p, a, b, c);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double bc2 = (d4 - d3) + (d5 - d6);
    return bc2 > 0 ? Vec3(b + ((d4 - d3) / bc2) * (c - b)) : closest_on_edges(p, a, b, c);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) return closest_on_edges(p, a, b, c);  // no area
  return a + ab * (vb / sum) + ac * (vc / sum);
}

ClosestPointTree::ClosestPointTree(const TriangleMesh& mesh) {
  const Index nf = mesh.num_faces();
  assert(nf > 0);
  std::vector<Vec3> centroids(nf);
  std::vector<std::uint32_t> order(nf);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    centroids[f] = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
    order[f] = f;
  }
  nodes_.reserve(2 * (nf / kLeafSize + 1));
  nodes_.emplace_back();
  triangles_.reserve(nf);
  // Leaves append their triangles in order, so the tree is built depth first.
  build(order, centroids);
  for (const std::uint32_t f : order) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    triangles_.push_back({a, b, c, (b - a).cross(c - a)});
  }
  faces_ = std::move(order);
  leaf_order_.resize(nf);
  for (std::uint32_t j = 0; j < nf; ++j) leaf_order_[faces_[j]] = j;
  // Leaf boxes, then inner boxes from their children (children come after their parent).
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& n = nodes_[i];
    for (int k = 0; k < 3; ++k) n.lo[k] = std::numeric_limits<double>::infinity(), n.hi[k] = -n.lo[k];
    auto grow = [&](const double lo[3], const double hi[3]) {
      for (int k = 0; k < 3; ++k) n.lo[k] = std::min(n.lo[k], lo[k]), n.hi[k] = std::max(n.hi[k], hi[k]);
    };
    if (n.count == 0) {
      grow(nodes_[n.first].lo, nodes_[n.first].hi);
      grow(nodes_[n.first + 1].lo, nodes_[n.first + 1].hi);
      continue;
    }
    for (std::uint32_t j = n.first; j < n.first + n.count; ++j)
      for (const Vec3* v : {&triangles_[j].a, &triangles_[j].b, &triangles_[j].c}) {
        const double x[3] = {v->x(), v->y(), v->z()};
        grow(x, x);
      }
  }
}

// Splits nodes_[0], which covers all of `order`, down to leaves; `order` is permuted so that each leaf covers a
// range of it.
void ClosestPointTree::build(std::vector<std::uint32_t>& order, const std::vector<Vec3>& centroids) {
  struct Task {
    std::uint32_t node, first, last;
  };
  std::vector<Task> stack{{0, 0, static_cast<std::uint32_t>(order.size())}};
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    if (task.last - task.first <= kLeafSize) {
      nodes_[task.node].first = task.first;
      nodes_[task.node].count = task.last - task.first;
      continue;
    }
    Vec3 lo = centroids[order[task.first]], hi = lo;
    for (std::uint32_t i = task.first; i < task.last; ++i) {
      lo = lo.cwiseMin(centroids[order[i]]);
      hi = hi.cwiseMax(centroids[order[i]]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const std::uint32_t mid = task.first + (task.last - task.first) / 2;
    std::nth_element(order.begin() + task.first, order.begin() + mid, order.begin() + task.last,
                     [&](std::uint32_t x, std::uint32_t y) { return centroids[x][axis] < centroids[y][axis]; });
    const auto child = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[task.node].first = child;
    nodes_[task.node].count = 0;
    stack.push_back({child + 1, mid, task.last});
    stack.push_back({child, task.first, mid});
  }
}

ClosestPointTree::Result ClosestPointTree::closest(const Vec3& p, Index hint) const {
  return search<false>(p, Vec3::Zero(), hint);
}

ClosestPointTree::Result ClosestPointTree::closest_facing(const Vec3& p, const Vec3& facing, Index hint) const {
  return search<true>(p, facing, hint);
}

template <bool kFacing>
ClosestPointTree::Result ClosestPointTree::search(const Vec3& p, const Vec3& facing, Index hint) const {
  auto box_distance2 = [&](const Node& n) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double below = n.lo[k] - p[k], above = p[k] - n.hi[k];
      const double d = std::max({below, above, 0.0});
      d2 += d * d;
    }
    return d2;
  };
  Result best{p, kInvalidIndex, std::numeric_limits<double>::infinity()};
  if (hint < leaf_order_.size() && (!kFacing || triangles_[leaf_order_[hint]].normal.dot(facing) > 0)) {
    // an upper bound that prunes most boxes at once
    const Corners& t = triangles_[leaf_order_[hint]];
    best.point = closest_on_triangle(p, t.a, t.b, t.c);
    best.face = hint;
    best.squared_distance = (best.point - p).squaredNorm();
  }
  std::array<std::pair<std::uint32_t, double>, 96> stack;
  std::size_t top = 0;
  stack[top++] = {0, box_distance2(nodes_[0])};
  while (top > 0) {
    const auto [index, d2] = stack[--top];
    if (d2 >= best.squared_distance) continue;
    const Node& n = nodes_[index];
    if (n.count > 0) {
      for (std::uint32_t j = n.first; j < n.first + n.count; ++j) {
        const Corners& t = triangles_[j];
        if (kFacing && !(t.normal.dot(facing) > 0)) continue;
        const Vec3 q = closest_on_triangle(p, t.a, t.b, t.c);
        const double e2 = (q - p).squaredNorm();
        if (e2 < best.squared_distance) best = {q, faces_[j], e2};
      }
      continue;
    }
    const double d0 = box_distance2(nodes_[n.first]), d1 = box_distance2(nodes_[n.first + 1]);
    // The nearer child is popped first.
    if (d0 <= d1) {
      if (d1 < best.squared_distance) stack[top++] = {n.first + 1, d1};
      if (d0 < best.squared_distance) stack[top++] = {n.first, d0};
    } else {
      if (d0 < best.squared_distance) stack[top++] = {n.first, d0};
      if (d1 < best.squared_distance) stack[top++] = {n.first + 1, d1};
    }
    assert(top + 2 <= stack.size());
  }
  return best;
}

}  // namespace rugosa::detail
