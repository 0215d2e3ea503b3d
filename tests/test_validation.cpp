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
