// repair(): tiny broken meshes with exact counts of what each step changes, and a manifold result every time.

#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/repair.hpp>
#include <rugosa/validation.hpp>

#include <gtest/gtest.h>

using namespace rugosa;

namespace {

void expect_manifold(const TriangleMesh& m) {
  const ValidationReport r = validate(m);
  EXPECT_TRUE(r.manifold()) << r.first_problem;
  EXPECT_EQ(r.inconsistent_orientation_edges, 0u);
  EXPECT_EQ(r.isolated_vertices, 0u);
}

TEST(Repair, AManifoldMeshIsLeftAsItIs) {
  const Example ex = make_example(ExampleShape::Torus, {.levels = 2});
  const RepairResult r = repair(ex.mesh);
  EXPECT_FALSE(r.report.changed());
  EXPECT_EQ(r.mesh.positions, ex.mesh.positions);
  EXPECT_EQ(r.mesh.triangles, ex.mesh.triangles);
}

TEST(Repair, TwoFansOnOneVertexAreSplit) {
  // Two triangles that share only vertex 0 (a bowtie).
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  ASSERT_FALSE(validate(m).manifold());
  const RepairResult r = repair(m);
  EXPECT_EQ(r.report.split_vertices, 1u);
  EXPECT_EQ(r.mesh.num_vertices(), 6u);
  EXPECT_EQ(r.mesh.num_faces(), 2u);
  EXPECT_EQ(r.report.removed_degenerate_faces + r.report.removed_duplicate_faces +
                r.report.reoriented_faces + r.report.stitched_edges,
            0u);
  expect_manifold(r.mesh);
  EXPECT_FALSE(repair(r.mesh).report.changed());
}

TEST(Repair, SeamsAreStitchedAndBadFacesRemoved) {
  // A square of two triangles whose diagonal's ends are stored twice (a seam), plus a face with a repeated
  // vertex, a duplicate of the first face, and a vertex no face uses.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}, {5, 5, 5}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}, {1, 1, 2}, {2, 0, 1}};
  const RepairResult r = repair(m);
  EXPECT_EQ(r.report.stitched_edges, 1u);
  EXPECT_EQ(r.report.removed_degenerate_faces, 1u);
  EXPECT_EQ(r.report.removed_duplicate_faces, 1u);
  EXPECT_EQ(r.report.removed_isolated_vertices, 1u);
  EXPECT_EQ(r.report.split_vertices, 0u);
  EXPECT_EQ(r.mesh.num_vertices(), 4u);
  ASSERT_EQ(r.mesh.num_faces(), 2u);
  expect_manifold(r.mesh);
  EXPECT_EQ(validate(r.mesh).boundary_loops, 1u);
  // Repairing the result changes nothing.
  const RepairResult again = repair(r.mesh);
  EXPECT_FALSE(again.report.changed());
  EXPECT_EQ(again.mesh.triangles, r.mesh.triangles);
}

TEST(Repair, FacesAreOrientedLikeTheirNeighbours) {
  TriangleMesh m = test::grid(2);  // 8 faces
  std::swap(m.triangles[3][1], m.triangles[3][2]);
  std::swap(m.triangles[6][1], m.triangles[6][2]);
  ASSERT_GT(validate(m).inconsistent_orientation_edges, 0u);
  const RepairResult r = repair(m);
  EXPECT_EQ(r.report.reoriented_faces, 2u);
  EXPECT_EQ(r.mesh.num_faces(), 8u);
  EXPECT_EQ(r.mesh.num_vertices(), 9u);
  expect_manifold(r.mesh);
}

TEST(Repair, ThreeFacesOnOneEdgeBecomeManifold) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  ASSERT_EQ(validate(m).nonmanifold_edges, 1u);
  const RepairResult r = repair(m);
  EXPECT_EQ(r.mesh.num_faces(), 3u);
  EXPECT_GT(r.report.split_vertices, 0u);
  expect_manifold(r.mesh);
}

TEST(Repair, BadIndicesAndCoordinatesCannotBeRepaired) {
  TriangleMesh m = test::square();
  m.triangles[1][2] = 9;
  EXPECT_THROW(repair(m), MeshError);
  m = test::square();
  m.positions[2].x() = std::nan("");
  EXPECT_THROW(repair(m), MeshError);
  m = test::square();
  m.triangles = {{0, 0, 1}};
  EXPECT_THROW(repair(m), MeshError);  // nothing left
}

}  // namespace
