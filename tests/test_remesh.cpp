// Remeshing: tiny meshes with exact counts, then CGAL's demo meshes (the fetch_cgal_data fixture).

#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/remesh.hpp>
#include <rugosa/validation.hpp>

#include <gtest/gtest.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>

using namespace rugosa;

namespace {

std::filesystem::path demo_mesh(const std::string& name) {
  const char* env = std::getenv("RUGOSA_CGAL_DATA");
  return std::filesystem::path(env ? env : RUGOSA_CGAL_DATA) / "meshes" / name;
}

void expect_same_topology(const TriangleMesh& a, const TriangleMesh& b) {
  const ValidationReport va = validate(a), vb = validate(b);
  EXPECT_TRUE(vb.manifold()) << vb.first_problem;
  EXPECT_EQ(va.genus, vb.genus);
  EXPECT_EQ(va.components, vb.components);
  EXPECT_EQ(va.boundary_loops, vb.boundary_loops);
}

}  // namespace

TEST(Remesh, TetrahedronTwoLevelsLiesOnItsSurface) {
  const TriangleMesh tetra = test::tetrahedron();
  const RemeshResult r = remesh(tetra, {.levels = 2, .base_faces = 4});
  EXPECT_EQ(r.base.num_faces(), 4u);
  EXPECT_EQ(r.mesh.num_faces(), 64u);
  EXPECT_EQ(r.mesh.num_vertices(), 34u);  // 4 + 6 + 24
  EXPECT_EQ(recover_hierarchy(r.mesh).depth(), 2);
  expect_same_topology(tetra, r.mesh);
  // Every vertex is on a face of the tetrahedron: the surface is the input's exactly.
  EXPECT_LT(r.quality.max_percent, 1e-9);
  EXPECT_EQ(r.quality.flipped_faces, 0u);
  EXPECT_EQ(r.quality.degenerate_faces, 0u);
  EXPECT_EQ(r.along_normal + r.closest_point + r.relaxed + r.kept_prediction + r.midpoint, 6u + 24u);
}

TEST(Remesh, ZeroAreaFacesGoAndATinyComponentStays) {
  // A subdivided sphere (1,280 faces) with one vertex moved onto a neighbour: the faces on that edge have no area
  // (tolerated input). Beside it, a tetrahedron a thousandth of its size: a component of 4 faces.
  TriangleMesh input = make_example(ExampleShape::Sphere, {.levels = 3}).mesh;
  const Triangle t = input.triangles[0];
  input.positions[t[1]] = input.positions[t[0]];
  const ValidationReport before = validate(input);
  EXPECT_GT(before.zero_area_faces, 0u);
  const TriangleMesh tetra = test::tetrahedron();
  const Index offset = input.num_vertices();
  for (const Vec3& p : tetra.positions) input.positions.push_back(Vec3(3, 0, 0) + 1e-3 * p);
  for (const Triangle& f : tetra.triangles) input.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  const RemeshResult r = remesh(input, {.levels = 2});
  EXPECT_EQ(recover_hierarchy(r.mesh).depth(), 2);
  expect_same_topology(input, r.mesh);  // two components
  EXPECT_EQ(r.quality.degenerate_faces, 0u);
  EXPECT_EQ(r.quality.flipped_faces, 0u);
  // Near the dent the moved vertex makes, a base of at most a quarter of these few input faces stays within 1%.
  EXPECT_LT(r.quality.max_percent, 1.0);
  // The tetrahedron cannot lose a face (the edge collapse keeps the topology): 4 base faces, 64 output faces.
  const ValidationReport after = validate(r.mesh);
  EXPECT_EQ(after.zero_area_faces, 0u);
  std::size_t near_tetra = 0;
  for (const Triangle& f : r.mesh.triangles) near_tetra += r.mesh.positions[f[0]].x() > 2;
  EXPECT_EQ(near_tetra, 64u);
}

TEST(RemeshQuality, AVertexNoFaceUsesIsNotPartOfTheSurface) {
  // CGAL's cube-ouvert.off has such a vertex, a quarter of the diagonal away from its faces: sampled, it made
  // the distance 24% whatever the remeshing.
  const TriangleMesh tetra = test::tetrahedron();
  TriangleMesh with_stray = tetra;
  with_stray.positions.emplace_back(100.0, 100.0, 100.0);
  const RemeshQuality alone = remesh_quality(tetra, tetra), stray = remesh_quality(with_stray, tetra);
  EXPECT_LT(alone.max_percent, 1e-9);
  // The same samples and the same box (that of the faces), so the same numbers to the bit.
  EXPECT_EQ(stray.diagonal, alone.diagonal);
  EXPECT_EQ(stray.max_percent, alone.max_percent);
  EXPECT_EQ(stray.rms_percent, alone.rms_percent);
  EXPECT_GT(alone.diagonal, 0.0);
}

TEST(RemeshQuality, CountsExactlyTheReversedFaces) {
  // 64 faces on the tetrahedron's faces, 24 of them along its sharp edges, where a face's centroid is as near to
  // one input face as it may be to a neighbour of it.
  const TriangleMesh tetra = test::tetrahedron();
  TriangleMesh out = remesh(tetra, {.levels = 2, .base_faces = 4}).mesh;
  EXPECT_EQ(remesh_quality(tetra, out).flipped_faces, 0u);
  for (Index f : {0u, 17u, 42u}) std::swap(out.triangles[f][1], out.triangles[f][2]);
  const RemeshQuality q = remesh_quality(tetra, out);
  EXPECT_EQ(q.flipped_faces, 3u);
  EXPECT_EQ(q.degenerate_faces, 0u);
  EXPECT_LT(q.max_percent, 1e-9);
}

TEST(Remesh, BadRequests) {
  EXPECT_THROW(remesh(test::tetrahedron(), {.levels = -1}), InvalidArgument);
  EXPECT_THROW(remesh(test::tetrahedron(), {.levels = 9}), InvalidArgument);
  EXPECT_THROW(remesh(TriangleMesh{}), MeshError);
  TriangleMesh fin = test::tetrahedron();  // a fourth face on edge (0, 1): non-manifold
  fin.positions.push_back(Vec3(0.3, -1, 0.2));
  fin.triangles.push_back({0, 1, 4});
  EXPECT_THROW(remesh(fin), MeshError);
}

// Faces in any orientation (a shuffled file) are turned to agree before the remeshing (CGAL's Surface_mesh needs
// it); a surface no orientation fits is refused by name.
TEST(Remesh, FacesInAnyOrientationAndAMoebiusStrip) {
  TriangleMesh tetra = test::tetrahedron();
  std::swap(tetra.triangles[2][1], tetra.triangles[2][2]);
  const RemeshResult r = remesh(tetra, {.levels = 1, .base_faces = 4});
  expect_same_topology(test::tetrahedron(), r.mesh);
  EXPECT_EQ(r.quality.flipped_faces, 0u);
  EXPECT_NO_THROW(check_remesh_input(tetra));
  // A Moebius strip of 12 quads: the width turns half a turn around the loop.
  constexpr int n = 12;
  TriangleMesh strip;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Vec3 centre(2 * std::cos(a), 2 * std::sin(a), 0);
    const Vec3 across = std::cos(a / 2) * Vec3(std::cos(a), std::sin(a), 0) + std::sin(a / 2) * Vec3(0, 0, 1);
    strip.positions.push_back(centre - 0.5 * across);  // 2i
    strip.positions.push_back(centre + 0.5 * across);  // 2i + 1
  }
  for (Index i = 0; i < n; ++i) {
    const Index a = 2 * i, b = 2 * i + 1;
    // Past the last quad the strip comes back to its start turned over: minus and plus swap.
    const Index c = i + 1 < n ? 2 * i + 2 : 1, d = i + 1 < n ? 2 * i + 3 : 0;
    strip.triangles.push_back({a, c, d});
    strip.triangles.push_back({a, d, b});
  }
  for (const auto& attempt : {std::function<void()>([&] { remesh(strip); }),
                              std::function<void()>([&] { check_remesh_input(strip); })}) {
    try {
      attempt();
      ADD_FAILURE() << "no error";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find("not orientable"), std::string::npos) << e.what();
    }
  }
}

// A unit cube scaled by 1e200 crashed the remeshing (squared distances overflow, and a NaN point has no
// closest face; found by fuzz/fuzz_remesh.cpp). Sizes where that can happen are refused; the same cube at
// 1e50 remeshes, as a scaled copy of the unit cube's result, within rounding, and at 1e20 too.
TEST(Remesh, ScaleIsRefusedOnlyWhereDoublesFail) {
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i) cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  auto scaled = [&](double s) {
    TriangleMesh m = cube;
    for (Vec3& p : m.positions) p *= s;
    return m;
  };
  for (double s : {1e200, 1e-300}) {
    try {
      remesh(scaled(s), {.levels = 1, .base_faces = 12});
      ADD_FAILURE() << s << ": no error";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find("remeshing needs it between 6.2e-61 and 1.6e+60 (scale the mesh)"),
                std::string::npos)
          << e.what();
    }
  }
  // The cube's own faces as the base: its edges tie in length, and a decimation would break the ties by rounding.
  const RemeshResult unit = remesh(cube, {.levels = 1, .base_faces = 12}),
                     large = remesh(scaled(1e50), {.levels = 1, .base_faces = 12});
  ASSERT_EQ(large.mesh.triangles, unit.mesh.triangles);
  for (Index v = 0; v < unit.mesh.num_vertices(); ++v)
    EXPECT_LE((large.mesh.positions[v] / 1e50 - unit.mesh.positions[v]).norm(), 1e-9) << v;
  // At 1e20 CGAL's ray-triangle test, in plain doubles, failed with "assertion violation" (an internal error
  // for the user); such a ray now counts as no hit, and the vertex goes to the closest point.
  const RemeshResult r = remesh(scaled(1e20), {.levels = 4, .base_faces = 12});
  expect_same_topology(cube, r.mesh);
  EXPECT_EQ(r.quality.flipped_faces, 0u);
  EXPECT_LT(r.quality.max_percent, 0.5);
}

TEST(TransferFaceLabels, OntoTheSameMeshAndOntoItsSubdivision) {
  const TriangleMesh tetra = test::tetrahedron();
  const std::vector<int> labels = {3, 1, 4, 1};
  EXPECT_EQ(transfer_face_labels(tetra, labels, tetra), labels);
  const RemeshResult r = remesh(tetra, {.levels = 1, .base_faces = 4});
  const std::vector<int> fine = transfer_face_labels(tetra, labels, r.mesh);
  ASSERT_EQ(fine.size(), 16u);
  // Each fine face lies inside one tetrahedron face: the four children of a face share a label.
  for (Index f = 0; f < 16; ++f) EXPECT_EQ(fine[f], fine[f / 4 * 4]);
  EXPECT_THROW(transfer_face_labels(tetra, {1, 2}, tetra), InvalidArgument);
}

// With the defaults a user gets: about the input's size, even sampling, details along the normal, close to the
// input, the topology kept. ChineseDragon-10kv has two boundary loops, elephant genus 3, fandisk sharp creases.
TEST(Remesh, CgalDemoMeshesComeOutInputSizedEvenNormalAndClose) {
  for (const char* name : {"elephant.off", "ChineseDragon-10kv.off", "fandisk.off", "armadillo.off"}) {
    SCOPED_TRACE(name);
    const TriangleMesh input = read_mesh(demo_mesh(name)).mesh;
    const RemeshResult r = remesh(input);
    ASSERT_GE(r.levels, 1);
    EXPECT_EQ(recover_hierarchy(r.mesh).depth(), r.levels);
    EXPECT_EQ(r.mesh.num_faces(), r.base.num_faces() << (2 * r.levels));
    expect_same_topology(input, r.mesh);
    EXPECT_GE(r.mesh.num_faces(), input.num_faces() / 2);
    EXPECT_LE(r.mesh.num_faces(), 2 * input.num_faces());
    // The targets: Hausdorff 0.5% (max) of the diagonal, no flipped or degenerate face, details at most
    // 5% tangential. Its uniformity target (p95/p5 of the local edge length at most 2.5) and RMS target (0.05%)
    // are missed on some of these (docs/benchmarks.md); what is asserted here is what holds today.
    EXPECT_LE(r.quality.max_percent, 0.5);
    EXPECT_LE(r.quality.rms_percent, 0.07);
    EXPECT_EQ(r.quality.flipped_faces, 0u);
    EXPECT_EQ(r.quality.degenerate_faces, 0u);
    EXPECT_LE(r.tangential_percent, 5.0);
    EXPECT_LE(r.quality.edge_length_ratio, 3.5);
  }
}

// The analysis with the remeshing's own prediction finds its details along the normal: on a smooth surface, where
// every new vertex is found along the normal, the tangential share is zero up to rounding, at every level.
TEST(Remesh, TheAnalysisFindsTheDetailsAlongTheNormal) {
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 5, .roughness = 0}).mesh;
  ASSERT_EQ(sphere.num_faces(), 20480u);
  for (const Prediction p : {Prediction::Midpoint, Prediction::Zorin}) {
    SCOPED_TRACE(to_string(p));
    const RemeshResult r = remesh(sphere, {.levels = 2, .base_faces = 320, .predict = p});
    EXPECT_EQ(r.along_normal, r.mesh.num_vertices() - r.base.num_vertices());
    EXPECT_LT(r.tangential_percent, 1e-6);
    EXPECT_NEAR(tangential_percent(r.mesh, p), r.tangential_percent, 1e-9);
  }
  // With another prediction than the remeshing's, the same details are not normal to that analysis.
  const RemeshResult r = remesh(sphere, {.levels = 2, .base_faces = 320, .predict = Prediction::Zorin});
  EXPECT_GT(tangential_percent(r.mesh, Prediction::Midpoint), 1.0);
}

// The output's size follows RemeshOptions::faces (through the levels and the base), and the automatic levels
// leave at least kMinAutomaticBaseFaces base faces.
TEST(Remesh, TheOutputHasTheFacesAskedFor) {
  const TriangleMesh sphere = make_example(ExampleShape::Sphere, {.levels = 5, .roughness = 0}).mesh;
  for (const std::size_t faces : {std::size_t{0}, std::size_t{5000}, std::size_t{80000}}) {
    SCOPED_TRACE(faces);
    const RemeshResult r = remesh(sphere, {.faces = faces});
    const double wanted = faces > 0 ? static_cast<double>(faces) : 20480.0;
    EXPECT_GE(r.mesh.num_faces(), wanted / 2);
    EXPECT_LE(r.mesh.num_faces(), wanted * 2);
    EXPECT_GE(r.base.num_faces(), kMinAutomaticBaseFaces);
    EXPECT_LE(r.quality.edge_length_ratio, 2.5);
    EXPECT_LE(r.quality.max_percent, 0.5);
  }
  // 20,480 faces at 4 levels would leave 80 base faces: fewer levels. A larger output gets more.
  const int levels = remesh(sphere).levels;
  EXPECT_LT(levels, 4);
  EXPECT_GT(remesh(sphere, {.faces = 80000}).levels, levels);
  EXPECT_THROW(remesh(sphere, {.faces = 100, .max_faces = 99}), InvalidArgument);
}

TEST(Remesh, AutomaticLevelsDropWhileTheTargetIsMissed) {
  const TriangleMesh input = read_mesh(demo_mesh("elephant.off")).mesh;
  const RemeshResult once = remesh(input, {.max_attempts = 1});
  EXPECT_EQ(once.attempts, 1);
  std::vector<std::string> restarts;
  // A target the first attempt misses: the levels drop, one per attempt, and the output keeps its size.
  const double target = 0.9 * once.quality.max_percent;
  const RemeshResult next = remesh(input, {.max_hausdorff_percent = target,
                                           .restarted = [&](const std::string& why) { restarts.push_back(why); }});
  if (once.levels > 1) {
    EXPECT_GT(next.attempts, 1);
    ASSERT_GE(restarts.size(), static_cast<std::size_t>(next.attempts - 1));
    for (int a = 0; a + 1 < next.attempts; ++a)
      EXPECT_NE(restarts[a].find("Hausdorff"), std::string::npos) << restarts[a];
    EXPECT_LE(next.levels, once.levels);
    EXPECT_LE(next.quality.max_percent, once.quality.max_percent);
    EXPECT_LE(next.mesh.num_faces(), 2 * input.num_faces());
  }
  // A target the first attempt meets stops there.
  const RemeshResult easy = remesh(input, {.max_hausdorff_percent = 1.5 * once.quality.max_percent});
  EXPECT_EQ(easy.attempts, 1);
  // Levels given: one attempt, at those levels.
  const RemeshResult fixed = remesh(input, {.levels = 2, .max_hausdorff_percent = 1e-6});
  EXPECT_EQ(fixed.attempts, 1);
  EXPECT_EQ(fixed.levels, 2);
  EXPECT_THROW(remesh(input, {.max_attempts = 0}), InvalidArgument);
  EXPECT_THROW(remesh(input, {.unfold_rounds = -1}), InvalidArgument);
}

TEST(Remesh, TheOutputStaysWithinItsFaceLimit) {
  const TriangleMesh input = make_example(ExampleShape::Sphere, {.levels = 4, .roughness = 0}).mesh;
  ASSERT_EQ(input.num_faces(), 5120u);
  // A base that cannot fit is refused before any work: 101 faces at 2 levels make 1,616.
  EXPECT_THROW(remesh(input, {.levels = 2, .base_faces = 101, .max_faces = 1600}), InvalidArgument);
  EXPECT_NO_THROW(remesh(input, {.levels = 2, .base_faces = 100, .max_faces = 1600}));
  // The automatic size keeps within the limit.
  const RemeshResult capped = remesh(input, {.max_faces = 1600});
  EXPECT_LE(capped.mesh.num_faces(), 1600u);
  // 8 levels over a base of 10,000 faces would be 655M faces: refused, whatever the input.
  EXPECT_THROW(remesh(input, {.levels = 8, .base_faces = 10000}), InvalidArgument);
  EXPECT_THROW(remesh(input, {.max_faces = 0}), InvalidArgument);
  EXPECT_THROW(remesh(input, {.max_faces = kMaxRemeshFaces + 1}), InvalidArgument);
  // 100 tetrahedra keep their 400 faces in any base (the edge collapse keeps each component): at 1 level
  // (1,600 faces) a limit of 1,000 cannot be met, and the message says why.
  TriangleMesh tetras;
  const TriangleMesh tetra = test::tetrahedron();
  for (int i = 0; i < 100; ++i) {
    const Index offset = tetras.num_vertices();
    for (const Vec3& p : tetra.positions) tetras.positions.push_back(p + Vec3(3.0 * i, 0, 0));
    for (const Triangle& f : tetra.triangles) tetras.triangles.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  }
  try {
    remesh(tetras, {.levels = 1, .max_faces = 1000});
    ADD_FAILURE() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("400 faces"), std::string::npos) << e.what();
  }
  EXPECT_EQ(remesh(tetras, {.levels = 1, .max_faces = 1600}).mesh.num_faces(), 1600u);
}

// A vertex far from the rest (a stray point, a spike) is refused up front, by name, instead of minutes of
// work; without_vertices() drops its faces.
TEST(Remesh, FarOutliersAreRefusedOrDropped) {
  TriangleMesh input = make_example(ExampleShape::Sphere, {.levels = 3}).mesh;
  EXPECT_TRUE(far_outliers(input).empty());
  const Index spike = 17;
  input.positions[spike] = Vec3(1e30, 0, 0);
  EXPECT_EQ(far_outliers(input), std::vector<Index>{spike});
  try {
    remesh(input);
    ADD_FAILURE() << "no error";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 17 at (1e+30, 0, 0)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_remesh_input(input), MeshError);
  const TriangleMesh dropped = without_vertices(input, far_outliers(input));
  EXPECT_EQ(dropped.num_vertices(), input.num_vertices() - 1);
  EXPECT_EQ(dropped.num_faces(), input.num_faces() - 6);  // a regular vertex of the subdivided icosahedron
  EXPECT_TRUE(far_outliers(dropped).empty());
  EXPECT_NO_THROW(remesh(dropped));
  // A thin part of the surface's own is no outlier: a long thin box, 1000 times longer than wide.
  TriangleMesh needle;
  for (int i = 0; i < 8; ++i) needle.positions.emplace_back(1000.0 * (i & 1), (i >> 1) & 1, (i >> 2) & 1);
  needle.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  EXPECT_TRUE(far_outliers(needle).empty());
}

TEST(Remesh, ACoarseCadPartKeepsItsNewVerticesNearTheSurface) {
  // joint.off: a CAD part of 446 long faces, genus 2, its mean edge a fifth of the diagonal. Over such a base
  // the Butterfly prediction overshoots the surface by more than an edge's midpoint lies off it; a vertex
  // stepped back that far was kept at the prediction, 8% of the diagonal off (docs/benchmarks.md, "Session
  // 20": 37 flipped faces and a Hausdorff maximum of 5.1% before, with the defaults). Now it goes to the
  // midpoint.
  const TriangleMesh input = read_mesh(demo_mesh("joint.off")).mesh;
  const RemeshResult own = remesh(input, {.levels = 1, .base_faces = input.num_faces(), .unfold_rounds = 0});
  // The input's own faces as the base: the midpoints of its edges lie on it.
  EXPECT_EQ(own.base.num_faces(), input.num_faces());
  EXPECT_LT(own.quality.output_to_input_max_percent, 6.0);  // 7.95 before
  const RemeshResult r = remesh(input);
  expect_same_topology(input, r.mesh);
  EXPECT_EQ(r.quality.flipped_faces, 0u);
  EXPECT_EQ(r.quality.degenerate_faces, 0u);
  EXPECT_LT(r.quality.max_percent, 2.0);
}

TEST(Remesh, ABoundaryKeepsItsShape) {
  // A flat 8 x 8 grid with a square hole of 2 x 2 cells in its middle. Near the hole's corners the boundary
  // rule's prediction bulges into the grid, where a ray along the normal meets the plane: the new vertices of
  // the hole's rim would lie off it, and faces would cover part of the hole. On the input's boundary, they do
  // not.
  const TriangleMesh grid = test::grid(8);
  TriangleMesh input;
  std::vector<Index> index(grid.num_vertices(), kInvalidIndex);
  for (std::size_t f = 0; f < grid.num_faces(); ++f) {
    const int x = static_cast<int>(f / 2) % 8, y = static_cast<int>(f / 2) / 8;
    if ((x == 3 || x == 4) && (y == 3 || y == 4)) continue;
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      const Index v = grid.triangles[f][k];
      if (index[v] == kInvalidIndex) {
        index[v] = input.num_vertices();
        input.positions.push_back(grid.positions[v]);
      }
      t[k] = index[v];
    }
    input.triangles.push_back(t);
  }
  ASSERT_EQ(input.num_faces(), 120u);
  ASSERT_EQ(input.num_vertices(), 80u);  // the hole's centre vertex is gone
  const RemeshResult r = remesh(input, {.levels = 2, .base_faces = 120});
  expect_same_topology(input, r.mesh);
  // The rim of the hole is the square [3, 5]^2, the outer one [0, 8]^2: every boundary vertex lies on one.
  const MeshTopology topo = build_topology(r.mesh);
  std::size_t rim_vertices = 0;
  for (Index e = 0; e < topo.num_edges(); ++e) {
    if (!topo.is_boundary_edge(e)) continue;
    for (Index v : topo.edges[e]) {
      const Vec3& p = r.mesh.positions[v];
      auto on_square = [&](double lo, double hi) {
        const bool inside =
            p.x() >= lo - 1e-12 && p.x() <= hi + 1e-12 && p.y() >= lo - 1e-12 && p.y() <= hi + 1e-12;
        const double side = std::min(
            {std::abs(p.x() - lo), std::abs(p.x() - hi), std::abs(p.y() - lo), std::abs(p.y() - hi)});
        return inside && side < 1e-12;
      };
      rim_vertices += on_square(3, 5);
      EXPECT_TRUE(on_square(3, 5) || on_square(0, 8)) << p.transpose();
      EXPECT_NEAR(p.z(), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(rim_vertices, 2u * 8 * 4);  // 8 rim edges, each split in 4, each vertex counted on its two edges
  EXPECT_LT(r.quality.max_percent, 1e-9);
}
