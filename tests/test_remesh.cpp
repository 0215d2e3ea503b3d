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
  EXPECT_THROW(remesh(test::tetrahedron(), {.levels = 0}), InvalidArgument);
  EXPECT_THROW(remesh(TriangleMesh{}), MeshError);
  TriangleMesh fin = test::tetrahedron();  // a fourth face on edge (0, 1): non-manifold
  fin.positions.push_back(Vec3(0.3, -1, 0.2));
  fin.triangles.push_back({0, 1, 4});
  EXPECT_THROW(remesh(fin), MeshError);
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
      remesh(scaled(s), {.levels = 1});
      ADD_FAILURE() << s << ": no error";
    } catch (const MeshError& e) {
      EXPECT_NE(std::string(e.what()).find("remeshing needs it between 6.2e-61 and 1.6e+60 (scale the mesh)"),
                std::string::npos)
          << e.what();
    }
  }
  const RemeshResult unit = remesh(cube, {.levels = 1}), large = remesh(scaled(1e50), {.levels = 1});
  ASSERT_EQ(large.mesh.triangles, unit.mesh.triangles);
  for (Index v = 0; v < unit.mesh.num_vertices(); ++v)
    EXPECT_LE((large.mesh.positions[v] / 1e50 - unit.mesh.positions[v]).norm(), 1e-9) << v;
  // At 1e20 CGAL's ray-triangle test, in plain doubles, failed with "assertion violation" (an internal error
  // for the user); such a ray now counts as no hit, and the vertex goes to the closest point.
  const RemeshResult r = remesh(scaled(1e20), {.levels = 4});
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

TEST(Remesh, CgalDemoMeshesKeepTopologyAndStayClose) {
  struct Case {
    const char* name;
    int levels;
    std::size_t base_faces;
  };
  // ChineseDragon-10kv has two boundary loops; elephant has genus 3. Both need the automatic base to grow (their
  // thin parts); 3 levels keep the elephant short and give the same maximum as 4 (docs/benchmarks.md). The
  // dragon runs at the 4 levels, where faces over its thinnest parts flip until the unfolding rounds
  // keep the input there. On armadillo the base repair flips and splits edges (which must keep the surface closed).
  for (const Case c : {Case{"elephant.off", 3, 0}, Case{"ChineseDragon-10kv.off", 4, 0}, Case{"bunny00.off", 4, 1200},
                       Case{"armadillo.off", 3, 3248}}) {
    SCOPED_TRACE(c.name);
    const TriangleMesh input = read_mesh(demo_mesh(c.name)).mesh;
    const RemeshResult r = remesh(input, {.levels = c.levels, .base_faces = c.base_faces});
    EXPECT_EQ(recover_hierarchy(r.mesh).depth(), c.levels);
    EXPECT_EQ(r.mesh.num_faces(), r.base.num_faces() << (2 * c.levels));
    expect_same_topology(input, r.mesh);
    // The targets, which the automatic base pursues; a given (here small) base is kept as it is.
    EXPECT_LE(r.quality.max_percent, c.base_faces == 0 ? 0.5 : 1.0);
    EXPECT_LT(r.quality.rms_percent, 0.1);
    // The issue asks for no flipped or degenerate face.
    EXPECT_EQ(r.quality.flipped_faces, 0u);
    EXPECT_EQ(r.quality.degenerate_faces, 0u);
    if (std::string(c.name) == "ChineseDragon-10kv.off") {
      // A round's result is kept only when it has fewer flipped faces than the one before, and rounds run only
      // while faces are flipped: so the first remeshing had some (docs/benchmarks.md), and a round removed them.
      EXPECT_GT(r.unfolded, 0);
    } else {
      EXPECT_EQ(r.unfolded, 0);  // nothing flipped: no round ran
    }
    if (c.base_faces == 0) {
      EXPECT_GT(r.attempts, 1) << "the first base (faces / 16) is too coarse for this mesh";
      EXPECT_GT(r.base.num_faces(), input.num_faces() / 16);
    } else {
      EXPECT_EQ(r.attempts, 1);  // a given base size is kept
    }
  }
}

TEST(Remesh, AutomaticBaseGrowsOnlyUntilTheTargetIsMet) {
  const TriangleMesh input = read_mesh(demo_mesh("elephant.off")).mesh;
  const RemeshResult once = remesh(input, {.levels = 2, .max_attempts = 1});
  EXPECT_EQ(once.attempts, 1);
  std::vector<std::string> restarts;
  const RemeshResult grown =
      remesh(input, {.levels = 2, .restarted = [&](const std::string& why) { restarts.push_back(why); }});
  EXPECT_GT(grown.attempts, 1);
  // Each new attempt is announced, with why (unfolding rounds too, after them).
  ASSERT_GE(restarts.size(), static_cast<std::size_t>(grown.attempts - 1));
  for (int a = 0; a + 1 < grown.attempts; ++a) EXPECT_NE(restarts[a].find("Hausdorff"), std::string::npos) << restarts[a];
  EXPECT_LT(grown.quality.max_percent, once.quality.max_percent);
  // A target the first attempt meets stops there.
  const RemeshResult easy = remesh(input, {.levels = 2, .max_hausdorff_percent = 1.5 * once.quality.max_percent});
  EXPECT_EQ(easy.attempts, 1);
  EXPECT_EQ(easy.base.num_faces(), once.base.num_faces());
  EXPECT_THROW(remesh(input, {.max_attempts = 0}), InvalidArgument);
  EXPECT_THROW(remesh(input, {.unfold_rounds = -1}), InvalidArgument);
}

TEST(Remesh, TheOutputStaysWithinItsFaceLimit) {
  // A subdivided sphere of 5,120 faces: the automatic base would be 320 faces, 5,120 output faces at 2 levels.
  const TriangleMesh input = make_example(ExampleShape::Sphere, {.levels = 4}).mesh;
  ASSERT_EQ(input.num_faces(), 5120u);
  const RemeshResult free = remesh(input, {.levels = 2, .max_attempts = 1});
  EXPECT_EQ(free.base.num_faces(), 320u);
  // With a limit of 1,600 faces the base starts at 100 * 4 / 5 = 80 faces (decimated to at most that), and no
  // attempt or round grows it past 100.
  const RemeshResult capped = remesh(input, {.levels = 2, .max_faces = 1600});
  EXPECT_LE(capped.base.num_faces(), 100u);
  EXPECT_LE(capped.mesh.num_faces(), 1600u);
  EXPECT_EQ(capped.mesh.num_faces(), 16 * capped.base.num_faces());
  // A base that cannot fit is refused before any work: 101 faces make 1,616.
  EXPECT_THROW(remesh(input, {.levels = 2, .base_faces = 101, .max_faces = 1600}), InvalidArgument);
  EXPECT_NO_THROW(remesh(input, {.levels = 2, .base_faces = 100, .max_faces = 1600}));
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
  EXPECT_LT(r.quality.max_percent, 4.5);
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
