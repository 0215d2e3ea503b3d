#pragma once
// Tiny meshes built in code for the tests.

#include <rugosa/mesh.hpp>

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

}  // namespace rugosa::test
