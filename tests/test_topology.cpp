#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>

#include <gtest/gtest.h>

using namespace rugosa;

TEST(Topology, TetrahedronCounts) {
  const TriangleMesh m = test::tetrahedron();
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.num_edges(), 6u);  // every pair of the 4 vertices
  for (Index e = 0; e < t.num_edges(); ++e) {
    EXPECT_EQ(t.edge_face_count[e], 2u);
    EXPECT_LT(t.edges[e][0], t.edges[e][1]);
  }
  for (Index v = 0; v < 4; ++v) {
    EXPECT_EQ(t.valence(v), 3u);
    EXPECT_EQ(t.faces_of(v).size(), 3u);
  }
  EXPECT_TRUE(boundary_loops(m, t).empty());
  EXPECT_EQ(face_components(m, t).count, 1u);
}

TEST(Topology, FaceEdgesMatchTriangles) {
  const TriangleMesh m = make_example(ExampleShape::Torus, {.levels = 1}).mesh;
  const MeshTopology t = build_topology(m);
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto& e = t.edges[t.face_edges[f][k]];
      const Index a = m.triangles[f][k], b = m.triangles[f][(k + 1) % 3];
      EXPECT_EQ(e[0], std::min(a, b));
      EXPECT_EQ(e[1], std::max(a, b));
      const Index g = t.neighbor_face(f, k);
      ASSERT_NE(g, kInvalidIndex);  // closed
      EXPECT_NE(g, f);
    }
}

TEST(Topology, TriangleHasOneBoundaryLoopInFaceOrder) {
  const TriangleMesh m = test::triangle();
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.num_edges(), 3u);
  const auto loops = boundary_loops(m, t);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0], (std::vector<Index>{0, 1, 2}));
  EXPECT_EQ(t.neighbor_face(0, 0), kInvalidIndex);
}

TEST(Topology, TwoSeparateTrianglesAreTwoComponents) {
  TriangleMesh m = test::triangle();
  m.positions.push_back({5, 0, 0});
  m.positions.push_back({6, 0, 0});
  m.positions.push_back({5, 1, 0});
  m.triangles.push_back({3, 4, 5});
  const MeshTopology t = build_topology(m);
  const FaceComponents c = face_components(m, t);
  EXPECT_EQ(c.count, 2u);
  EXPECT_EQ(c.component_of_face, (std::vector<Index>{0, 1}));
  EXPECT_EQ(boundary_loops(m, t).size(), 2u);
}

TEST(Topology, NonManifoldEdgeKeepsAllFaces) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};  // edge (0, 1) has three faces
  const MeshTopology t = build_topology(m);
  Index shared = kInvalidIndex;
  for (Index e = 0; e < t.num_edges(); ++e)
    if (t.edges[e] == std::array<Index, 2>{0, 1}) shared = e;
  ASSERT_NE(shared, kInvalidIndex);
  EXPECT_EQ(t.edge_face_count[shared], 3u);
  ASSERT_EQ(t.extra_edge_faces.size(), 1u);
  EXPECT_EQ(face_components(m, t).count, 1u);
}

TEST(Subdivision, OneToFourCountsAndEuler) {
  // One 1-to-4 step: F' = 4F, V' = V + E, E' = 2E + 3F.
  TriangleMesh m = test::tetrahedron();
  for (int level = 0; level < 4; ++level) {
    const MeshTopology t = build_topology(m);
    const TriangleMesh fine = subdivide_midpoint(m);
    const MeshTopology tf = build_topology(fine);
    EXPECT_EQ(fine.num_faces(), 4 * m.num_faces());
    EXPECT_EQ(fine.num_vertices(), m.num_vertices() + t.num_edges());
    EXPECT_EQ(tf.num_edges(), 2 * t.num_edges() + 3 * m.num_faces());
    // Odd vertices are regular (valence 6 on a closed mesh).
    for (Index v = m.num_vertices(); v < fine.num_vertices(); ++v) EXPECT_EQ(tf.valence(v), 6u);
    m = fine;
  }
}

TEST(Topology, NumberEdgesIsBuildTopologysNumbering) {
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    const TriangleMesh m = shuffled(make_example(shape, {.levels = 3}).mesh, 7);
    const MeshTopology t = build_topology(m);
    const EdgeNumbering n = number_edges(m.triangles, m.num_vertices());
    EXPECT_EQ(n.edges, t.edges);
    EXPECT_EQ(n.face_edges, t.face_edges);
    EXPECT_EQ(n.max_faces_per_edge, 2u);
    // Subdividing from the numbering alone gives the same fine mesh.
    EXPECT_EQ(subdivide_1to4(m.triangles, m.num_vertices(), n.face_edges, t.num_edges()).triangles,
              subdivide_1to4(m, t).triangles);
  }
  // Three faces on one edge.
  const std::vector<Triangle> fan = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const EdgeNumbering n = number_edges(fan, 5);
  EXPECT_EQ(n.max_faces_per_edge, 3u);
  EXPECT_EQ(n.edges.size(), 7u);
  EXPECT_EQ(n.edges[0], (std::array<Index, 2>{0, 1}));
}

// number_subdivided_edges against number_edges on the subdivided triangles, field by field.
void expect_subdivided_numbering(std::span<const Triangle> tris, Index nv) {
  const EdgeNumbering coarse = number_edges(tris, nv);
  const auto fine = subdivide_1to4(tris, nv, coarse.face_edges, static_cast<Index>(coarse.edges.size()));
  const EdgeNumbering want = number_edges(fine.triangles, nv + fine.num_odd);
  const EdgeNumbering got = number_subdivided_edges(tris, nv, coarse.edges, coarse.face_edges);
  EXPECT_EQ(got.edges, want.edges);
  EXPECT_EQ(got.face_edges, want.face_edges);
  EXPECT_EQ(got.max_faces_per_edge, want.max_faces_per_edge);
}

TEST(Subdivision, NumberingOfTheFineEdgesIsNumberEdges) {
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch})
    for (int levels : {0, 2}) {
      const TriangleMesh m = shuffled(make_example(shape, {.levels = levels}).mesh, 3);
      expect_subdivided_numbering(m.triangles, m.num_vertices());
    }
  expect_subdivided_numbering(test::triangle().triangles, 3);
  expect_subdivided_numbering(test::square().triangles, 4);
  expect_subdivided_numbering(test::tetrahedron().triangles, 4);
  expect_subdivided_numbering({}, 2);
  // Two faces on the same three vertices (their fine mesh has inner edges with four faces), three faces on one
  // edge, and an unused vertex: the fallback to number_edges.
  const std::vector<Triangle> pillow = {{0, 1, 2}, {0, 2, 1}};
  expect_subdivided_numbering(pillow, 3);
  const std::vector<Triangle> fan = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  expect_subdivided_numbering(fan, 6);
  EXPECT_EQ(number_subdivided_edges(fan, 6, number_edges(fan, 6).edges, number_edges(fan, 6).face_edges)
                .max_faces_per_edge,
            3u);
}

TEST(Topology, FromAKnownNumberingIsBuildTopology) {
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    const TriangleMesh m = shuffled(make_example(shape, {.levels = 2}).mesh, 5);
    const EdgeNumbering n = number_edges(m.triangles, m.num_vertices());
    test::expect_same_topology(build_topology(m.triangles, m.num_vertices(), n.edges, n.face_edges), build_topology(m));
  }
  // Four faces on one edge, listed out of edge order (the extra faces come in edge order all the same), and an
  // unused vertex.
  const std::vector<Triangle> fan = {{2, 3, 5}, {3, 2, 6}, {2, 3, 7}, {0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const EdgeNumbering n = number_edges(fan, 9);
  const MeshTopology t = build_topology(fan, 9, n.edges, n.face_edges);
  test::expect_same_topology(t, build_topology(fan, 9));
  ASSERT_EQ(t.extra_edge_faces.size(), 2u);  // edge {0, 1}: face 5, then edge {2, 3}: face 2
  EXPECT_EQ(t.edges[t.extra_edge_faces[0][0]], (std::array<Index, 2>{0, 1}));
  EXPECT_EQ(t.extra_edge_faces[0][1], 5u);
  EXPECT_EQ(t.extra_edge_faces[1][1], 2u);
  EXPECT_EQ(t.valence(8), 0u);
  // A numbering of the wrong shape is refused.
  const std::vector<std::array<Index, 3>> short_rows(n.face_edges.begin(), n.face_edges.end() - 1);
  EXPECT_THROW(build_topology(fan, 9, n.edges, short_rows), InvalidArgument);
  std::vector<std::array<Index, 3>> bad_row = n.face_edges;
  bad_row[2][1] = static_cast<Index>(n.edges.size());
  EXPECT_THROW(build_topology(fan, 9, n.edges, bad_row), InvalidArgument);
  std::vector<std::array<Index, 2>> bad_edge = n.edges;
  bad_edge.back()[1] = 9;
  EXPECT_THROW(build_topology(fan, 9, bad_edge, n.face_edges), InvalidArgument);
}

TEST(Topology, WithoutVertexRingsTheRestIsTheSame) {
  const TriangleMesh m = shuffled(make_example(ExampleShape::Patch, {.levels = 2}).mesh, 3);
  const EdgeNumbering n = number_edges(m.triangles, m.num_vertices());
  const MeshTopology full = build_topology(m.triangles, m.num_vertices(), n.edges, n.face_edges);
  const MeshTopology lean = build_topology(m.triangles, m.num_vertices(), n.edges, n.face_edges, false);
  EXPECT_TRUE(full.has_vertex_rings());
  EXPECT_FALSE(lean.has_vertex_rings());
  EXPECT_EQ(lean.edges, full.edges);
  EXPECT_EQ(lean.face_edges, full.face_edges);
  EXPECT_EQ(lean.edge_faces, full.edge_faces);
  EXPECT_EQ(lean.edge_face_count, full.edge_face_count);
  EXPECT_EQ(lean.vertex_edge_offsets, full.vertex_edge_offsets);  // valences and the vertex count
  EXPECT_EQ(lean.num_vertices(), m.num_vertices());
  EXPECT_TRUE(lean.vertex_edges.empty());
  EXPECT_TRUE(lean.vertex_faces.empty());
  EXPECT_TRUE(lean.vertex_face_offsets.empty());
  // An isolated vertex and no faces at all.
  EXPECT_FALSE(build_topology(std::vector<Triangle>{}, 2, {}, {}, false).has_vertex_rings());
  EXPECT_EQ(build_topology(std::vector<Triangle>{}, 2, {}, {}, false).num_vertices(), 2u);
  EXPECT_TRUE(build_topology(std::vector<Triangle>{}, 2, {}, {}).has_vertex_rings());
}

// Vertices and no faces, numbered from scratch: Clang's UBSan (not GCC's) flagged a pointer one past null in
// the empty key array (found by fuzz/fuzz_pipeline.cpp).
TEST(Topology, VerticesWithoutFacesHaveNoEdges) {
  TriangleMesh m;
  m.positions.assign(16, Vec3::Zero());
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.num_edges(), 0u);
  EXPECT_EQ(t.num_vertices(), 16u);
  for (Index v = 0; v < 16; ++v) EXPECT_EQ(t.valence(v), 0u);
  EXPECT_TRUE(number_edges(m.triangles, m.num_vertices()).edges.empty());
}
