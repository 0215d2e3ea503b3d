#pragma once
// Tiny meshes built in code for the tests.

#include <rugosa/mesh.hpp>

#include <algorithm>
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

// The same mesh with vertex order, face order and each face's starting corner shuffled (orientation kept).
// vertex_perm[v] / face_perm[f] receive the new index of old vertex v / face f.
inline TriangleMesh shuffled(const TriangleMesh& m, unsigned seed, std::vector<Index>* vertex_perm = nullptr,
                             std::vector<Index>* face_perm = nullptr) {
  std::mt19937 rng(seed);
  std::vector<Index> vp(m.num_vertices()), fp(m.num_faces());
  std::iota(vp.begin(), vp.end(), Index{0});
  std::iota(fp.begin(), fp.end(), Index{0});
  std::shuffle(vp.begin(), vp.end(), rng);
  std::shuffle(fp.begin(), fp.end(), rng);
  TriangleMesh out;
  out.positions.resize(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v) out.positions[vp[v]] = m.positions[v];
  out.triangles.resize(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    Triangle t = {vp[m.triangles[f][0]], vp[m.triangles[f][1]], vp[m.triangles[f][2]]};
    std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
    out.triangles[fp[f]] = t;
  }
  if (vertex_perm) *vertex_perm = vp;
  if (face_perm) *face_perm = fp;
  return out;
}

}  // namespace rugosa::test
