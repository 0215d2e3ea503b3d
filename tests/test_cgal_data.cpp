// Real meshes: CGAL's demo data, fetched by the fetch_cgal_data test fixture (scripts/fetch-cgal-data.sh).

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
