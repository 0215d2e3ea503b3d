// The closest-point tree against brute force, and the point-to-triangle distance in each of its regions.

#include "closest_point.hpp"
#include "test_helpers.hpp"

#include <rugosa/examples.hpp>

#include <array>
#include <gtest/gtest.h>
#include <limits>
#include <random>

using namespace rugosa;
using detail::closest_on_triangle;

TEST(ClosestOnTriangle, EachRegion) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_EQ(closest_on_triangle(Vec3(0.5, 0.5, 3), a, b, c), Vec3(0.5, 0.5, 0));  // inside: straight down
  EXPECT_EQ(closest_on_triangle(Vec3(-1, -1, 1), a, b, c), a);                   // corner regions
  EXPECT_EQ(closest_on_triangle(Vec3(3, -1, 0), a, b, c), b);
  EXPECT_EQ(closest_on_triangle(Vec3(-1, 3, -2), a, b, c), c);
  EXPECT_EQ(closest_on_triangle(Vec3(1, -1, 0), a, b, c), Vec3(1, 0, 0));        // edge regions
  EXPECT_EQ(closest_on_triangle(Vec3(-1, 1, 5), a, b, c), Vec3(0, 1, 0));
  EXPECT_TRUE(closest_on_triangle(Vec3(2, 2, 0), a, b, c).isApprox(Vec3(1, 1, 0), 1e-15));
  // No area: three points on a line; the nearest point of the segment.
  EXPECT_TRUE(closest_on_triangle(Vec3(1, 1, 0), a, b, Vec3(1, 0, 0)).isApprox(Vec3(1, 0, 0), 1e-15));
  // No area with two corners at one place (each pair in turn): the segment, never NaN (0 / 0 in an edge region).
  const Vec3 p(1, 1, 0);
  for (const auto& [x, y, z] : {std::array<Vec3, 3>{a, a, b}, std::array<Vec3, 3>{a, b, a}, std::array<Vec3, 3>{b, a, a},
                                std::array<Vec3, 3>{a, b, b}})
    EXPECT_TRUE(closest_on_triangle(p, x, y, z).isApprox(Vec3(1, 0, 0), 1e-15)) << closest_on_triangle(p, x, y, z);
  EXPECT_EQ(closest_on_triangle(p, b, b, b), b);
}

TEST(ClosestPointTree, MatchesBruteForceWithAndWithoutHints) {
  for (const ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    const TriangleMesh mesh = make_example(shape, {.levels = 3}).mesh;
    const detail::ClosestPointTree tree(mesh);
    const auto [lo, hi] = bounding_box(mesh);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.2, 1.2);
    Index previous = kInvalidIndex;
    for (int i = 0; i < 300; ++i) {
      const Vec3 t(u(rng), u(rng), u(rng));
      const Vec3 p = lo + t.cwiseProduct(hi - lo);
      double best = std::numeric_limits<double>::infinity();
      for (const Triangle& f : mesh.triangles) {
        const Vec3 q = closest_on_triangle(p, mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]);
        best = std::min(best, (q - p).squaredNorm());
      }
      const auto r = tree.closest(p);
      ASSERT_EQ(r.squared_distance, best);
      const Triangle& f = mesh.triangles[r.face];
      EXPECT_EQ(r.point, closest_on_triangle(p, mesh.positions[f[0]], mesh.positions[f[1]], mesh.positions[f[2]]));
      EXPECT_EQ(tree.closest(p, previous).squared_distance, best);  // a far hint changes nothing but speed
      EXPECT_EQ(tree.closest(p, r.face).squared_distance, best);
      previous = r.face;
      // Among the faces facing one way only (on the sphere, about half of them).
      const Vec3 facing = Vec3(u(rng), u(rng), u(rng)) - Vec3::Constant(0.5);
      double best_facing = std::numeric_limits<double>::infinity();
      for (const Triangle& g : mesh.triangles) {
        const Vec3 &a = mesh.positions[g[0]], &b = mesh.positions[g[1]], &c = mesh.positions[g[2]];
        if (!((b - a).cross(c - a).dot(facing) > 0)) continue;
        best_facing = std::min(best_facing, (closest_on_triangle(p, a, b, c) - p).squaredNorm());
      }
      const auto rf = tree.closest_facing(p, facing, r.face);
      ASSERT_EQ(rf.squared_distance, best_facing);
      EXPECT_GE(rf.squared_distance, best);
    }
  }
}

TEST(ClosestPointTree, OneFace) {
  const detail::ClosestPointTree tree(test::triangle());
  const auto r = tree.closest(Vec3(0.2, 0.2, 1));
  EXPECT_EQ(r.face, 0u);
  EXPECT_DOUBLE_EQ(r.squared_distance, 1.0);
  EXPECT_EQ(tree.closest_facing(Vec3(0.2, 0.2, 1), Vec3(0, 0, 1)).face, 0u);
  EXPECT_EQ(tree.closest_facing(Vec3(0.2, 0.2, 1), Vec3(0, 0, -1)).face, kInvalidIndex);  // faces up only
}
