#include "manifold_check.hpp"
#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/validation.hpp>

#include <cmath>
#include <gtest/gtest.h>

using namespace rugosa;

TEST(Validation, TetrahedronIsAClosedGenusZeroManifold) {
  const ValidationReport r = validate(test::tetrahedron());
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.edges, 6u);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.inconsistent_orientation_edges, 0u);
  EXPECT_TRUE(r.first_problem.empty());
}

TEST(Validation, ExampleShapesHaveTheirGenusAndBoundaries) {
  const ValidationReport torus = validate(make_example(ExampleShape::Torus, {.levels = 2}).mesh);
  EXPECT_TRUE(torus.manifold());
  EXPECT_EQ(torus.genus, 1);
  EXPECT_EQ(torus.boundary_loops, 0u);
  const ValidationReport patch = validate(make_example(ExampleShape::Patch, {.levels = 2}).mesh);
  EXPECT_TRUE(patch.manifold());
  EXPECT_EQ(patch.genus, 0);
  EXPECT_EQ(patch.boundary_loops, 1u);
}

TEST(Validation, ReportsNonManifoldEdge) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const ValidationReport r = validate(m);
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_FALSE(r.manifold());
  EXPECT_EQ(r.first_problem, "edge (0, 1) is shared by 3 faces");
  EXPECT_THROW(require_manifold(m, "m.off"), MeshError);
}

TEST(Validation, ReportsBowtieVertex) {
  // Two triangles touching at vertex 0 only.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  const ValidationReport r = validate(m);
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.components, 2u);
  EXPECT_FALSE(r.manifold());
}

TEST(Validation, ReportsDegenerateDuplicateIsolatedAndBadValues) {
  TriangleMesh m = test::square();
  m.triangles.push_back({2, 0, 1});  // duplicate of face 0 (other rotation)
  m.triangles.push_back({1, 1, 2});  // repeated index
  m.positions.push_back({9, 9, 9});  // isolated
  const ValidationReport r = validate(m);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.isolated_vertices, 1u);
  EXPECT_FALSE(r.manifold());

  TriangleMesh bad = test::triangle();
  bad.positions[1].x() = std::nan("");
  EXPECT_EQ(validate(bad).nonfinite_coordinates, 1u);
  bad = test::triangle();
  bad.triangles[0][2] = 7;
  const ValidationReport out = validate(bad);
  EXPECT_EQ(out.out_of_range_indices, 1u);
  EXPECT_EQ(out.first_problem, "face 0 has vertex index 7 but there are 3 vertices");
}

TEST(Validation, ZeroAreaAndOrientation) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  m.triangles = {{0, 1, 2}};
  EXPECT_EQ(validate(m).zero_area_faces, 1u);
  TriangleMesh flipped = test::square();
  flipped.triangles[1] = {0, 3, 2};  // traverses the diagonal the same way as face 0
  const ValidationReport r = validate(flipped);
  EXPECT_EQ(r.inconsistent_orientation_edges, 1u);
  EXPECT_TRUE(r.manifold());  // tolerated
}

namespace {
// `a` and `b` side by side; `shared` vertices of b are glued to the same-numbered vertices of a.
TriangleMesh glued(const TriangleMesh& a, const TriangleMesh& b, Index shared) {
  TriangleMesh m = a;
  const Index offset = a.num_vertices() - shared;
  for (Index v = shared; v < b.num_vertices(); ++v) m.positions.push_back(b.positions[v] + Vec3(3, 0, 0));
  for (Triangle t : b.triangles) {
    for (Index& v : t) v = v < shared ? v : v + offset;
    m.triangles.push_back(t);
  }
  return m;
}
}  // namespace

// require_manifold() first tries a test on half-edge twins alone (detail::clearly_manifold), and asks validate()
// only when that test fails. The fast test must say yes exactly for the manifold, consistently oriented meshes, on
// two threads (a large mesh) or one; require_manifold must agree with validate() on every mesh.
TEST(Validation, RequireManifoldAgreesWithValidate) {
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;  // 81,920 faces
  std::vector<std::string> names;
  std::vector<TriangleMesh> meshes;
  auto add = [&](std::string name, TriangleMesh m) {
    names.push_back(std::move(name));
    meshes.push_back(std::move(m));
  };
  add("tetrahedron", test::tetrahedron());
  add("sphere", sphere);
  add("torus", make_example(ExampleShape::Torus, {.levels = 5}).mesh);
  add("patch", make_example(ExampleShape::Patch, {.levels = 5}).mesh);
  add("two tetrahedra on one vertex", glued(test::tetrahedron(), test::tetrahedron(), 1));
  add("sphere and tetrahedron on one vertex", glued(sphere, test::tetrahedron(), 1));
  add("two squares on one corner", glued(test::square(), test::square(), 1));
  add("two tetrahedra on an edge", glued(test::tetrahedron(), test::tetrahedron(), 2));
  TriangleMesh pillow = test::triangle();
  pillow.triangles.push_back({0, 2, 1});  // the same face, turned over: every edge is manifold
  add("pillow", pillow);
  TriangleMesh doubled = sphere;
  doubled.triangles.push_back({doubled.triangles[7][0], doubled.triangles[7][2], doubled.triangles[7][1]});
  add("sphere with a face doubled", doubled);
  TriangleMesh flipped = sphere;
  std::swap(flipped.triangles[5][0], flipped.triangles[5][1]);
  add("sphere with a face flipped", flipped);  // tolerated
  TriangleMesh isolated = sphere;
  isolated.positions.push_back({5, 5, 5});
  add("sphere with an isolated vertex", isolated);  // tolerated
  TriangleMesh degenerate = sphere;
  degenerate.triangles[9][1] = degenerate.triangles[9][0];
  add("sphere with a degenerate face", degenerate);
  TriangleMesh nan = sphere;
  nan.positions[3].y() = std::nan("");
  add("sphere with a NaN", nan);
  TriangleMesh out_of_range = sphere;
  out_of_range.triangles[2][2] = sphere.num_vertices();
  add("sphere with a bad index", out_of_range);

  int rejected = 0;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const std::string& name = names[i];
    const TriangleMesh& m = meshes[i];
    const ValidationReport r = validate(m);
    EXPECT_EQ(detail::clearly_manifold(m), r.manifold() && r.inconsistent_orientation_edges == 0) << name;
    if (r.manifold()) {
      EXPECT_NO_THROW(require_manifold(m, "m.off")) << name;
      continue;
    }
    ++rejected;
    try {
      require_manifold(m, "m.off");
      ADD_FAILURE() << name << " was let through";
    } catch (const MeshError& e) {
      EXPECT_EQ(std::string(e.what()), "m.off: not a manifold triangle mesh: " + r.first_problem) << name;
    }
  }
  EXPECT_EQ(rejected, 9);
}
