#pragma once
// Tiny meshes built in code for the tests.

#include <rugosa/mesh.hpp>
#include <rugosa/topology.hpp>

#include <algorithm>
#include <gtest/gtest.h>
#include <numeric>
#include <random>
#include <vector>

namespace rugosa::test {

// Regular tetrahedron, outward-oriented: V 4, E 6, F 4, genus 0.
inline TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return m;
}

// One triangle: V 3, E 3, F 1, one boundary loop.
inline TriangleMesh triangle() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  return m;
}

// A square of 2 triangles.
inline TriangleMesh square() {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// An n x n grid of unit squares in the plane z = 0, each cut along a diagonal: V (n+1)^2, F 2 n^2.
inline TriangleMesh grid(int n) {
  TriangleMesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.emplace_back(x, y, 0.0);
  auto at = [n](int x, int y) { return static_cast<Index>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      m.triangles.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      m.triangles.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  return m;
}

// A mesh as a set of faces, each a rotation-normalised triple of positions: equal for equal meshes in any order.
inline std::vector<std::array<std::array<double, 3>, 3>> face_set(const TriangleMesh& m) {
  std::vector<std::array<std::array<double, 3>, 3>> faces;
  for (const Triangle& t : m.triangles) {
    std::array<std::array<double, 3>, 3> f;
    for (int k = 0; k < 3; ++k) f[k] = {m.positions[t[k]].x(), m.positions[t[k]].y(), m.positions[t[k]].z()};
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    faces.push_back(f);
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

// Every array of two adjacencies equal (one failure per array that differs).
inline void expect_same_topology(const MeshTopology& a, const MeshTopology& b) {
  EXPECT_EQ(a.edges, b.edges);
  EXPECT_EQ(a.face_edges, b.face_edges);
  EXPECT_EQ(a.edge_faces, b.edge_faces);
  EXPECT_EQ(a.edge_face_count, b.edge_face_count);
  EXPECT_EQ(a.extra_edge_faces, b.extra_edge_faces);
  EXPECT_EQ(a.vertex_edge_offsets, b.vertex_edge_offsets);
  EXPECT_EQ(a.vertex_edges, b.vertex_edges);
  EXPECT_EQ(a.vertex_face_offsets, b.vertex_face_offsets);
  EXPECT_EQ(a.vertex_faces, b.vertex_faces);
}

}  // namespace rugosa::test
