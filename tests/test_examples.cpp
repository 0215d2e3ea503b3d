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

// Uneven retriangulation with a known rough side: the surface does not move without noise, the dense side gets
// its short edges, the connectivity stops being semi-regular, and only the rough side's vertices move, by at most
// the amplitude, along their normals.
TEST(Roughen, SplitsWithoutMovingTheSurfaceAndRoughensOneSide) {
  const Example ex = make_example(ExampleShape::Sphere, {.levels = 2, .roughness = 0});
  const TriangleMesh& in = ex.mesh;  // 320 faces
  const MeshTopology t0 = build_topology(in);
  double mean = 0;
  for (const auto& e : t0.edges) mean += (in.positions[e[0]] - in.positions[e[1]]).norm();
  mean /= static_cast<double>(t0.num_edges());
  const Vec3 centre = surface_centroid(in);

  const RoughenedMesh flat = roughen(in, {.refine = 3, .amplitude = 0, .seed = 7});
  const ValidationReport report = validate(flat.mesh);
  EXPECT_TRUE(report.manifold());
  EXPECT_EQ(report.genus, 0);
  EXPECT_GT(flat.mesh.num_faces(), 4 * in.num_faces());
  // Midpoint splits: the area and the old vertices are unchanged, and every new vertex lies on an old edge.
  double area_in = 0, area_out = 0;
  for (Index f = 0; f < in.num_faces(); ++f) area_in += face_area(in, f);
  for (Index f = 0; f < flat.mesh.num_faces(); ++f) area_out += face_area(flat.mesh, f);
  EXPECT_NEAR(area_out, area_in, 1e-12 * area_in);
  for (Index v = 0; v < in.num_vertices(); ++v) EXPECT_EQ(flat.mesh.positions[v], in.positions[v]);
  const MeshTopology t = build_topology(flat.mesh);
  std::size_t valence6 = 0;
  for (Index v = 0; v < flat.mesh.num_vertices(); ++v) valence6 += t.valence(v) == 6;
  EXPECT_LT(valence6, flat.mesh.num_vertices() * 9 / 10);  // irregular: many vertices of another valence
  for (const auto& e : t.edges) {
    const Vec3 a = flat.mesh.positions[e[0]], b = flat.mesh.positions[e[1]];
    if (((a + b) / 2).x() > centre.x() + mean) {
      EXPECT_LE((a - b).norm(), mean / 3 * (1 + 1e-12));
    }
  }
  // The truth: faces whose centre lies above the centroid along y, vertices there.
  ASSERT_EQ(flat.face_truth.size(), flat.mesh.num_faces());
  std::size_t rough_faces = 0;
  for (Index f = 0; f < flat.mesh.num_faces(); ++f) {
    EXPECT_EQ(flat.face_truth[f], face_centroid(flat.mesh, f).y() > centre.y() ? 1 : 0);
    rough_faces += flat.face_truth[f];
  }
  EXPECT_GT(rough_faces, 0u);
  EXPECT_LT(rough_faces, flat.mesh.num_faces());

  const RoughenedMesh rough = roughen(in, {.refine = 3, .amplitude = 0.5, .seed = 7});
  ASSERT_EQ(rough.mesh.triangles, flat.mesh.triangles);  // the same splits: the noise comes after them
  EXPECT_DOUBLE_EQ(rough.amplitude, 0.5 * mean);
  EXPECT_EQ(rough.vertex_truth, flat.vertex_truth);
  const std::vector<Vec3> normals = vertex_normals(flat.mesh);
  std::size_t moved = 0;
  for (Index v = 0; v < rough.mesh.num_vertices(); ++v) {
    const Vec3 d = rough.mesh.positions[v] - flat.mesh.positions[v];
    if (!rough.vertex_truth[v]) {
      EXPECT_EQ(d.norm(), 0.0);
      continue;
    }
    EXPECT_EQ(rough.vertex_truth[v], flat.mesh.positions[v].y() > centre.y() ? 1 : 0);
    EXPECT_LE(d.norm(), rough.amplitude * (1 + 1e-12));
    EXPECT_NEAR(d.cross(normals[v]).norm(), 0.0, 1e-12);  // along the normal
    moved += d.norm() > 0.1 * rough.amplitude;
  }
  EXPECT_GT(moved, rough_faces / 4);
  // Deterministic for a seed, and another seed gives another mesh.
  EXPECT_EQ(roughen(in, {.refine = 3, .amplitude = 0.5, .seed = 7}).mesh.positions, rough.mesh.positions);
  EXPECT_NE(roughen(in, {.refine = 3, .amplitude = 0.5, .seed = 8}).mesh.positions, rough.mesh.positions);
  // No density change, no random splits: the input itself.
  EXPECT_EQ(roughen(in, {.refine = 1, .random_splits = 0, .amplitude = 0}).mesh.triangles, in.triangles);

  EXPECT_THROW(roughen(in, {.refine = 0.5}), InvalidArgument);
  EXPECT_THROW(roughen(in, {.random_splits = 2}), InvalidArgument);
  EXPECT_THROW(roughen(in, {.amplitude = -1}), InvalidArgument);
  EXPECT_THROW(roughen(in, {.rough_axis = 3}), InvalidArgument);
  EXPECT_THROW(roughen(TriangleMesh{}, {}), MeshError);
  EXPECT_THROW(roughen(in, {.refine = 64, .max_faces = 100'000}), InvalidArgument);  // no unbounded allocation
}
