#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <cmath>
#include <gtest/gtest.h>

using namespace rugosa;

namespace {
std::size_t pow4(int l) { return std::size_t{1} << (2 * l); }
}  // namespace

TEST(Examples, CountsPerLevel) {
  for (int L = 0; L <= 4; ++L) {
    // Icosahedron: F = 20 4^L, V = 10 4^L + 2 (Euler, genus 0).
    const Example s = make_example(ExampleShape::Sphere, {.levels = L});
    EXPECT_EQ(s.mesh.num_faces(), 20 * pow4(L));
    EXPECT_EQ(s.mesh.num_vertices(), 10 * pow4(L) + 2);
    // Torus 8 x 4 grid: F = 64 4^L, V = 32 4^L (genus 1: V - E + F = 0).
    const Example t = make_example(ExampleShape::Torus, {.levels = L});
    EXPECT_EQ(t.mesh.num_faces(), 64 * pow4(L));
    EXPECT_EQ(t.mesh.num_vertices(), 32 * pow4(L));
    // Patch 4 x 4 grid: a (4 2^L + 1)^2 vertex grid.
    const Example p = make_example(ExampleShape::Patch, {.levels = L});
    EXPECT_EQ(p.mesh.num_faces(), 32 * pow4(L));
    const std::size_t side = 4 * (std::size_t{1} << L) + 1;
    EXPECT_EQ(p.mesh.num_vertices(), side * side);
    for (const Example* e : {&s, &t, &p}) {
      EXPECT_EQ(e->face_truth.size(), e->mesh.num_faces());
      EXPECT_EQ(e->vertex_truth.size(), e->mesh.num_vertices());
      EXPECT_TRUE(validate(e->mesh).manifold());
      EXPECT_EQ(validate(e->mesh).inconsistent_orientation_edges, 0u);
      // Level-ordered: the base vertices come first, at their positions.
      for (Index v = 0; v < e->base.num_vertices(); ++v) EXPECT_EQ(e->mesh.positions[v], e->base.positions[v]);
    }
  }
}

TEST(Examples, OutwardOrientation) {
  // Signed volume of the closed sphere is positive when faces point outward.
  const TriangleMesh m = make_example(ExampleShape::Sphere, {.levels = 3}).mesh;
  double volume = 0;
  for (const Triangle& t : m.triangles)
    volume += m.positions[t[0]].dot(m.positions[t[1]].cross(m.positions[t[2]])) / 6.0;
  EXPECT_GT(volume, 3.5);  // close to 4/3 pi = 4.19
}

TEST(Examples, DeterministicAndSeeded) {
  const Example a = make_example(ExampleShape::Torus, {.levels = 3, .seed = 5});
  const Example b = make_example(ExampleShape::Torus, {.levels = 3, .seed = 5});
  const Example c = make_example(ExampleShape::Torus, {.levels = 3, .seed = 6});
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_NE(a.mesh.positions, c.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, c.mesh.triangles);
  EXPECT_EQ(a.face_truth, c.face_truth);
}

TEST(Examples, NoiseOnlyInsideTheRoughRegion) {
  const Example e = make_example(ExampleShape::Sphere, {.levels = 4, .seed = 3, .roughness = 0.5});
  std::size_t rough = 0, displaced_rough = 0;
  for (Index v = 0; v < e.mesh.num_vertices(); ++v) {
    const double off = std::abs(e.mesh.positions[v].norm() - 1.0);
    if (e.vertex_truth[v]) {
      ++rough;
      displaced_rough += off > 1e-6;
    } else {
      EXPECT_LT(off, 1e-12) << "smooth vertex " << v << " left the sphere";
    }
  }
  EXPECT_GT(rough, e.mesh.num_vertices() / 4);
  EXPECT_GT(displaced_rough, rough * 9 / 10);  // base vertices are not displaced
  std::size_t rough_faces = 0;
  for (int t : e.face_truth) rough_faces += t;
  EXPECT_GT(rough_faces, 0u);
  EXPECT_LT(rough_faces, e.mesh.num_faces());
}

TEST(Examples, RejectsBadOptions) {
  EXPECT_THROW(make_example(ExampleShape::Sphere, {.levels = 11}), InvalidArgument);
  EXPECT_THROW(make_example(ExampleShape::Sphere, {.roughness = -1}), InvalidArgument);
  EXPECT_THROW(parse_example_shape("cube"), InvalidArgument);
}
