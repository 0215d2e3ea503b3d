// Real meshes: CGAL's demo data, fetched by the fetch_cgal_data test fixture (scripts/fetch-cgal-data.sh).

#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/validation.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/wait.h>

namespace fs = std::filesystem;
using namespace rugosa;

namespace {

fs::path data_dir() {
  const char* env = std::getenv("RUGOSA_CGAL_DATA");
  return fs::path(env ? env : RUGOSA_CGAL_DATA) / "meshes";
}

fs::path mesh_path(const std::string& name) {
  const fs::path p = data_dir() / name;
  if (!fs::exists(p)) ADD_FAILURE() << p << " missing: run scripts/fetch-cgal-data.sh";
  return p;
}

// The counts an OFF header declares.
std::pair<std::size_t, std::size_t> off_header_counts(const fs::path& p) {
  std::ifstream in(p);
  std::string kw;
  std::size_t v = 0, f = 0;
  in >> kw >> v >> f;
  return {v, f};
}

}  // namespace

TEST(CgalData, ReadsTheDemoMeshesWithTheirHeaderCounts) {
  struct Expect {
    const char* name;
    long genus;
  };
  // elephant: V - E + F = 2775 - 8337 + 5558 = -4, so genus 3; subdividing it keeps the genus.
  for (const Expect& e : {Expect{"elephant.off", 3}, Expect{"armadillo.off", 0}, Expect{"bunny00.off", 0},
                          Expect{"refined_elephant.off", 3}, Expect{"geosphere.off", 0}}) {
    const fs::path p = mesh_path(e.name);
    if (!fs::exists(p)) continue;
    const auto [nv, nf] = off_header_counts(p);
    const MeshFile f = read_mesh(p);
    EXPECT_EQ(f.mesh.num_vertices(), nv) << e.name;
    EXPECT_EQ(f.mesh.num_faces(), nf) << e.name;
    const ValidationReport r = validate(f.mesh);
    EXPECT_TRUE(r.manifold()) << e.name << ": " << r.first_problem;
    EXPECT_EQ(r.genus, e.genus) << e.name;
  }
}

TEST(CgalData, ReadsPlyAndStlFromTheWild) {
  for (const char* name : {"sphere.ply", "colored_tetra.ply", "sphere.stl", "pig.stl"}) {
    const fs::path p = mesh_path(name);
    if (!fs::exists(p)) continue;
    const MeshFile f = read_mesh(p, {.triangulate = true});
    EXPECT_GT(f.mesh.num_faces(), 0u) << name;
    EXPECT_EQ(validate(f.mesh).out_of_range_indices, 0u) << name;
  }
  const fs::path cloud = mesh_path("b9.ply");  // a VCG point cloud: 22300 vertices, "element face 0"
  if (fs::exists(cloud)) {
    const MeshFile f = read_mesh(cloud);
    EXPECT_EQ(f.mesh.num_vertices(), 22300u);
    EXPECT_EQ(f.mesh.num_faces(), 0u);
    EXPECT_EQ(f.precision, Precision::Float32);
  }
}

TEST(CgalData, ArmadilloRoundTripOffPlyObjStlOff) {
  const fs::path src = mesh_path("armadillo.off");
  if (!fs::exists(src)) return;
  const fs::path dir = fs::temp_directory_path() / ("rugosa_armadillo_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path prev = src;
  for (const char* next : {"a.ply", "a.obj", "a.stl", "a.off"}) {
    const std::string cmd = std::string("\"") + RUGOSA_CLI + "\" convert \"" + prev.string() + "\" -o \"" +
                            (dir / next).string() + "\"";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    prev = dir / next;
  }
  const TriangleMesh a = read_mesh(src).mesh, b = read_mesh(prev).mesh;
  ASSERT_EQ(a.num_faces(), b.num_faces());
  EXPECT_EQ(a.num_vertices(), b.num_vertices());
  double worst = 0.0;
  for (Index f = 0; f < a.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = a.positions[a.triangles[f][k]];
      const Vec3& q = b.positions[b.triangles[f][k]];
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(p[c] - q[c]) / std::max(std::abs(p[c]), 1e-30));
    }
  EXPECT_LE(worst, 1e-6);
  fs::remove_all(dir);
}

TEST(CgalData, HierarchyLevelsOfTheDemoMeshes) {
  struct Expect {
    const char* name;
    int levels;
    std::vector<std::size_t> faces;  // per level, base first
  };
  for (const Expect& e : {Expect{"refined_elephant.off", 2, {5558, 22232, 88928}}, Expect{"geosphere.off", 2, {20, 80, 320}},
                          Expect{"elephant.off", 0, {5558}}, Expect{"armadillo.off", 0, {52000}},
                          Expect{"bunny00.off", 0, {75408}}}) {
    const fs::path p = mesh_path(e.name);
    if (!fs::exists(p)) continue;
    const TriangleMesh m = read_mesh(p).mesh;
    const SubdivisionHierarchy h = recover_hierarchy(m);
    EXPECT_EQ(h.depth(), e.levels) << e.name << ": " << h.stop_reason;
    EXPECT_FALSE(h.stop_reason.empty()) << e.name;
    std::vector<std::size_t> faces;
    for (const auto& level : h.levels) faces.push_back(level.triangles.size());
    EXPECT_EQ(faces, e.faces) << e.name;
  }
}

TEST(CgalData, RefinedElephantCoarsensToTheElephantsConnectivity) {
  // refined_elephant.off is elephant.off subdivided twice by an approximating scheme (Loop): even vertices
  // moved a little, so level 0 matches elephant.off through nearest vertices, face for face.
  const fs::path fine = mesh_path("refined_elephant.off"), coarse = mesh_path("elephant.off");
  if (!fs::exists(fine) || !fs::exists(coarse)) return;
  const TriangleMesh f = read_mesh(fine).mesh, e = read_mesh(coarse).mesh;
  const SubdivisionHierarchy h = recover_hierarchy(f);
  ASSERT_EQ(h.depth(), 2);
  const TriangleMesh base = level_mesh(h, f, 0);
  ASSERT_EQ(base.num_vertices(), e.num_vertices());
  std::vector<Index> nearest(base.num_vertices());
  std::vector<bool> used(e.num_vertices(), false);
  for (Index v = 0; v < base.num_vertices(); ++v) {
    double best = 1e300;
    for (Index w = 0; w < e.num_vertices(); ++w) {
      const double d = (base.positions[v] - e.positions[w]).squaredNorm();
      if (d < best) best = d, nearest[v] = w;
    }
    EXPECT_FALSE(used[nearest[v]]) << "two base vertices near elephant vertex " << nearest[v];
    used[nearest[v]] = true;
  }
  auto normalised = [](Triangle t) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::vector<Triangle> a, b;
  for (Triangle t : base.triangles) a.push_back(normalised({nearest[t[0]], nearest[t[1]], nearest[t[2]]}));
  for (const Triangle& t : e.triangles) b.push_back(normalised(t));
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);
}
