// Hierarchy recovery on meshes subdivided by other libraries: CGAL's Subdivision_method_3 (Loop) and
// OpenMesh's uniform subdividers (Loop, modified Butterfly), from CGAL's demo meshes, then shuffled.

#include "test_helpers.hpp"

#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/validation.hpp>

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>
#include <OpenMesh/Tools/Subdivider/Uniform/ModifiedButterFlyT.hh>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <numeric>
#include <random>

namespace fs = std::filesystem;
using namespace rugosa;

namespace {

fs::path mesh_path(const std::string& name) {
  const char* env = std::getenv("RUGOSA_CGAL_DATA");
  const fs::path p = fs::path(env ? env : RUGOSA_CGAL_DATA) / "meshes" / name;
  if (!fs::exists(p)) ADD_FAILURE() << p << " missing: run scripts/fetch-cgal-data.sh";
  return p;
}


using CgalMesh = CGAL::Surface_mesh<CGAL::Simple_cartesian<double>::Point_3>;

TriangleMesh from_cgal(const CgalMesh& sm) {
  TriangleMesh m;
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    m.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    Triangle t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = static_cast<Index>(v.idx());
    m.triangles.push_back(t);
  }
  return m;
}

using OmMesh = OpenMesh::TriMesh_ArrayKernelT<>;
struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMeshD = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

template <typename Mesh>
TriangleMesh from_openmesh(const Mesh& om) {
  TriangleMesh m;
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    m.positions.emplace_back(p[0], p[1], p[2]);
  }
  for (auto f : om.faces()) {
    Triangle t;
    int k = 0;
    for (auto v : om.fv_range(f)) t[k++] = static_cast<Index>(v.idx());
    m.triangles.push_back(t);
  }
  return m;
}

void expect_levels(const TriangleMesh& fine, int levels, std::size_t base_faces, const std::string& what) {
  ASSERT_TRUE(validate(fine).manifold()) << what;
  for (unsigned seed : {1u, 2u}) {
    const SubdivisionHierarchy h = recover_hierarchy(shuffled(fine, seed));
    EXPECT_EQ(h.depth(), levels) << what << ": " << h.stop_reason;
    if (h.depth() == levels) EXPECT_EQ(h.levels[0].triangles.size(), base_faces) << what;
  }
}

}  // namespace

TEST(PeerSubdivision, CgalLoopOnDemoMeshes) {
  for (const auto& [name, steps] : {std::pair{"elephant.off", 2}, std::pair{"bunny00.off", 1}}) {
    const fs::path p = mesh_path(name);
    if (!fs::exists(p)) continue;
    CgalMesh sm;
    ASSERT_TRUE(CGAL::IO::read_polygon_mesh(p.string(), sm)) << name;
    const std::size_t base = sm.number_of_faces();
    CGAL::Subdivision_method_3::Loop_subdivision(sm, CGAL::parameters::number_of_iterations(steps));
    expect_levels(from_cgal(sm), steps, base, std::string("CGAL Loop ") + name);
  }
}

TEST(PeerSubdivision, OpenMeshLoopAndModifiedButterfly) {
  for (const auto& [name, steps] : {std::pair{"elephant.off", 2}, std::pair{"armadillo.off", 1}}) {
    const fs::path p = mesh_path(name);
    if (!fs::exists(p)) continue;
    for (int scheme = 0; scheme < 2; ++scheme) {
      OmMesh om;
      ASSERT_TRUE(OpenMesh::IO::read_mesh(om, p.string())) << name;
      const std::size_t base = om.n_faces();
      if (scheme == 0) {
        OpenMesh::Subdivider::Uniform::LoopT<OmMesh> loop;
        loop.attach(om);
        loop(steps);
        loop.detach();
      } else {
        OpenMesh::Subdivider::Uniform::ModifiedButterflyT<OmMesh> butterfly;
        butterfly.attach(om);
        butterfly(steps);
        butterfly.detach();
      }
      expect_levels(from_openmesh(om), steps, base,
                    std::string(scheme == 0 ? "OpenMesh Loop " : "OpenMesh modified Butterfly ") + name);
    }
  }
}

TEST(PeerSubdivision, ZorinAnalysisOfOpenMeshModifiedButterflyGivesZeroDetails) {
  // An independent check of the Zorin stencils: OpenMesh's modified Butterfly (Zorin et al. 1996, 8-point
  // regular mask, 1-ring masks at extraordinary vertices, mean of both when both ends are extraordinary) on a
  // closed mesh with many valences; analysing its output with rugosa's Zorin prediction leaves no detail.
  const fs::path p = mesh_path("elephant.off");
  if (!fs::exists(p)) return;
  OmMeshD om;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(om, p.string()));
  OpenMesh::Subdivider::Uniform::ModifiedButterflyT<OmMeshD> butterfly;
  butterfly.attach(om);
  butterfly(2);
  butterfly.detach();
  const TriangleMesh fine = shuffled(from_openmesh(om), 3);
  const SubdivisionHierarchy h = recover_hierarchy(fine);
  ASSERT_EQ(h.depth(), 2) << h.stop_reason;
  const double diag = bounding_box(fine).diagonal();
  for (Prediction pred : {Prediction::Zorin, Prediction::Butterfly}) {
    const WaveletDecomposition d = analyze(h, fine, {.predict = pred});
    double worst = 0;
    for (const auto& level : d.coefficients)
      for (const Vec3& c : level) worst = std::max(worst, c.norm());
    if (pred == Prediction::Zorin)
      EXPECT_LT(worst, 1e-12 * diag);
    else
      EXPECT_GT(worst, 1e-6 * diag);  // the classical stencil differs at extraordinary vertices
  }
}
