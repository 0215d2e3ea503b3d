// Half-edge pairing (an internal header): both matching kernels against a pairing by std::map, on meshes
// whose buckets cross the kernels' size limits.
#include "half_edges.hpp"
#include "test_helpers.hpp"

#include <rugosa/examples.hpp>

#include <gtest/gtest.h>
#include <map>
#include <random>

using namespace rugosa;

namespace {

// The twins by brute force: half-edges grouped by their undirected edge.
struct Reference {
  std::vector<Index> twins;
  std::vector<Index> corners_at;
  bool crowded = false;
};

Reference reference_pairing(const TriangleMesh& m) {
  Reference r;
  r.twins.assign(3 * m.num_faces(), kInvalidIndex);
  r.corners_at.assign(m.num_vertices(), 0);
  std::map<std::pair<Index, Index>, std::vector<Index>> halves;
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Index a = m.triangles[f][k], b = m.triangles[f][(k + 1) % 3];
      ++r.corners_at[a];
      halves[{std::min(a, b), std::max(a, b)}].push_back(3 * f + static_cast<Index>(k));
    }
  auto from = [&](Index h) { return m.triangles[h / 3][h % 3]; };
  for (const auto& [edge, hs] : halves) {
    r.crowded |= hs.size() > 2;
    if (hs.size() != 2) continue;
    const Index same_way = from(hs[0]) == from(hs[1]) ? detail::kSameWay : 0;
    r.twins[hs[0]] = hs[1] | same_way;
    r.twins[hs[1]] = hs[0] | same_way;
  }
  return r;
}

// An open fan of n faces around vertex 0: vertex 0's bucket holds 2 n half-edges.
TriangleMesh fan(Index n) {
  TriangleMesh m;
  m.positions.assign(n + 2, Vec3::Zero());
  for (Index i = 1; i <= n; ++i) m.triangles.push_back({0, i, i + 1});
  return m;
}

void expect_kernels_match_reference(const TriangleMesh& m, const std::string& name) {
  const Reference want = reference_pairing(m);
  for (const auto kernel : {detail::PairingKernel::portable, detail::PairingKernel::fastest}) {
    const std::string label =
        name + (kernel == detail::PairingKernel::portable ? " (portable)" : " (fastest)");
    // Not kInvalidIndex: the pairing must write every twin, a boundary half-edge's too.
    std::vector<Index> twins(3 * m.num_faces(), 12345), corners_at(m.num_vertices());
    const detail::CrowdedEdges crowded =
        detail::pair_half_edges(m.triangles, m.num_vertices(), corners_at, twins, kernel);
    EXPECT_EQ(detail::any_crowded(crowded), want.crowded) << label;
    EXPECT_EQ(corners_at, want.corners_at) << label;
    if (want.crowded) {
      // The edge reported has more than two half-edges.
      for (const auto& [lo, hi] : crowded) {
        if (lo == kInvalidIndex) continue;
        int halves = 0;
        for (const Triangle& t : m.triangles)
          for (int k = 0; k < 3; ++k) halves += std::minmax(t[k], t[(k + 1) % 3]) == std::minmax(lo, hi);
        EXPECT_GT(halves, 2) << label << ": edge " << lo << "-" << hi;
      }
      continue;  // twins are unspecified then
    }
    EXPECT_EQ(twins, want.twins) << label;
  }
}

}  // namespace

TEST(HalfEdges, BothKernelsPairLikeAMap) {
  if (!detail::pairing_has_simd_kernel()) std::printf("no AVX-512 here: `fastest` is the portable kernel\n");
  // Buckets of 2 to 40 half-edges: across the portable kernel's 12 and the AVX-512 kernel's 16.
  for (Index n = 1; n <= 20; ++n) expect_kernels_match_reference(fan(n), "fan of " + std::to_string(n));
  expect_kernels_match_reference(test::tetrahedron(), "tetrahedron");
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;  // two threads
  expect_kernels_match_reference(sphere, "sphere");
  expect_kernels_match_reference(shuffled(sphere, 3), "shuffled sphere");
  expect_kernels_match_reference(make_example(ExampleShape::Patch, {.levels = 4}).mesh, "patch");
  expect_kernels_match_reference(make_example(ExampleShape::Torus, {.levels = 4}).mesh, "torus");
  // Faces against their neighbours' orientation: twins run the same way.
  TriangleMesh flipped = shuffled(sphere, 4);
  std::mt19937 rng(5);
  for (int i = 0; i < 500; ++i) {
    Triangle& t = flipped.triangles[rng() % flipped.num_faces()];
    std::swap(t[0], t[1]);
  }
  expect_kernels_match_reference(flipped, "sphere with 500 faces flipped");
  // Crowded edges, in a small bucket and in a large one.
  TriangleMesh crowded = sphere;
  crowded.positions.push_back(Vec3::Zero());
  crowded.triangles.push_back({sphere.triangles[10][0], sphere.triangles[10][1], sphere.num_vertices()});
  expect_kernels_match_reference(crowded, "sphere with a third face on an edge");
  TriangleMesh crowded_fan = fan(12);
  crowded_fan.positions.push_back(Vec3::Zero());
  crowded_fan.triangles.push_back({0, 5, 14});
  expect_kernels_match_reference(crowded_fan, "fan of 12 with a third face on a spoke");
  // Random faces over few vertices: many crowded and boundary edges, buckets of every size.
  for (unsigned seed = 0; seed < 20; ++seed) {
    std::mt19937 r(seed);
    TriangleMesh soup;
    const Index nv = 8 + seed;
    soup.positions.assign(nv, Vec3::Zero());
    for (int f = 0; f < 12; ++f) {
      Index a = r() % nv, b = r() % nv, c = r() % nv;
      if (a == b || b == c || c == a) continue;
      soup.triangles.push_back({a, b, c});
    }
    expect_kernels_match_reference(soup, "soup " + std::to_string(seed));
  }
}
