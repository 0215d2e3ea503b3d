#include "hierarchy_internal.hpp"
#include "locality.hpp"
#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/subdivision.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <algorithm>
#include <limits>
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <random>

using namespace rugosa;

namespace {

using test::face_set;


// A fan of k triangles around a centre of valence k (open: the rim has valence 3).
TriangleMesh fan(int k) {
  TriangleMesh m;
  m.positions.push_back({0, 0, 0.3});
  for (int i = 0; i < k; ++i) {
    const double a = 2 * std::numbers::pi * i / k;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int i = 0; i < k; ++i) m.triangles.push_back({0, Index(1 + i), Index(1 + (i + 1) % k)});
  return m;
}

// Checks every structural promise of the canonical hierarchy against the input mesh.
void expect_consistent(const SubdivisionHierarchy& h, const TriangleMesh& mesh) {
  const int J = h.depth();
  ASSERT_EQ(h.vertex_order.size(), mesh.num_vertices());
  ASSERT_EQ(h.face_order.size(), mesh.num_faces());
  for (Index i = 0; i < h.vertex_order.size(); ++i) EXPECT_EQ(h.vertex_rank[h.vertex_order[i]], i);
  std::vector<Index> faces = h.face_order;
  std::sort(faces.begin(), faces.end());
  for (Index f = 0; f < faces.size(); ++f) ASSERT_EQ(faces[f], f);  // a permutation
  std::vector<bool> used(mesh.num_vertices(), false);
  for (const Triangle& t : mesh.triangles)
    for (Index v : t) used[v] = true;
  const auto isolated = static_cast<Index>(std::count(used.begin(), used.end(), false));  // last, in the finest level
  for (int j = 0; j < J; ++j) {
    const HierarchyLevel& c = h.levels[j];
    const HierarchyLevel& f = h.levels[j + 1];
    EXPECT_EQ(f.triangles.size(), 4 * c.triangles.size());
    EXPECT_EQ(f.num_vertices, c.num_vertices + c.edges.size() + (j + 1 == J ? isolated : 0));  // V' = V + E
    EXPECT_EQ(f.num_edges, 2 * c.edges.size() + 3 * c.triangles.size());  // E' = 2E + 3F
    EXPECT_EQ(c.num_edges, c.edges.size());
    const MeshTopology topo = build_topology(c.triangles, c.num_vertices);
    for (Index face = 0; face < f.triangles.size(); ++face) {
      const Triangle& parent = c.triangles[SubdivisionHierarchy::parent_face(face)];
      const Triangle& child = f.triangles[face];
      const int slot = SubdivisionHierarchy::child_slot(face);
      int evens = 0;
      for (Index v : child) {
        if (v < c.num_vertices) {
          ++evens;
          EXPECT_EQ(v, parent[slot]) << "a corner child holds its parent's corner";
        } else {
          const auto& e = c.edges[h.parent_edge(j, v)];
          EXPECT_TRUE(std::count(parent.begin(), parent.end(), e[0]) && std::count(parent.begin(), parent.end(), e[1]))
              << "odd vertex on an edge of the parent face";
        }
      }
      EXPECT_EQ(evens, slot == 3 ? 0 : 1);
    }
  }
  EXPECT_EQ(h.levels[J].num_edges, build_topology(mesh).num_edges());
  EXPECT_TRUE(h.levels[J].edges.empty());
  // The finest level is the input, face for face.
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    Triangle a = h.levels[J].triangles[f];
    Triangle b = mesh.triangles[h.face_order[f]];
    for (Index& v : b) v = h.vertex_rank[v];
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b);
  }
}

// Every field of two hierarchies is the same.
void expect_identical(const SubdivisionHierarchy& a, const SubdivisionHierarchy& b) {
  ASSERT_EQ(a.depth(), b.depth());
  for (int j = 0; j <= a.depth(); ++j) {
    EXPECT_EQ(a.levels[j].triangles, b.levels[j].triangles) << j;
    EXPECT_EQ(a.levels[j].edges, b.levels[j].edges) << j;
    EXPECT_EQ(a.levels[j].num_vertices, b.levels[j].num_vertices) << j;
    EXPECT_EQ(a.levels[j].num_edges, b.levels[j].num_edges) << j;
  }
  EXPECT_EQ(a.vertex_order, b.vertex_order);
  EXPECT_EQ(a.vertex_rank, b.vertex_rank);
  EXPECT_EQ(a.face_order, b.face_order);
  EXPECT_EQ(a.component_levels, b.component_levels);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

// The mesh with its vertices shuffled and its faces in their order (each from a random corner).
TriangleMesh vertices_shuffled(const TriangleMesh& m, unsigned seed) {
  std::vector<Index> new_face;
  TriangleMesh out = shuffled(m, seed, nullptr, &new_face);
  std::vector<Triangle> in_order(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) in_order[f] = out.triangles[new_face[f]];
  out.triangles = std::move(in_order);
  return out;
}

// Fraction of consecutive faces that share a vertex.
double consecutive_sharing(const std::vector<Triangle>& tris) {
  std::size_t sharing = 0;
  for (std::size_t f = 0; f + 1 < tris.size(); ++f)
    sharing += std::any_of(tris[f].begin(), tris[f].end(), [&](Index v) {
      return std::count(tris[f + 1].begin(), tris[f + 1].end(), v) > 0;
    });
  return static_cast<double>(sharing) / static_cast<double>(tris.size() - 1);
}

// The mesh with the edge between faces f and the neighbour across f's first edge flipped: two vertices lose a
// face, two gain one.
TriangleMesh with_flipped_edge(TriangleMesh m, Index f) {
  const Index a = m.triangles[f][0], b = m.triangles[f][1], c = m.triangles[f][2];
  for (Index g = 0; g < m.num_faces(); ++g) {
    Triangle& t = m.triangles[g];
    for (int k = 0; k < 3; ++k)
      if (t[k] == b && t[(k + 1) % 3] == a) {
        const Index d = t[(k + 2) % 3];
        m.triangles[f] = {a, d, c};
        t = {d, b, c};
        return m;
      }
  }
  ADD_FAILURE() << "face " << f << " has no neighbour";
  return m;
}

}  // namespace

TEST(Hierarchy, LocalOrderIsAPermutationThatKeepsEveryFace) {
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;  // 81,920 faces
  EXPECT_TRUE(detail::local_order(sphere.triangles, sphere.positions).empty());  // written face by face
  EXPECT_TRUE(detail::local_order(shuffled(make_example(ExampleShape::Sphere, {.levels = 4}).mesh, 1).triangles,
                                  make_example(ExampleShape::Sphere, {.levels = 4}).mesh.positions)
                  .empty());  // small
  // Faces in their order but vertices shuffled: reordered too.
  const TriangleMesh vertices_only = vertices_shuffled(sphere, 4);
  ASSERT_GT(consecutive_sharing(vertices_only.triangles), 0.5);
  EXPECT_FALSE(detail::local_order(vertices_only.triangles, vertices_only.positions).empty());
  TriangleMesh mesh = shuffled(sphere, 5);
  ASSERT_LT(consecutive_sharing(mesh.triangles), 0.01);
  for (int kind = 0; kind < 3; ++kind) {
    const bool finite = kind == 0;
    if (kind == 1) {  // an infinite extent: coordinates near the largest doubles, both signs
      mesh.positions[0] = Vec3::Constant(std::numeric_limits<double>::max());
      mesh.positions[1] = Vec3::Constant(-std::numeric_limits<double>::max());
    }
    if (kind == 2) mesh.positions.assign(mesh.num_vertices(), Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
    const detail::LocalOrder order = detail::local_order(mesh.triangles, mesh.positions);
    ASSERT_FALSE(order.empty());
    ASSERT_EQ(order.face_at.size(), mesh.num_faces());
    ASSERT_EQ(order.vertex_rank.size(), mesh.num_vertices());
    std::vector<Index> faces = order.face_at, vertices = order.vertex_rank;
    std::sort(faces.begin(), faces.end());
    std::sort(vertices.begin(), vertices.end());
    for (Index i = 0; i < faces.size(); ++i) ASSERT_EQ(faces[i], i);
    for (Index i = 0; i < vertices.size(); ++i) ASSERT_EQ(vertices[i], i);
    for (Index i = 0; i < mesh.num_faces(); ++i) {
      const Triangle& t = mesh.triangles[order.face_at[i]];
      ASSERT_EQ(order.faces[i], (Triangle{order.vertex_rank[t[0]], order.vertex_rank[t[1]], order.vertex_rank[t[2]]}));
    }
    // With positions, nearby faces come together (about 0.12 of consecutive faces share a vertex, where the
    // shuffled input has below 0.01: a group of 16 vertices keeps its faces in input order); without usable
    // positions, the order is still a valid one.
    if (finite) {
      EXPECT_GT(consecutive_sharing(order.faces), 0.1);
    }
  }
}

TEST(Hierarchy, TheLocalOrderOfALargeShuffledMeshChangesNothing) {
  const TriangleMesh sphere = shuffled(make_example(ExampleShape::Sphere, {.levels = 6}).mesh, 11);
  ASSERT_FALSE(detail::local_order(sphere.triangles, sphere.positions).empty());
  // Two components of different depths, one with a boundary, in one shuffled file.
  TriangleMesh two = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;
  const TriangleMesh patch = make_example(ExampleShape::Patch, {.levels = 4}).mesh;
  const Index offset = two.num_vertices();
  for (const Vec3& p : patch.positions) two.positions.push_back(p + Vec3(5, 0, 0));
  for (const Triangle& t : patch.triangles) two.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  two = shuffled(two, 12);
  // Not semi-regular at the finest level: the crawl's failure names the same vertices.
  const TriangleMesh flipped = shuffled(with_flipped_edge(make_example(ExampleShape::Sphere, {.levels = 6}).mesh, 100), 13);
  // Faces in the file's order, vertices shuffled.
  const TriangleMesh vertices_only = vertices_shuffled(make_example(ExampleShape::Torus, {.levels = 6}).mesh, 14);
  ASSERT_FALSE(detail::local_order(vertices_only.triangles, vertices_only.positions).empty());
  // Vertices in no face, among the others: they go last, in input order.
  TriangleMesh isolated = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;
  for (int i = 0; i < 3; ++i) isolated.positions.push_back(Vec3(i, 2.0, -1.0));
  isolated = shuffled(isolated, 15);
  for (const TriangleMesh* m :
       std::initializer_list<const TriangleMesh*>{&sphere, &two, &flipped, &vertices_only, &isolated})
    for (const HierarchyOptions& options : {HierarchyOptions{}, HierarchyOptions{.max_levels = 2},
                                            HierarchyOptions{.check_manifold = false}}) {
      const SubdivisionHierarchy local = detail::recover_hierarchy_ordered(*m, options, true);
      const SubdivisionHierarchy input = detail::recover_hierarchy_ordered(*m, options, false);
      expect_identical(local, input);
      expect_consistent(local, *m);
    }
  EXPECT_EQ(recover_hierarchy(sphere).depth(), 6);
  EXPECT_EQ(recover_hierarchy(two).component_levels, (std::vector<int>{6, 4}));
  EXPECT_EQ(recover_hierarchy(isolated).depth(), 6);
  const SubdivisionHierarchy bad = recover_hierarchy(flipped);
  EXPECT_EQ(bad.depth(), 0);
  EXPECT_NE(bad.stop_reason.find("irregular"), std::string::npos) << bad.stop_reason;
}

TEST(Hierarchy, ExamplesRecoverTheirLevelsAndBaseForEverySeedAndShape) {
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch})
    for (int levels : {0, 1, 3, 4})
      for (std::uint64_t seed : {1u, 2u, 99u}) {
        const Example ex = make_example(shape, {.levels = levels, .seed = seed});
        for (unsigned shuffle_seed : {0u, 7u}) {
          const TriangleMesh mesh = shuffle_seed ? shuffled(ex.mesh, shuffle_seed) : ex.mesh;
          const SubdivisionHierarchy h = recover_hierarchy(mesh);
          ASSERT_EQ(h.depth(), levels) << int(shape) << " seed " << seed << " shuffle " << shuffle_seed << ": "
                                       << h.stop_reason;
          EXPECT_FALSE(h.stop_reason.empty());
          expect_consistent(h, mesh);
          // Coarsening to level 0 gives exactly the base: same positions, same triangles up to order.
          EXPECT_EQ(face_set(level_mesh(h, mesh, 0)), face_set(ex.base));
        }
      }
}

TEST(Hierarchy, LevelTopologyIsTheLevelsOwnAdjacency) {
  // From the kept edge numbering (levels 0..J-1) or from scratch (level J), on recovered and built hierarchies.
  auto expect_levels = [](const SubdivisionHierarchy& h) {
    for (int j = 0; j <= h.depth(); ++j) {
      SCOPED_TRACE(j);
      const HierarchyLevel& L = h.levels[j];
      EXPECT_EQ(L.face_edges.size(), j < h.depth() ? L.triangles.size() : 0u);
      const MeshTopology a = level_topology(h, j);
      test::expect_same_topology(a, build_topology(L.triangles, L.num_vertices));
      EXPECT_EQ(a.num_edges(), L.num_edges);
    }
  };
  for (ExampleShape shape : {ExampleShape::Sphere, ExampleShape::Torus, ExampleShape::Patch}) {
    const TriangleMesh mesh = shuffled(make_example(shape, {.levels = 3}).mesh, 13);
    const SubdivisionHierarchy h = recover_hierarchy(mesh);
    ASSERT_EQ(h.depth(), 3);
    expect_levels(h);
  }
  expect_levels(hierarchy_from_base(test::tetrahedron().triangles, 4, 3));
  const SubdivisionHierarchy h = recover_hierarchy(make_example(ExampleShape::Sphere, {.levels = 1}).mesh);
  EXPECT_THROW(level_topology(h, 2), InvalidArgument);
  EXPECT_THROW(level_topology(h, -1), InvalidArgument);
}

TEST(Hierarchy, ShufflingChangesOnlyTheNumbering) {
  const TriangleMesh mesh = make_example(ExampleShape::Torus, {.levels = 3}).mesh;
  const SubdivisionHierarchy a = recover_hierarchy(mesh);
  const TriangleMesh other = shuffled(mesh, 3);
  const SubdivisionHierarchy b = recover_hierarchy(other);
  ASSERT_EQ(a.depth(), b.depth());
  for (int j = 0; j <= a.depth(); ++j) {
    EXPECT_EQ(a.levels[j].num_vertices, b.levels[j].num_vertices);
    EXPECT_EQ(a.levels[j].num_edges, b.levels[j].num_edges);
    EXPECT_EQ(face_set(level_mesh(a, mesh, j)), face_set(level_mesh(b, other, j)));
  }
}

TEST(Hierarchy, OddVerticesSitOnTheirParentEdges) {
  // Midpoint subdivision: each odd vertex is exactly the midpoint of its parent edge.
  TriangleMesh m = test::tetrahedron();
  for (int i = 0; i < 4; ++i) m = subdivide_midpoint(m);
  const TriangleMesh mesh = shuffled(m, 11);
  const SubdivisionHierarchy h = recover_hierarchy(mesh);
  ASSERT_EQ(h.depth(), 4) << h.stop_reason;
  const std::vector<Vec3> x = level_ordered_positions(h, mesh);
  for (int j = 0; j < h.depth(); ++j)
    for (Index v = h.levels[j].num_vertices; v < h.levels[j + 1].num_vertices; ++v) {
      const auto& e = h.levels[j].edges[h.parent_edge(j, v)];
      EXPECT_EQ(x[v], 0.5 * (x[e[0]] + x[e[1]]));
    }
  EXPECT_EQ(h.levels[0].num_vertices, 4u);
  EXPECT_EQ(h.levels[0].triangles.size(), 4u);
}

TEST(Hierarchy, ExtraordinaryValencesThreeToTwelveOnOpenMeshes) {
  for (int k = 3; k <= 12; ++k) {
    TriangleMesh m = fan(k);
    m = subdivide_midpoint(subdivide_midpoint(m));
    const SubdivisionHierarchy h = recover_hierarchy(shuffled(m, Index(k)));
    EXPECT_EQ(h.depth(), 2) << "valence " << k << ": " << h.stop_reason;
    EXPECT_EQ(h.levels[0].triangles.size(), std::size_t(k));
    EXPECT_EQ(h.levels[0].num_vertices, Index(k + 1));
  }
}

// A sphere of 32 faces that is one 1-to-4 step over 8 triangles on 6 vertices, where vertices 0 and 1 are joined
// by two different edges (one between faces 0 and 1, one between faces 2 and 3): a valid simplicial mesh whose
// coarser level, as an indexed mesh, has an edge with four faces.
TriangleMesh over_doubled_edge() {
  const std::vector<Triangle> base = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 0, 5},
                                      {0, 2, 5}, {0, 4, 3}, {1, 3, 4}, {1, 5, 2}};
  TriangleMesh m;
  for (int v = 0; v < 6; ++v) m.positions.push_back(Vec3(std::cos(v), std::sin(v), 0.3 * v));
  std::map<std::pair<Index, Index>, Index> odd;  // (lo, hi, and for edge {0, 1} which one) -> odd vertex
  auto odd_of = [&](Index f, Index a, Index b) {
    const auto key = std::pair{std::min(a, b), std::max(a, b) + (a + b == 1 && f >= 2 ? 100 : 0)};
    auto [it, added] = odd.try_emplace(key, m.num_vertices());
    if (added) m.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
    return it->second;
  };
  for (Index f = 0; f < base.size(); ++f) {
    const Triangle& t = base[f];
    const Index m0 = odd_of(f, t[0], t[1]), m1 = odd_of(f, t[1], t[2]), m2 = odd_of(f, t[2], t[0]);
    for (const Triangle& c : {Triangle{t[0], m0, m2}, Triangle{m0, t[1], m1}, Triangle{m2, m1, t[2]}, Triangle{m0, m1, m2}})
      m.triangles.push_back(c);
  }
  return m;
}

TEST(Hierarchy, ACoarseLevelThatIsNotAMeshEndsTheHierarchyAboveIt) {
  const TriangleMesh one = over_doubled_edge();
  ASSERT_EQ(one.num_vertices(), 18u);  // 6 + 12 edges
  ASSERT_TRUE(validate(one).manifold());
  const std::string why = "the base mesh is not subdivided: the coarser mesh would have an edge with more than two faces";
  const SubdivisionHierarchy h = recover_hierarchy(one);
  EXPECT_EQ(h.depth(), 0);
  EXPECT_EQ(h.stop_reason, "the coarser mesh would have an edge with more than two faces");
  expect_consistent(h, one);
  // Two levels over it, and a large shuffled copy (crawled in the local order): the hierarchy stops at the
  // 32-face mesh all the same.
  TriangleMesh two = subdivide_midpoint(subdivide_midpoint(one));
  const SubdivisionHierarchy h2 = recover_hierarchy(two);
  EXPECT_EQ(h2.depth(), 2);
  EXPECT_EQ(h2.stop_reason, why);
  EXPECT_EQ(h2.levels[0].triangles.size(), 32u);
  expect_consistent(h2, two);
  TriangleMesh large = one;
  for (int k = 0; k < 6; ++k) large = subdivide_midpoint(large);  // 131,072 faces
  large = shuffled(large, 16);
  ASSERT_FALSE(detail::local_order(large.triangles, large.positions).empty());
  const SubdivisionHierarchy local = recover_hierarchy(large);
  EXPECT_EQ(local.depth(), 6);
  EXPECT_EQ(local.stop_reason, why);
  expect_consistent(local, large);
  expect_identical(local, detail::recover_hierarchy_ordered(large, {}, false));
}

TEST(Hierarchy, NotSemiRegularGivesZeroLevelsAndAReason) {
  const SubdivisionHierarchy tetra = recover_hierarchy(test::tetrahedron());
  EXPECT_EQ(tetra.depth(), 0);
  EXPECT_EQ(tetra.stop_reason, "vertices 0 and 1 are adjacent and both irregular (valences 3 and 3)");
  expect_consistent(tetra, test::tetrahedron());
  const SubdivisionHierarchy square = recover_hierarchy(test::square());
  EXPECT_EQ(square.depth(), 0);
  EXPECT_EQ(square.stop_reason, "2 faces is not a multiple of 4");
  const SubdivisionHierarchy none = recover_hierarchy(TriangleMesh{});
  EXPECT_EQ(none.depth(), 0);
  EXPECT_EQ(none.stop_reason, "no faces");
  // A subdivided mesh with one face flipped to another diagonal is semi-regular nowhere.
  TriangleMesh m = subdivide_midpoint(test::tetrahedron());
  const MeshTopology topo = build_topology(m);
  // Flip the edge shared by faces 0 and its neighbour across edge 1 (two corner/centre faces).
  const Index f = 0, g = topo.neighbor_face(0, 1);
  const Index a = m.triangles[f][1], b = m.triangles[f][2], c = m.triangles[f][0];
  Index d = kInvalidIndex;
  for (Index v : m.triangles[g])
    if (v != a && v != b) d = v;
  m.triangles[f] = {c, a, d};
  m.triangles[g] = {c, d, b};
  ASSERT_TRUE(validate(m).manifold());
  EXPECT_EQ(recover_hierarchy(m).depth(), 0);
}

TEST(Hierarchy, MaxLevelsAndComponentsOfDifferentDepth) {
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 4}).mesh;
  const SubdivisionHierarchy two = recover_hierarchy(sphere, {.max_levels = 2});
  EXPECT_EQ(two.depth(), 2);
  EXPECT_TRUE(two.stop_reason.empty());
  EXPECT_EQ(two.levels[0].triangles.size(), 20u * 16u);
  expect_consistent(two, sphere);

  // A sphere with 2 levels next to a torus with 3: the whole mesh gets 2, each component reports its own.
  TriangleMesh both = make_example(ExampleShape::Sphere, {.levels = 2}).mesh;
  const TriangleMesh torus = make_example(ExampleShape::Torus, {.levels = 3}).mesh;
  const Index offset = both.num_vertices();
  for (const Vec3& p : torus.positions) both.positions.push_back(p + Vec3(5, 0, 0));
  for (Triangle t : torus.triangles) both.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const SubdivisionHierarchy h = recover_hierarchy(shuffled(both, 5));
  EXPECT_EQ(h.depth(), 2);
  std::vector<int> levels = h.component_levels;
  std::sort(levels.begin(), levels.end());
  EXPECT_EQ(levels, (std::vector<int>{2, 3}));
  EXPECT_EQ(h.levels[0].triangles.size(), 20u + 64u * 4u);
}

TEST(Hierarchy, LevelMeshRejectsMissingLevels) {
  const TriangleMesh m = make_example(ExampleShape::Patch, {.levels = 1}).mesh;
  const SubdivisionHierarchy h = recover_hierarchy(m);
  EXPECT_THROW(level_mesh(h, m, 2), InvalidArgument);
  EXPECT_THROW(level_mesh(h, m, -1), InvalidArgument);
  EXPECT_EQ(level_mesh(h, m, 1).num_faces(), m.num_faces());
}

// Also on a large shuffled mesh. The crawl crosses faces of opposite orientation, so the fan walks run on the
// input and fail, validate() finds only the orientation wrong, and the crawl's result stands.
TEST(Hierarchy, FacesThatDisagreeOnOrientationChangeNothing) {
  for (int levels : {3, 6}) {
    const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = levels}).mesh;
    TriangleMesh m = sphere;
    for (Index f = 0; f < m.num_faces(); f += 3) std::swap(m.triangles[f][1], m.triangles[f][2]);
    ASSERT_GT(validate(m).inconsistent_orientation_edges, 0u);
    const TriangleMesh shuffled_m = shuffled(m, 9);
    const SubdivisionHierarchy h = recover_hierarchy(shuffled_m);
    EXPECT_EQ(h.depth(), levels) << h.stop_reason;
    expect_consistent(h, shuffled_m);
    const SubdivisionHierarchy reference = recover_hierarchy(sphere);
    for (int j = 0; j <= levels; ++j) EXPECT_EQ(h.levels[j].triangles.size(), reference.levels[j].triangles.size());
    EXPECT_EQ(h.levels[0].num_vertices, reference.levels[0].num_vertices);
    expect_identical(h, detail::recover_hierarchy_ordered(shuffled_m, {}, false));
  }
}

// Recovery checks manifoldness itself, on its own half-edge twins, and refuses with validate()'s message; on a
// large mesh (two threads) as on a tiny one. Faces that disagree on orientation stay accepted (test above).
TEST(Hierarchy, RefusesNonManifoldMeshesWithTheValidationMessage) {
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;  // 81,920 faces
  std::vector<TriangleMesh> bad;
  TriangleMesh bowtie = sphere;  // a tetrahedron hung from vertex 0 by its apex
  const Index n = bowtie.num_vertices();
  for (const Vec3& p : {Vec3(5, 0, 0), Vec3(5, 1, 0), Vec3(5, 0, 1)}) bowtie.positions.push_back(p);
  for (const Triangle& t : {Triangle{0, n, n + 1}, Triangle{0, n + 1, n + 2}, Triangle{0, n + 2, n}, Triangle{n, n + 2, n + 1}})
    bowtie.triangles.push_back(t);
  bad.push_back(bowtie);
  bad.push_back(shuffled(bowtie, 3));  // in a local order; its crawl fails, so the walks run on the input
  TriangleMesh crowded = sphere;
  crowded.triangles.push_back({sphere.triangles[3][1], sphere.triangles[3][0], n - 1});
  bad.push_back(crowded);
  TriangleMesh duplicate = test::triangle();
  duplicate.triangles.push_back({0, 2, 1});
  bad.push_back(duplicate);
  TriangleMesh out_of_range = sphere;
  out_of_range.triangles[4][0] = n + 7;
  bad.push_back(out_of_range);
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const ValidationReport r = validate(bad[i]);
    ASSERT_FALSE(r.manifold()) << i;
    try {
      recover_hierarchy(bad[i]);
      ADD_FAILURE() << "mesh " << i << " was accepted";
    } catch (const MeshError& e) {
      EXPECT_EQ(std::string(e.what()), "not a manifold triangle mesh: " + r.first_problem) << i;
    }
  }
  // Without the fan walks, crowded edges are still refused, and a manifold mesh gives the same hierarchy.
  EXPECT_THROW(recover_hierarchy(crowded, {.check_manifold = false}), MeshError);
  const SubdivisionHierarchy checked = recover_hierarchy(sphere), unchecked = recover_hierarchy(sphere, {.check_manifold = false});
  ASSERT_EQ(unchecked.depth(), checked.depth());
  for (int j = 0; j <= checked.depth(); ++j) EXPECT_EQ(unchecked.levels[j].triangles, checked.levels[j].triangles);
  EXPECT_EQ(unchecked.vertex_order, checked.vertex_order);
  // Coordinates do not matter to recovery.
  TriangleMesh nan = sphere;
  nan.positions[1].x() = std::nan("");
  EXPECT_EQ(recover_hierarchy(nan).depth(), 6);
}

// A mesh whose every component coarsens, and which is still not manifold: two subdivided spheres that share
// one base vertex. Recovery checks the fans on the coarsest level it reaches instead of the input's
// (hierarchy.cpp says why that suffices), so the shared vertex must be caught there; small (one thread) and
// large (a local order and two threads).
TEST(Hierarchy, RefusesSubdividedMeshesThatShareAVertex) {
  for (int levels : {2, 6}) {
    const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = levels}).mesh;
    const Index n = sphere.num_vertices();
    const Index shared = recover_hierarchy(sphere).vertex_order[0];  // a base vertex
    TriangleMesh twins = sphere;
    for (const Vec3& p : sphere.positions) twins.positions.push_back(p + Vec3(3, 0, 0));
    for (const Triangle& t : sphere.triangles) {
      Triangle u = t;
      for (Index& v : u) v = v == shared ? shared : v + n;
      twins.triangles.push_back(u);
    }
    for (const TriangleMesh& m : {twins, shuffled(twins, 5)}) {
      const SubdivisionHierarchy unchecked = recover_hierarchy(m, {.check_manifold = false});
      ASSERT_EQ(unchecked.depth(), levels) << unchecked.stop_reason;  // the crawl alone accepts it
      const ValidationReport r = validate(m);
      ASSERT_FALSE(r.manifold());
      try {
        recover_hierarchy(m);
        ADD_FAILURE() << "accepted at " << levels << " levels";
      } catch (const MeshError& e) {
        EXPECT_EQ(std::string(e.what()), "not a manifold triangle mesh: " + r.first_problem);
      }
      // Each level limit stops the crawl at another coarsest level; the check holds on every one.
      for (int max_levels = 0; max_levels <= levels; ++max_levels)
        EXPECT_THROW(recover_hierarchy(m, {.max_levels = max_levels}), MeshError) << max_levels;
    }
  }
}

// Recovery's promise on random damage: it refuses a mesh exactly when validate() finds it not manifold,
// whichever way its check goes (the coarsest level's fans after a successful crawl, or the input's). The
// damage: two base vertices glued (every crawl still succeeds), a base vertex glued to any vertex, a face
// turned over as well, a corner moved to another vertex, or faces turned over alone (only the orientation is
// wrong: accepted); half of the meshes shuffled, and one size large enough for a local order.
TEST(Hierarchy, RefusesExactlyTheMeshesThatValidateFindsNotManifold) {
  std::mt19937 rng(11);
  struct Case {
    ExampleShape shape;
    int levels, trials;
  };
  int refused = 0, accepted = 0;
  for (const Case& c : {Case{ExampleShape::Sphere, 2, 40}, Case{ExampleShape::Sphere, 3, 40},
                        Case{ExampleShape::Torus, 2, 40}, Case{ExampleShape::Patch, 3, 40},
                        Case{ExampleShape::Sphere, 6, 8}}) {
    const TriangleMesh base = make_example(c.shape, {.levels = c.levels}).mesh;
    const SubdivisionHierarchy h = recover_hierarchy(base);
    const Index coarse = h.levels[0].num_vertices, nv = base.num_vertices(), nf = base.num_faces();
    auto pick = [&](Index n) { return std::uniform_int_distribution<Index>(0, n - 1)(rng); };
    auto glue = [](TriangleMesh& m, Index from, Index to) {
      for (Triangle& t : m.triangles)
        for (Index& v : t) v = v == from ? to : v;
    };
    for (int trial = 0; trial < c.trials; ++trial) {
      TriangleMesh m = base;
      const int kind = trial % 5;
      if (kind == 0 || kind == 2) glue(m, h.vertex_order[pick(coarse)], h.vertex_order[pick(coarse)]);
      if (kind == 1) glue(m, h.vertex_order[pick(coarse)], pick(nv));
      for (int turned = 0; turned < (kind == 2 ? 1 : kind == 4 ? 3 : 0); ++turned) {
        Triangle& t = m.triangles[pick(nf)];
        std::swap(t[1], t[2]);
      }
      if (kind == 3) m.triangles[pick(nf)][pick(3)] = pick(nv);
      if (trial % 2 == 1) m = shuffled(m, static_cast<unsigned>(trial));
      const ValidationReport r = validate(m);
      bool threw = false;
      try {
        recover_hierarchy(m);
      } catch (const MeshError& e) {
        threw = true;
        EXPECT_EQ(std::string(e.what()), "not a manifold triangle mesh: " + r.first_problem);
      }
      EXPECT_EQ(threw, !r.manifold())
          << "shape " << int(c.shape) << ", " << c.levels << " levels, trial " << trial;
      (threw ? refused : accepted) += 1;
    }
  }
  EXPECT_GT(refused, 40);  // both outcomes occur often enough to mean something
  EXPECT_GT(accepted, 30);
}
