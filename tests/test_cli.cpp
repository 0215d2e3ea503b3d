// The command-line tool as a user meets it: exit codes, one-line messages, no partial output.

#include "test_helpers.hpp"

#include <rugosa/compare.hpp>
#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/io.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <set>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct CliResult {
  int code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rugosa_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A regular tetrahedron as an OFF file: a valid mesh with no subdivision level.
  fs::path tetrahedron_file() {
    const fs::path p = dir_ / "tetra.off";
    std::ofstream(p) << "OFF\n4 4 0\n1 1 1\n1 -1 -1\n-1 1 -1\n-1 -1 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";
    return p;
  }

  CliResult run(const std::string& args) {
    const std::string cmd = std::string("\"") + RUGOSA_CLI + "\" " + args + " > \"" + (dir_ / "stdout").string() +
                            "\" 2> \"" + (dir_ / "stderr").string() + "\"";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }
  fs::path dir_;
};

const fs::path kBad = fs::path(RUGOSA_TEST_DIR) / "bad";

// What the CLI adds to a message about a mesh that `rugosa repair` can make manifold.
std::string repair_hint(const std::string& message, const fs::path& file) {
  return message.rfind("not a manifold triangle mesh: ", 0) == 0 && message.find("non-finite") == std::string::npos
             ? "; `rugosa repair " + file.string() + " -o FIXED.ply` can fix it"
             : "";
}

}  // namespace

TEST_F(Cli, BadCorpusGivesExitTwoOneLineAndNoOutput) {
  const std::pair<const char*, const char*> cases[] = {
      {"empty.off", "empty file"},
      {"truncated.off", "line 10: face 1 lists fewer than 3 vertex indices"},
      {"wrong_counts.off", "line 9: unexpected content after the 2 faces the header declares"},
      {"garbage.off", "line 2: expected the vertex count (a non-negative integer), found '....A...'"},
      {"garbage.ply", "line 3: unknown header keyword '....'"},
      {"nan.off", "line 4: vertex 1 has a non-finite coordinate"},
      {"index_out_of_range.off", "line 6: face 0 uses vertex 7 but there are 3 vertices"},
      {"index_out_of_range.obj", "line 4: vertex index 9 is out of range (3 vertices in the file)"},
      {"huge_count.off", "line 2: header declares 4000000000 vertices but only 7 bytes follow"},
      {"huge_claim.off", "line 2: header declares 100000000 vertices but only 27 bytes follow"},
      {"quads.off", "line 7: face has 4 vertices; rugosa needs triangles (--triangulate splits polygons into triangles)"},
      {"cut_short.ply", "byte 230: unexpected end of file in face 1 of 2 (binary PLY cut short)"},
      {"wrong_size.stl", "byte 80: binary STL declares 3 triangles (234 bytes) but the file has 184 bytes"},
      {"broken.stl", "line 7: expected 'endloop', found 'endfacet'"},
      {"wrong_keyword.off", "line 1: expected the OFF keyword, found 'OFX'"},
      {"nonmanifold_edge.off", "not a manifold triangle mesh: edge (0, 1) is shared by 3 faces"},
      {"nonmanifold_vertex.off", "not a manifold triangle mesh: vertex 0 joins separate fans of faces"},
  };
  std::size_t checked = 0;
  for (const auto& [file, message] : cases) {
    const fs::path in = kBad / file;
    ASSERT_TRUE(fs::exists(in)) << in;
    for (const char* ext : {"ply", "off"}) {
      const fs::path out = dir_ / "out" / (std::string("result.") + ext);
      const CliResult r = run("convert \"" + in.string() + "\" -o \"" + out.string() + "\"");
      EXPECT_EQ(r.code, 2) << file;
      EXPECT_EQ(r.err, "rugosa: error: " + in.string() + ": " + message + repair_hint(message, in) + "\n") << file;
      EXPECT_TRUE(r.out.empty()) << file;
      EXPECT_TRUE(fs::is_empty(dir_ / "out")) << file << ": output left behind";
    }
    ++checked;
  }
  // Every file of the corpus is listed above.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(kBad)) files += e.path().filename() != "README.md";
  EXPECT_EQ(files, checked);
}

// remesh and segment --remesh check the mesh once, before remeshing, with the same message.
TEST_F(Cli, RemeshRefusesNonManifoldMeshesWithTheConvertMessage) {
  const std::pair<const char*, const char*> cases[] = {
      {"nonmanifold_edge.off", "not a manifold triangle mesh: edge (0, 1) is shared by 3 faces"},
      {"nonmanifold_vertex.off", "not a manifold triangle mesh: vertex 0 joins separate fans of faces"},
  };
  for (const auto& [file, message] : cases) {
    const fs::path in = kBad / file, out = dir_ / "remeshed.ply", folder = dir_ / "segmented";
    for (const std::string& command : {"remesh \"" + in.string() + "\" -o \"" + out.string() + "\"",
                                       "segment --remesh \"" + in.string() + "\" -o \"" + folder.string() + "\""}) {
      const CliResult r = run(command);
      EXPECT_EQ(r.code, 2) << command;
      EXPECT_EQ(r.err, "rugosa: error: " + in.string() + ": " + message + repair_hint(message, in) + "\n") << command;
      EXPECT_FALSE(fs::exists(out)) << command;
      EXPECT_FALSE(fs::exists(folder)) << command;
    }
  }
}

// segment leaves the manifold check to the library (on its hierarchy recovery's half-edges): same message.
TEST_F(Cli, SegmentRefusesNonManifoldMeshesWithTheConvertMessage) {
  const std::pair<const char*, const char*> cases[] = {
      {"nonmanifold_edge.off", "not a manifold triangle mesh: edge (0, 1) is shared by 3 faces"},
      {"nonmanifold_vertex.off", "not a manifold triangle mesh: vertex 0 joins separate fans of faces"},
  };
  for (const auto& [file, message] : cases) {
    const fs::path in = kBad / file, out = dir_ / "segmented";
    const CliResult r = run("segment \"" + in.string() + "\" -o \"" + out.string() + "\"");
    EXPECT_EQ(r.code, 2) << file;
    EXPECT_EQ(r.err, "rugosa: error: " + in.string() + ": " + message + repair_hint(message, in) + "\n") << file;
    EXPECT_FALSE(fs::exists(out)) << file;
  }
}

TEST_F(Cli, InfoStillDescribesNonManifoldMeshes) {
  const CliResult r = run("info --json \"" + (kBad / "nonmanifold_edge.off").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["manifold"], false);
  EXPECT_EQ(j["problems"]["nonmanifold_edges"], 1);
  EXPECT_EQ(j["faces"], 3);
}

TEST_F(Cli, ExampleThenInfoJson) {
  const fs::path mesh = dir_ / "torus.ply";
  CliResult r = run("example torus --levels 2 --seed 4 -o \"" + mesh.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto truth = rugosa::read_labels(dir_ / "torus.truth.seg");
  EXPECT_EQ(truth.size(), 64u * 16u);
  r = run("info --json \"" + mesh.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vertices"], 32 * 16);
  EXPECT_EQ(j["faces"], 64 * 16);
  EXPECT_EQ(j["edges"], 96 * 16);  // E = V + F on a torus (genus 1)
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_loops"], 0);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_GT(j["mean_edge_length"].get<double>(), 0.0);
  EXPECT_EQ(j["bbox"]["min"].size(), 3u);
}

TEST_F(Cli, ConvertRoundTripThroughAllFormats) {
  const fs::path a = dir_ / "a.off";
  ASSERT_EQ(run("example patch --levels 3 -o \"" + a.string() + "\"").code, 0);
  const std::string chain[] = {"b.ply", "c.obj", "d.stl", "e.off"};
  fs::path prev = a;
  for (const std::string& next : chain) {
    const CliResult r = run("convert \"" + prev.string() + "\" -o \"" + (dir_ / next).string() + "\"");
    ASSERT_EQ(r.code, 0) << next << ": " << r.err;
    prev = dir_ / next;
  }
  const auto first = rugosa::read_mesh(a).mesh, last = rugosa::read_mesh(prev).mesh;
  ASSERT_EQ(first.num_faces(), last.num_faces());
  ASSERT_EQ(first.num_vertices(), last.num_vertices());
  for (rugosa::Index f = 0; f < first.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto& p = first.positions[first.triangles[f][k]];
      const auto& q = last.positions[last.triangles[f][k]];
      EXPECT_LE((p - q).norm(), 1e-6 * std::max(1.0, p.norm()));
    }
}

TEST_F(Cli, ConvertShuffleChangesTheOrderOnly) {
  const fs::path a = dir_ / "a.ply", b = dir_ / "b.off", c = dir_ / "c.off";
  ASSERT_EQ(run("example torus --levels 3 -o \"" + a.string() + "\"").code, 0);
  for (const fs::path& out : {b, c}) {
    const CliResult r = run("convert \"" + a.string() + "\" --shuffle 9 -o \"" + out.string() + "\"");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes(b), bytes(c));  // the seed decides the order
  // The same faces as position triples, in another order.
  const auto ma = rugosa::read_mesh(a).mesh, mb = rugosa::read_mesh(b).mesh;
  EXPECT_NE(ma.triangles, mb.triangles);
  EXPECT_NE(ma.positions, mb.positions);
  EXPECT_EQ(rugosa::test::face_set(ma), rugosa::test::face_set(mb));
  rugosa::TriangleMesh broken = ma;
  broken.triangles[0][0] = broken.num_vertices();
  EXPECT_THROW(rugosa::shuffled(broken, 1), rugosa::InvalidArgument);
  const auto levels_a = nlohmann::json::parse(run("info --json \"" + a.string() + "\"").out)["levels"];
  const auto levels_b = nlohmann::json::parse(run("info --json \"" + b.string() + "\"").out)["levels"];
  EXPECT_EQ(levels_a.size(), 4u);
  EXPECT_EQ(levels_a, levels_b);
}

TEST_F(Cli, InfoReportsSubdivisionLevels) {
  const fs::path mesh = dir_ / "sphere.off";
  ASSERT_EQ(run("example sphere --levels 3 -o \"" + mesh.string() + "\"").code, 0);
  CliResult r = run("info --json \"" + mesh.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["subdivision_levels"], 3);
  ASSERT_EQ(j["levels"].size(), 4u);
  // Icosahedron refined: V = 10 4^l + 2, E = 30 4^l, F = 20 4^l.
  for (int l = 0; l <= 3; ++l) {
    EXPECT_EQ(j["levels"][l]["level"], l);
    EXPECT_EQ(j["levels"][l]["vertices"], 10 * (1 << (2 * l)) + 2);
    EXPECT_EQ(j["levels"][l]["edges"], 30 * (1 << (2 * l)));
    EXPECT_EQ(j["levels"][l]["faces"], 20 * (1 << (2 * l)));
  }
  r = run("info --json --levels 1 \"" + mesh.string() + "\"");
  EXPECT_EQ(nlohmann::json::parse(r.out)["subdivision_levels"], 1);

  const fs::path tetra = tetrahedron_file();
  r = run("info \"" + tetra.string() + "\"");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("subdivision levels 0: vertices 0 and 1 are adjacent and both irregular (valences 3 and 3)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("`rugosa remesh " + tetra.string() + " -o OUT.ply`"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("`rugosa segment " + tetra.string() + " --remesh -o DIR`"), std::string::npos) << r.out;
}

// A mesh without faces has no levels, and nothing to remesh: no command suggests remeshing it.
TEST_F(Cli, AMeshWithoutFacesGetsNoRemeshHint) {
  const fs::path empty = dir_ / "empty.off";
  std::ofstream(empty) << "OFF\n0 0 0\n";
  CliResult r = run("info \"" + empty.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("subdivision levels 0: no faces\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("remesh"), std::string::npos) << r.out;
  for (const std::string command : {"coarsen --level 0", "roughness", "analyze", "segment"}) {
    const std::string name = command.substr(0, command.find(' '));
    const std::string out = (dir_ / "out" / name).string() + (name == "coarsen" ? ".ply" : "");
    r = run(command + " \"" + empty.string() + "\" -o \"" + out + "\"");
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_EQ(r.err, "rugosa: error: " + empty.string() + ": 0 subdivision levels: no faces\n") << command;
  }
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

// A semi-regular mesh whose vertices all sit at one point has no length scale for the measures: one line
// naming the file, and no output. The wavelet analysis alone still runs.
TEST_F(Cli, AMeshOfOnePointHasNoLengthScale) {
  rugosa::TriangleMesh m = rugosa::make_example(rugosa::ExampleShape::Sphere, {.levels = 2}).mesh;
  for (rugosa::Vec3& p : m.positions) p = rugosa::Vec3(1, 2, 3);
  const fs::path point = dir_ / "point.off";
  rugosa::write_mesh(point, m);
  for (const std::string command : {"roughness", "segment"}) {
    const CliResult r =
        run(command + " \"" + point.string() + "\" -o \"" + (dir_ / "out" / command).string() + "\"");
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_EQ(r.err, "rugosa: error: " + point.string() +
                         ": every edge has zero length (the vertices of each face coincide)\n")
        << command;
  }
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
  EXPECT_EQ(run("analyze \"" + point.string() + "\" -o \"" + (dir_ / "a").string() + "\"").code, 0);
}

// Counts of one say so: "1 face", not "1 faces".
TEST_F(Cli, ACountOfOneIsSingular) {
  const fs::path triangle = dir_ / "triangle.off";
  std::ofstream(triangle) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const CliResult r = run("segment \"" + triangle.string() + "\" --remesh --remesh-levels 1 -o \"" +
                          (dir_ / "out" / "s").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(": 1 level of its remeshing segmented into "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("labels on the original's 1 face in "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  1 level over a base of 1 face: 6 vertices, 4 faces (rugosa info finds 1 level)\n"),
            std::string::npos)
      << r.out;
  // A flat triangle: nothing rough on the absolute scale, and one region.
  EXPECT_NE(r.out.find("  level 0: 1 face, 2 clusters (nothing rough: no vertex above --rough-above 0.03), 1 region\n"),
            std::string::npos)
      << r.out;
  // A triangle split once: its base level has one face.
  const fs::path split = dir_ / "split.off";
  std::ofstream(split) << "OFF\n6 4 0\n0 0 0\n2 0 0\n0 2 0\n1 0 0\n1 1 0\n0 1 0\n"
                          "3 0 3 5\n3 3 1 4\n3 5 4 2\n3 3 4 5\n";
  const CliResult info = run("info \"" + split.string() + "\"");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("    level 0: 3 vertices, 3 edges, 1 face\n"), std::string::npos) << info.out;
  const CliResult coarse =
      run("coarsen \"" + split.string() + "\" --level 0 -o \"" + (dir_ / "out" / "b.off").string() + "\"");
  ASSERT_EQ(coarse.code, 0) << coarse.err;
  EXPECT_NE(coarse.out.find(": level 0 of 1, 3 vertices, 1 face\n"), std::string::npos) << coarse.out;
}

TEST_F(Cli, CoarsenWritesTheBaseAndRefusesFlatMeshes) {
  const fs::path mesh = dir_ / "torus.ply";
  ASSERT_EQ(run("example torus --levels 2 -o \"" + mesh.string() + "\"").code, 0);
  const fs::path base = dir_ / "out" / "base.off";
  CliResult r = run("coarsen \"" + mesh.string() + "\" --level 0 -o \"" + base.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto b = rugosa::read_mesh(base).mesh;
  EXPECT_EQ(b.num_vertices(), 32u);
  EXPECT_EQ(b.num_faces(), 64u);
  r = run("coarsen \"" + mesh.string() + "\" --level 3 -o \"" + (dir_ / "out" / "x.off").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + mesh.string() + ": --level 3 but the mesh has levels 0 to 2\n");
  const fs::path tetra = tetrahedron_file();
  r = run("coarsen \"" + tetra.string() + "\" --level 0 -o \"" + (dir_ / "out" / "y.off").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + tetra.string() +
                       ": 0 subdivision levels: vertices 0 and 1 are adjacent and both irregular (valences 3 and 3); "
                       "remesh it first (rugosa remesh " +
                       tetra.string() + " -o OUT.ply)\n");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "x.off"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "y.off"));
}

// A level count in lifting.json that the other files cannot hold is refused at once: before, 12 levels over
// the patch's 32 base faces had the whole 537-million-face hierarchy built first (tens of gigabytes).
TEST_F(Cli, SynthesizeRefusesALevelCountTheFilesCannotHold) {
  const fs::path mesh = dir_ / "patch.off", out = dir_ / "analysis";
  ASSERT_EQ(run("example patch --levels 2 -o \"" + mesh.string() + "\"").code, 0);
  ASSERT_EQ(run("analyze \"" + mesh.string() + "\" -o \"" + out.string() + "\"").code, 0);
  auto meta = nlohmann::json::parse(slurp(out / "lifting.json"));
  ASSERT_EQ(meta["levels"], 2);
  meta["levels"] = 12;
  std::ofstream(out / "lifting.json") << meta.dump();
  const fs::path back = dir_ / "back.off";
  const CliResult r = run("synthesize \"" + out.string() + "\" -o \"" + back.string() + "\"");
  EXPECT_EQ(r.code, 2);
  const std::string order = (out / "input-order.ply").string();
  EXPECT_EQ(r.err,
            "rugosa: error: " + order + ": " + std::to_string(fs::file_size(order)) +
                " bytes, too few for the 536870912 faces of 12 levels over the base's 32 (lifting.json)\n");
  EXPECT_FALSE(fs::exists(back));
}

TEST_F(Cli, AnalyzeSynthesizeRoundTripAndSummary) {
  const fs::path mesh = dir_ / "patch.off";
  ASSERT_EQ(run("example patch --levels 3 --seed 2 -o \"" + mesh.string() + "\"").code, 0);
  const auto input = rugosa::read_mesh(mesh).mesh;
  const double diag = rugosa::bounding_box(input).diagonal();
  for (const std::string options : {"", "--predict butterfly --update mean", "--predict zorin --order up --update mean",
                                    "--predict compact --normalize", "--update lsq"}) {
    const fs::path out = dir_ / "analysis";
    fs::remove_all(out);
    CliResult r = run("analyze \"" + mesh.string() + "\" -o \"" + out.string() + "\" " + options);
    ASSERT_EQ(r.code, 0) << options << ": " << r.err;
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    ASSERT_EQ(summary["levels"].size(), 3u);
    // One coefficient per edge of M^j. Patch base: 25 vertices, 32 faces, so 56 edges (V - E + F = 1); then
    // E' = 2E + 3F with F' = 4F: 56, 208, 800.
    const int edges[] = {56, 208, 800};
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(summary["levels"][j]["coefficients"], edges[j]);
      EXPECT_GE(summary["levels"][j]["max_norm"].get<double>(), summary["levels"][j]["median_norm"].get<double>());
      EXPECT_GT(summary["levels"][j]["energy"].get<double>(), 0.0);
    }
    const fs::path back = dir_ / "back.off";
    r = run("synthesize \"" + out.string() + "\" -o \"" + back.string() + "\"");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto rebuilt = rugosa::read_mesh(back).mesh;
    ASSERT_EQ(rebuilt.triangles, input.triangles);  // input order restored
    std::size_t same = 0;
    for (rugosa::Index v = 0; v < input.num_vertices(); ++v) {
      EXPECT_LE((rebuilt.positions[v] - input.positions[v]).norm(), 1e-12 * diag) << options;
      same += rebuilt.positions[v] == input.positions[v];
    }
    // The summary tells how many vertices the files give back bit for bit.
    EXPECT_EQ(summary["reconstruction"]["vertices"], input.num_vertices());
    EXPECT_EQ(summary["reconstruction"]["bit_for_bit"].get<std::size_t>(), same) << options;
  }
  // A folder that is not an analysis, and a flat mesh.
  CliResult r = run("synthesize \"" + dir_.string() + "\" -o \"" + (dir_ / "x.off").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + dir_.string() + ": not a rugosa analysis folder (no lifting.json)\n");
  const fs::path tetra = tetrahedron_file();
  r = run("analyze \"" + tetra.string() + "\" -o \"" + (dir_ / "t").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("0 subdivision levels"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "t"));
  r = run("analyze \"" + mesh.string() + "\" -o \"" + (dir_ / "u").string() + "\" --predict butterfly --update lsq");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "u"));
}

TEST_F(Cli, FilterKeepsTheLargestCoefficients) {
  const fs::path mesh = dir_ / "sphere.ply";
  ASSERT_EQ(run("example sphere --levels 4 -o \"" + mesh.string() + "\"").code, 0);
  const fs::path out = dir_ / "filtered.ply";
  CliResult all = run("filter \"" + mesh.string() + "\" --keep 1 -o \"" + out.string() + "\"");
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_NE(all.out.find("kept 2550 of 2550 coefficients (100.0%)"), std::string::npos) << all.out;
  CliResult some = run("filter \"" + mesh.string() + "\" --keep 0.1 -o \"" + out.string() + "\"");
  ASSERT_EQ(some.code, 0) << some.err;
  EXPECT_NE(some.out.find("kept 255 of 2550"), std::string::npos) << some.out;
  const auto a = rugosa::read_mesh(mesh).mesh, b = rugosa::read_mesh(out).mesh;
  double worst = 0;
  for (rugosa::Index v = 0; v < a.num_vertices(); ++v) worst = std::max(worst, (a.positions[v] - b.positions[v]).norm());
  EXPECT_GT(worst, 1e-6);  // something was removed
  EXPECT_LT(worst, 0.2);   // the shape is still a unit sphere
  EXPECT_EQ(run("filter \"" + mesh.string() + "\" -o \"" + out.string() + "\"").code, 2);  // neither option
}

TEST_F(Cli, RoughnessWritesScalarsColoursAndDistributions) {
  double mean_log_norm[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const fs::path mesh = dir_ / ("sphere" + std::to_string(k) + ".ply");
    const std::string rough = k == 0 ? "0.2" : "1.0";
    ASSERT_EQ(run("example sphere --levels 4 --roughness " + rough + " -o \"" + mesh.string() + "\"").code, 0);
    const fs::path out = dir_ / ("rough" + std::to_string(k));
    const CliResult r = run("roughness \"" + mesh.string() + "\" -o \"" + out.string() + "\"");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    ASSERT_EQ(summary["levels"].size(), 4u);  // analysis levels 0..3 of a 4-level mesh
    for (int j = 0; j < 4; ++j) {
      const fs::path level = out / ("level" + std::to_string(j));
      const std::string ply = slurp(level / "roughness.ply");
      for (const char* name : {"norm", "log_norm", "angle_half", "angle_full", "kmin", "kmax", "curvature_deviation",
                               "smoothing_difference"})
        EXPECT_NE(ply.find(std::string("property float ") + name + "\n"), std::string::npos) << name;
      EXPECT_NE(ply.find("property uchar red"), std::string::npos);
      EXPECT_EQ(rugosa::read_mesh(level / "roughness.ply").mesh.num_faces(), 20u << (2 * j));
      const std::string csv = slurp(level / "distributions.csv");
      EXPECT_EQ(csv.rfind("measure,scope,bin,low,high,count\n", 0), 0u);
      EXPECT_NE(csv.find("log_norm,edge,31,"), std::string::npos);
      EXPECT_NE(slurp(level / "distributions.svg").find("<svg"), std::string::npos);
    }
    mean_log_norm[k] = summary["levels"][3]["measures"]["log_norm"]["mean"].get<double>();
  }
  EXPECT_GT(mean_log_norm[1], mean_log_norm[0]);  // the rougher copy is rougher
  const fs::path mesh = dir_ / "sphere0.ply";
  CliResult bad = run("roughness \"" + mesh.string() + "\" -o \"" + (dir_ / "x").string() + "\" --level 4");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "rugosa: error: --level 4: the mesh has analysis levels 0 to 3 (or all)\n");
  bad = run("roughness \"" + mesh.string() + "\" -o \"" + (dir_ / "x").string() + "\" --measures fractal");
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

TEST_F(Cli, SegmentWritesEveryLevelAndTheInputColoured) {
  const fs::path mesh = dir_ / "patch.ply";
  ASSERT_EQ(run("example patch --levels 4 -o \"" + mesh.string() + "\"").code, 0);
  const fs::path out = dir_ / "seg";
  const CliResult r = run("segment \"" + mesh.string() + "\" -o \"" + out.string() + "\" --regions 3");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["subdivision_levels"], 4);
  EXPECT_EQ(summary["parameters"]["regions"], 3);
  EXPECT_EQ(summary["parameters"]["color_level"], 2);  // J - 2, the paper's choice
  EXPECT_EQ(summary["parameters"]["merge_descriptor"], "roughness");
  // Every stage's time; together they take no longer than the whole run (the per-level stages come on top).
  double stages = 0;
  for (const char* stage : {"read", "hierarchy", "analysis", "write"}) {
    ASSERT_TRUE(summary["seconds"].contains(stage)) << stage;
    EXPECT_GE(summary["seconds"][stage].get<double>(), 0.0) << stage;
    stages += summary["seconds"][stage].get<double>();
  }
  EXPECT_LE(stages, summary["seconds"]["total"].get<double>());
  ASSERT_EQ(summary["levels"].size(), 4u);
  const auto input = rugosa::read_mesh(mesh).mesh;
  for (int j = 0; j < 4; ++j) {
    const auto& l = summary["levels"][j];
    EXPECT_EQ(l["faces"], 32 << (2 * j));
    EXPECT_LE(l["regions"].get<int>(), 3);
    std::size_t faces = 0;
    for (const auto& region : l["region_list"]) faces += region["faces"].get<std::size_t>();
    EXPECT_EQ(faces, l["faces"].get<std::size_t>());
    const fs::path level = out / ("level" + std::to_string(j));
    EXPECT_EQ(rugosa::read_labels(level / "labels.seg").size(), std::size_t(32) << (2 * j));
    const auto on_input = rugosa::read_labels(level / "labels-on-input.seg");
    EXPECT_EQ(on_input.size(), input.num_faces());
    for (int label : on_input) EXPECT_LT(label, l["regions"].get<int>());
    const std::string ply = slurp(level / "mesh.ply");
    EXPECT_NE(ply.find("property int label"), std::string::npos);
    EXPECT_NE(ply.find("property uchar red"), std::string::npos);
  }
  EXPECT_EQ(rugosa::read_mesh(out / "input-segmented.ply").mesh.num_faces(), input.num_faces());
  // Folders and files get the modes mkdir and creat would give under the user's umask (the command inherits it).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  auto mode = [](const fs::path& p) { return static_cast<mode_t>(fs::status(p).permissions()) & 0777; };
  EXPECT_EQ(mode(out), 0777 & ~mask);
  EXPECT_EQ(mode(out / "level1"), 0777 & ~mask);
  EXPECT_EQ(mode(out / "input-segmented.ply"), 0666 & ~mask);
  EXPECT_EQ(mode(out / "level1" / "labels.seg"), 0666 & ~mask);
  const fs::path tetra = tetrahedron_file();
  const CliResult bad = run("segment \"" + tetra.string() + "\" -o \"" + (dir_ / "t").string() + "\"");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("0 subdivision levels"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("remesh"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "t"));
}

TEST_F(Cli, SegmentMergesOnTheChosenDescriptor) {
  const fs::path mesh = dir_ / "torus.ply";
  ASSERT_EQ(run("example torus --levels 3 -o \"" + mesh.string() + "\"").code, 0);
  const fs::path out = dir_ / "seg";
  const CliResult r = run("segment \"" + mesh.string() + "\" -o \"" + out.string() +
                          "\" --level 2 --merge-descriptor curvature --regions 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["parameters"]["merge_descriptor"], "curvature");
  ASSERT_EQ(summary["levels"].size(), 1u);
  EXPECT_EQ(summary["levels"][0]["regions"], 2);
  // The curvatures merging compared are kept with the other measures.
  const auto file = rugosa::read_mesh(out / "level2" / "mesh.ply", {.attributes = true});
  std::vector<std::string> names;
  for (const auto& a : file.attributes.vertex_scalars) names.push_back(a.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "kmin"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "kmax"), names.end());
}

TEST_F(Cli, SegmentKeepsMeasuresAndClassesAndTheReportCarriesThem) {
  const fs::path mesh = dir_ / "sphere.ply";
  ASSERT_EQ(run("example sphere --levels 3 -o \"" + mesh.string() + "\"").code, 0);
  const fs::path out = dir_ / "seg";
  CliResult r = run("segment \"" + mesh.string() + "\" -o \"" + out.string() + "\" --classify kmeans --clusters 3 --snapshots");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  const std::vector<std::string> measures = {"log_norm", "angle_half", "norm", "angle_full", "normal_roughness"};
  std::size_t expected_blob_bytes = 0;
  for (const auto& l : summary["levels"]) {
    const fs::path level = out / ("level" + std::to_string(l["level"].get<int>()));
    const auto file = rugosa::read_mesh(level / "mesh.ply", {.attributes = true});
    const auto& a = file.attributes;
    ASSERT_EQ(a.vertex_scalars.size(), measures.size());
    for (std::size_t m = 0; m < measures.size(); ++m) EXPECT_EQ(a.vertex_scalars[m].name, measures[m]);
    ASSERT_EQ(a.vertex_integers.size(), 1u);
    EXPECT_EQ(a.vertex_integers[0].name, "class");
    std::set<int> classes(a.vertex_integers[0].values.begin(), a.vertex_integers[0].values.end());
    EXPECT_EQ(static_cast<int>(classes.size()), l["clusters"].get<int>());
    for (const char* picture : {"snapshot.png", "snapshot-classes.png", "snapshot-log_norm.png", "snapshot-angle_full.png"})
      EXPECT_TRUE(fs::exists(level / picture)) << picture;
    const std::size_t V = file.mesh.num_vertices(), F = file.mesh.num_faces();
    expected_blob_bytes += 12 * V + 16 * F + 4 * measures.size() * V + V;
  }

  r = run("report \"" + out.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string page = slurp(out / "report.html");
  EXPECT_EQ(page.find("https://"), std::string::npos);  // nothing to fetch: it works offline
  EXPECT_NE(page.find("id=\"rugosa-summary\""), std::string::npos);
  // The levels' blobs hold exactly the documented arrays: base64 of 12V + 16F + 4MV + V bytes each.
  std::size_t blob_bytes = 0;
  for (std::size_t at = page.find("id=\"rugosa-blob-level"); at != std::string::npos;
       at = page.find("id=\"rugosa-blob-level", at + 1)) {
    const std::size_t begin = page.find('>', at) + 1, end = page.find('<', begin);
    const std::string b64 = page.substr(begin, end - begin);
    const std::size_t pad = b64.ends_with("==") ? 2 : b64.ends_with("=") ? 1 : 0;
    blob_bytes += b64.size() / 4 * 3 - pad;
  }
  EXPECT_EQ(blob_bytes, expected_blob_bytes);
  EXPECT_NE(page.find("id=\"rugosa-blob-input\""), std::string::npos);

  r = run("report \"" + (dir_ / "nothing").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + (dir_ / "nothing").string() +
                       ": no such folder (give the output folder of `rugosa segment`)\n");
  fs::create_directories(dir_ / "empty");
  r = run("report \"" + (dir_ / "empty").string() + "\"");
  EXPECT_EQ(r.err, "rugosa: error: " + (dir_ / "empty" / "summary.json").string() +
                       ": cannot open it: is this a `rugosa segment` output folder?\n");
  {
    std::ofstream(out / "summary.json") << "{\"levels\": [";
  }
  r = run("report \"" + out.string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((out / "summary.json").string() + ": not valid JSON"), std::string::npos) << r.err;
}

TEST_F(Cli, RemeshAndSegmentTheOriginal) {
  const fs::path tetra = tetrahedron_file();
  const fs::path out = dir_ / "tetra-sr.ply";
  CliResult r = run("remesh \"" + tetra.string() + "\" -o \"" + out.string() + "\" --levels 3 --base-faces 4 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["recovered_levels"], 3);
  EXPECT_EQ(report["output"]["faces"], 256);
  EXPECT_EQ(report["flipped_faces"], 0);
  EXPECT_EQ(report["topology"]["output"]["genus"], 0);
  EXPECT_EQ(rugosa::read_mesh(out).mesh.num_faces(), 256u);

  const fs::path seg = dir_ / "seg";
  r = run("segment \"" + tetra.string() + "\" -o \"" + seg.string() + "\" --remesh --remesh-levels 3 --base-faces 4 --regions 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rugosa::read_labels(seg / "labels-on-original.seg").size(), 4u);
  EXPECT_EQ(rugosa::read_mesh(seg / "original-segmented.ply").mesh.num_faces(), 4u);
  EXPECT_EQ(rugosa::read_mesh(seg / "remeshed.ply").mesh.num_faces(), 256u);
  const auto summary = nlohmann::json::parse(slurp(seg / "summary.json"));
  EXPECT_EQ(summary["original_faces"], 4);
  EXPECT_EQ(summary["remesh"]["levels"], 3);

  // An output past --max-faces is refused with a line naming the file, and nothing is written.
  const fs::path big = dir_ / "big.ply", big_seg = dir_ / "big-seg";
  r = run("remesh \"" + tetra.string() + "\" -o \"" + big.string() + "\" --levels 3 --base-faces 4 --max-faces 255");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + tetra.string() + ": a base mesh of 4 faces at 3 levels would give more than the "
                   "limit of 255 faces (max_faces): ask for fewer base faces or levels, or a higher limit\n");
  EXPECT_FALSE(fs::exists(big));
  r = run("segment \"" + tetra.string() + "\" -o \"" + big_seg.string() + "\" --remesh --remesh-levels 8 --base-faces 100000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("more than the limit of 8388608 faces"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(big_seg));
}

// The remeshing's size follows --faces; --strict turns a missed target into exit 3 with nothing written; a far
// outlier is refused by name, or dropped; segment --remeshed reuses an earlier remeshing.
// Irregular meshes of uneven density with a rough side known by construction (rugosa roughen), through
// segment --remesh with the defaults: on the original, the faces of the regions classed rough are the rough side,
// to 95% of the faces, at the finest analysis level; without the noise nothing is rough.
TEST_F(Cli, RemeshedSegmentationFindsAKnownRoughSide) {
  for (const char* shape : {"sphere", "patch"}) {
    SCOPED_TRACE(shape);
    const fs::path smooth = dir_ / (std::string(shape) + ".off");
    ASSERT_EQ(run(std::string("example ") + shape + " --levels 3 --roughness 0 -o \"" + smooth.string() + "\"").code, 0);
    for (const char* amplitude : {"0.5", "0"}) {
      const fs::path mesh = dir_ / (std::string(shape) + "-" + amplitude + ".off"), out = dir_ / "truth-out";
      ASSERT_EQ(run("roughen \"" + smooth.string() + "\" --amplitude " + amplitude + " -o \"" + mesh.string() + "\"").code, 0);
      fs::path truth_file = mesh;
      const std::vector<std::int32_t> truth = rugosa::read_labels(truth_file.replace_extension(".truth.seg"));
      CliResult r = run("segment \"" + mesh.string() + "\" --remesh --overwrite -o \"" + out.string() + "\"");
      ASSERT_EQ(r.code, 0) << r.err;
      auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
      const int finest_level = summary["levels"].back()["level"];
      if (summary["parameters"]["color_level"] != finest_level) {  // labels-on-original of the finest level
        const fs::path again = dir_ / "truth-finest";
        r = run("segment \"" + mesh.string() + "\" --remeshed \"" + (out / "remeshed.ply").string() +
                "\" --overwrite --color-level " + std::to_string(finest_level) + " -o \"" + again.string() + "\"");
        ASSERT_EQ(r.code, 0) << r.err;
        fs::remove_all(out);
        fs::rename(again, out);
        summary = nlohmann::json::parse(slurp(out / "summary.json"));
      }
      const auto& finest = summary["levels"].back();
      if (std::string(amplitude) == "0") {
        EXPECT_LE(finest["rough_area_fraction"].get<double>(), 0.05);
        continue;
      }
      std::vector<int> rough;
      for (const auto& region : finest["region_list"]) rough.push_back(region["roughness_class"] == "rough");
      const std::vector<std::int32_t> labels = rugosa::read_labels(out / "labels-on-original.seg");
      ASSERT_EQ(labels.size(), truth.size());
      std::size_t right = 0;
      for (std::size_t f = 0; f < labels.size(); ++f) right += rough.at(labels[f]) == truth[f];
      EXPECT_GE(static_cast<double>(right) / labels.size(), 0.95);
    }
  }
}

// --paper sets the paper's pipeline, and a flag given beside it wins.
TEST_F(Cli, PaperFlagGivesThePapersPipeline) {
  const fs::path mesh = dir_ / "sphere.ply", out = dir_ / "paper";
  ASSERT_EQ(run("example sphere --levels 3 -o \"" + mesh.string() + "\"").code, 0);
  auto parameters = [&](const std::string& flags) {
    const CliResult r = run("segment \"" + mesh.string() + "\" --overwrite -o \"" + out.string() + "\" " + flags);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(slurp(out / "summary.json"))["parameters"];
  };
  const auto defaults = parameters("");
  EXPECT_EQ(defaults["classify"], "absolute");
  EXPECT_EQ(defaults["coefficient_scale"], "local");
  EXPECT_EQ(defaults["paper"], false);
  const auto paper = parameters("--paper");
  EXPECT_EQ(paper["classify"], "kmeans");
  EXPECT_EQ(paper["clusters"], 2);
  EXPECT_EQ(paper["coefficient_scale"], "paper");
  EXPECT_EQ(paper["features"], nlohmann::json::array({"log_norm", "angle_half"}));
  EXPECT_EQ(paper["paper"], true);
  const auto mixed = parameters("--paper --classify absolute --coefficient-scale local");
  EXPECT_EQ(mixed["classify"], "absolute");
  EXPECT_EQ(mixed["coefficient_scale"], "local");
}

TEST_F(Cli, RemeshSizeTargetsOutliersAndReuse) {
  const fs::path sphere = dir_ / "sphere.off";
  rugosa::write_mesh(sphere, rugosa::make_example(rugosa::ExampleShape::Sphere, {.levels = 4}).mesh);  // 5,120 faces
  const fs::path out = dir_ / "remeshed.ply";
  CliResult r = run("remesh \"" + sphere.string() + "\" -o \"" + out.string() + "\" --faces 10000 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_GE(report["output"]["faces"].get<int>(), 5000);
  EXPECT_LE(report["output"]["faces"].get<int>(), 20000);
  EXPECT_TRUE(report.contains("edge_length_ratio"));
  EXPECT_TRUE(report.contains("tangential_percent"));
  EXPECT_TRUE(report["missed_targets"].is_array());

  // A base of 20 faces, one level: 80 faces cannot follow the noisy sphere within 0.5% of its diagonal. Said on
  // stderr; with --strict, exit 3 and no output.
  const fs::path strict = dir_ / "strict.ply";
  const std::string coarse = " --base-faces 20 --levels 1";
  r = run("remesh \"" + sphere.string() + "\" -o \"" + strict.string() + "\"" + coarse);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(sphere.string() + ": the remeshing misses a target: Hausdorff distance"), std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(strict));
  fs::remove(strict);
  r = run("remesh \"" + sphere.string() + "\" -o \"" + strict.string() + "\" --strict" + coarse);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("(--strict): nothing written"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(strict));
  r = run("segment \"" + sphere.string() + "\" -o \"" + (dir_ / "strict-seg").string() +
          "\" --force-remesh --strict --base-faces 20 --remesh-levels 1");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "strict-seg"));

  // One vertex moved to 1e30: refused at once, by name; --drop-outliers removes its faces.
  rugosa::TriangleMesh spiky = rugosa::read_mesh(sphere).mesh;
  spiky.positions[40] = rugosa::Vec3(1e30, 0, 0);
  const fs::path spiky_file = dir_ / "spiky.off", spiky_out = dir_ / "spiky-out.ply";
  rugosa::write_mesh(spiky_file, spiky);
  for (const char* command : {"remesh", "segment --force-remesh"}) {
    r = run(std::string(command) + " \"" + spiky_file.string() + "\" -o \"" + spiky_out.string() + "\"");
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_EQ(r.err, "rugosa: error: " + spiky_file.string() + ": vertex 40 at (1e+30, 0, 0) lies more than 100 "
                     "times the size of the rest of the mesh away from it: an outlier (--drop-outliers removes its "
                     "faces)\n") << command;
    EXPECT_FALSE(fs::exists(spiky_out));
  }
  r = run("remesh \"" + spiky_file.string() + "\" -o \"" + spiky_out.string() + "\" --drop-outliers --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dropped 1 vertex far outside the rest (vertex 40 first)"), std::string::npos) << r.err;
  // The spike's six faces leave a hole, which the remeshing keeps.
  EXPECT_EQ(nlohmann::json::parse(r.out)["topology"]["output"]["boundary_loops"], 1);

  // segment --remeshed: the earlier remeshing is segmented, and the labels come back to the original.
  const fs::path seg = dir_ / "seg";
  r = run("segment \"" + sphere.string() + "\" --remeshed \"" + out.string() + "\" -o \"" + seg.string() +
          "\" --regions 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rugosa::read_labels(seg / "labels-on-original.seg").size(), 5120u);
  const auto summary = nlohmann::json::parse(slurp(seg / "summary.json"));
  EXPECT_EQ(summary["remesh"]["output"]["faces"], report["output"]["faces"]);
  EXPECT_EQ(summary["remesh"]["levels"], report["levels"]);
  EXPECT_EQ(summary["parameters"]["features"], nlohmann::json::array({"normal_roughness"}));  // the absolute scale's
  EXPECT_EQ(run("segment \"" + sphere.string() + "\" --remeshed \"" + out.string() + "\" --remesh -o \"" +
                (dir_ / "both").string() + "\"").code, 2);
  // A file without levels is no remeshing.
  r = run("segment \"" + sphere.string() + "\" --remeshed \"" + spiky_file.string() + "\" -o \"" +
          (dir_ / "none").string() + "\"");
  EXPECT_EQ(r.code, 0) << "the sphere example is itself semi-regular: " << r.err;
}

// Ctrl-C during a remeshing stops it at once, and no output is left.
TEST_F(Cli, AnInterruptedRemeshingStopsAtOnce) {
  const fs::path mesh = dir_ / "sphere.ply";
  ASSERT_EQ(run("example sphere --levels 7 -o \"" + mesh.string() + "\"").code, 0);  // 327,680 faces
  const fs::path out = dir_ / "remeshed.ply";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1), ::dup2(devnull, 2);
    ::execl(RUGOSA_CLI, RUGOSA_CLI, "remesh", mesh.c_str(), "-o", out.c_str(), nullptr);
    ::_exit(127);
  }
  ::usleep(1500 * 1000);  // reading takes a fraction of this; the remeshing several seconds
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before the signal";
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_LT(seconds, 1.0);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(Cli, CompareScoresTheSegmentationAgainstTheTruth) {
  const fs::path mesh = dir_ / "sphere.ply";
  ASSERT_EQ(run("example sphere --levels 4 -o \"" + mesh.string() + "\"").code, 0);
  ASSERT_EQ(run("segment \"" + mesh.string() + "\" -o \"" + (dir_ / "seg").string() + "\" --regions 2").code, 0);
  const std::string a = (dir_ / "seg" / "level3" / "labels-on-input.seg").string();
  const std::string truth = (dir_ / "sphere.truth.seg").string();
  const std::string on = " --mesh \"" + mesh.string() + "\"";
  CliResult r = run("compare \"" + a + "\" \"" + truth + "\"" + on + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"rand_index", "rand_index_error", "hamming_distance",
                                            "hamming_missing_rate", "hamming_false_alarm_rate", "gce", "lce",
                                            "cut_discrepancy"}));
  EXPECT_GT(j["rand_index"].get<double>(), 0.9);
  EXPECT_NEAR(j["rand_index_error"].get<double>(), 1 - j["rand_index"].get<double>(), 1e-15);
  EXPECT_LT(j["hamming_distance"].get<double>(), 0.05);
  EXPECT_TRUE(j["cut_discrepancy"].is_number());
  // The library's numbers, weighted or not.
  const rugosa::MeshFile m = rugosa::read_mesh(mesh);
  const auto seg_labels = rugosa::read_labels(a), truth_labels = rugosa::read_labels(truth);
  const rugosa::SegmentationComparison lib = rugosa::compare_segmentations(m.mesh, std::span<const std::int32_t>(seg_labels),
                                                           std::span<const std::int32_t>(truth_labels));
  EXPECT_EQ(j["gce"].get<double>(), lib.gce);
  const auto w = nlohmann::json::parse(run("compare \"" + a + "\" \"" + truth + "\"" + on + " --json --area-weighted").out);
  const rugosa::SegmentationComparison lib_w = rugosa::compare_segmentations(m.mesh, std::span<const std::int32_t>(seg_labels),
                                                             std::span<const std::int32_t>(truth_labels),
                                                             {.area_weighted = true});
  EXPECT_EQ(w["rand_index"].get<double>(), lib_w.rand_index);
  EXPECT_EQ(w["hamming_distance"].get<double>(), j["hamming_distance"].get<double>());

  // A reference without cuts: no cut discrepancy, in JSON and in words.
  const fs::path whole = dir_ / "whole.seg";
  rugosa::write_labels(whole, std::vector<std::int32_t>(m.mesh.num_faces(), 4));
  r = run("compare \"" + a + "\" \"" + whole.string() + "\"" + on + " --json");
  EXPECT_TRUE(nlohmann::json::parse(r.out)["cut_discrepancy"].is_null()) << r.out;
  r = run("compare \"" + a + "\" \"" + whole.string() + "\"" + on);
  EXPECT_NE(r.out.find("cut discrepancy   none (one of the segmentations has no cut between regions)"),
            std::string::npos) << r.out;

  // Several references: the means, and the cut discrepancy over those that have one.
  const fs::path refs = dir_ / "refs";
  fs::create_directories(refs);
  fs::copy_file(truth, refs / "1.seg");
  fs::copy_file(whole, refs / "2.seg");
  fs::copy_file(a, refs / "3.seg");
  std::ofstream(refs / "notes.txt") << "not a segmentation\n";
  for (const std::string& set : {refs.string(), (refs / "*.seg").string()}) {
    r = run("compare \"" + a + "\" --reference-set \"" + set + "\"" + on + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto mean = nlohmann::json::parse(r.out);
    EXPECT_EQ(mean["references"], 3);
    EXPECT_EQ(mean["cut_discrepancy_references"], 2);
    ASSERT_EQ(mean["per_reference"].size(), 3u);
    double ri = 0;
    for (const auto& one : mean["per_reference"]) ri += one["rand_index"].get<double>();
    EXPECT_NEAR(mean["rand_index"].get<double>(), ri / 3, 1e-15);
    EXPECT_NEAR(mean["cut_discrepancy"].get<double>(), j["cut_discrepancy"].get<double>() / 2, 1e-15);
  }
  r = run("compare \"" + a + "\" --reference-set \"" + (refs / "*.none").string() + "\"" + on);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + (refs / "*.none").string() +
                       ": no file matches this reference set (a folder or a glob)\n");
  EXPECT_EQ(run("compare \"" + a + "\" \"" + truth + "\" --reference-set \"" + refs.string() + "\"" + on).code, 2);
  EXPECT_EQ(run("compare \"" + a + "\"" + on).code, 2);

  // Bad label files.
  r = run("compare \"" + truth + "\" \"" + truth + "\"" + on + " --json");
  EXPECT_EQ(nlohmann::json::parse(r.out)["rand_index"], 1.0);
  const std::string short_labels = (dir_ / "seg" / "level0" / "labels.seg").string();
  r = run("compare \"" + short_labels + "\" \"" + truth + "\"" + on);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + short_labels + ": 20 labels for the 5120 faces of " + mesh.string() + "\n");
  const fs::path fractional = dir_ / "fractional.seg";
  std::ofstream(fractional) << "0\n1\n1.5\n";
  r = run("compare \"" + fractional.string() + "\" \"" + truth + "\"" + on);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + fractional.string() + ": line 3: expected a label (an integer), found '1.5'\n");
}

TEST_F(Cli, CheckAnswersForWhatThePipelineCanProcess) {
  const fs::path sphere = dir_ / "sphere.ply", strip = dir_ / "strip.ply", points = dir_ / "points.off";
  ASSERT_EQ(run("example sphere --levels 2 -o \"" + sphere.string() + "\"").code, 0);
  // Faces as a triangle strip (as igea.ply has them): read, not dropped.
  std::ofstream(strip) << "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                          "property float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n"
                          "0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 1 0\n6 0 1 2 3 -1 4\n";
  std::ofstream(points) << "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n";
  CliResult r = run("check \"" + sphere.string() + "\"");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, sphere.string() + ": ok (162 vertices, 320 faces, 2 subdivision levels)\n");
  for (const char* stage : {"segment", "analyze", "remesh"})
    EXPECT_EQ(run("check \"" + sphere.string() + "\" --for " + stage).code, 0) << stage;
  r = run("check \"" + strip.string() + "\"");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, strip.string() + ": ok for segment --remesh and remesh (5 vertices, 2 faces; 0 subdivision "
                                    "levels: 2 faces is not a multiple of 4)\n");
  r = run("check \"" + strip.string() + "\" --for segment");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + strip.string() + ": 0 subdivision levels: 2 faces is not a multiple of 4; "
                   "remesh it first (rugosa remesh " + strip.string() + " -o OUT.ply)\n");
  EXPECT_EQ(run("check \"" + strip.string() + "\" --for remesh").code, 0);
  const fs::path converted = dir_ / "strip.off";
  ASSERT_EQ(run("convert \"" + strip.string() + "\" -o \"" + converted.string() + "\"").code, 0);
  EXPECT_EQ(rugosa::read_mesh(converted).mesh.num_faces(), 2u);
  // A point cloud passes no stage.
  for (const char* stage : {"", " --for remesh", " --for segment"}) {
    r = run("check \"" + points.string() + "\"" + stage);
    EXPECT_EQ(r.code, 2) << stage;
    EXPECT_EQ(r.err, "rugosa: error: " + points.string() + ": no faces (3 vertices): rugosa analyses surfaces, not "
                     "point clouds\n");
  }
  EXPECT_EQ(run("check \"" + sphere.string() + "\" --for report").code, 2);
}

// An output folder holds one run: the files of an earlier run go, the user's stay; a folder rugosa did not write
// is refused unless --overwrite; an output that cannot be written is refused before any work.
TEST_F(Cli, OutputFoldersHoldOneRunAndAreCheckedFirst) {
  const fs::path four = dir_ / "four.ply", three = dir_ / "three.ply", out = dir_ / "seg";
  ASSERT_EQ(run("example torus --levels 4 -o \"" + four.string() + "\"").code, 0);
  ASSERT_EQ(run("example sphere --levels 3 -o \"" + three.string() + "\"").code, 0);
  ASSERT_EQ(run("segment \"" + four.string() + "\" -o \"" + out.string() + "\" --snapshots").code, 0);
  EXPECT_TRUE(fs::exists(out / "level3" / "snapshot.png"));
  EXPECT_TRUE(fs::exists(out / ".rugosa-output"));
  std::ofstream(out / "notes.txt") << "mine\n";
  CliResult r = run("segment \"" + three.string() + "\" -o \"" + out.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "level3"));  // the torus had one level more
  EXPECT_FALSE(fs::exists(out / "level0" / "snapshot.png"));
  EXPECT_FALSE(fs::exists(out / "input-segmented.png"));
  EXPECT_TRUE(fs::exists(out / "level2" / "labels.seg"));
  EXPECT_EQ(slurp(out / "notes.txt"), "mine\n");
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "summary.json"))["faces"], 1280);
  // report.html written later joins the folder's files, and goes with them.
  ASSERT_EQ(run("report \"" + out.string() + "\"").code, 0);
  EXPECT_NE(slurp(out / ".rugosa-output").find("report.html\n"), std::string::npos);
  ASSERT_EQ(run("segment \"" + three.string() + "\" -o \"" + out.string() + "\"").code, 0);
  EXPECT_FALSE(fs::exists(out / "report.html"));

  // Someone else's folder.
  const fs::path theirs = dir_ / "theirs";
  fs::create_directories(theirs);
  std::ofstream(theirs / "data.csv") << "1,2\n";
  r = run("segment \"" + three.string() + "\" -o \"" + theirs.string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + theirs.string() + ": the folder is not empty and rugosa did not write it: "
                   "choose another folder, or give --overwrite to write into it (other files are left alone)\n");
  EXPECT_FALSE(fs::exists(theirs / "summary.json"));
  for (const std::string command : {"roughness", "analyze"})
    EXPECT_EQ(run(command + " \"" + three.string() + "\" -o \"" + theirs.string() + "\"").code, 2) << command;
  ASSERT_EQ(run("segment \"" + three.string() + "\" -o \"" + theirs.string() + "\" --overwrite").code, 0);
  EXPECT_TRUE(fs::exists(theirs / "summary.json"));
  EXPECT_EQ(slurp(theirs / "data.csv"), "1,2\n");
  // Missing parents are made.
  ASSERT_EQ(run("analyze \"" + three.string() + "\" -o \"" + (dir_ / "a" / "b" / "w").string() + "\"").code, 0);
  EXPECT_NE(slurp(dir_ / "a" / "b" / "w" / ".rugosa-output").find("summary.json\n"), std::string::npos);

  // A target that cannot be written fails at once, before the remeshing. /proc refuses even root.
  const fs::path tetra = tetrahedron_file();
  for (const std::string& target : {std::string("/proc/rugosa-test-output"), (dir_ / "file.txt" / "out").string()}) {
    std::ofstream(dir_ / "file.txt") << "x";
    r = run("segment \"" + tetra.string() + "\" --remesh -o \"" + target + "\"");
    EXPECT_EQ(r.code, 2) << target;
    EXPECT_EQ(r.err.rfind("rugosa: error: " + target + ": cannot", 0), 0u) << r.err;
    r = run("remesh \"" + tetra.string() + "\" -o \"" + target + ".ply\"");
    EXPECT_EQ(r.code, 2) << target;
    EXPECT_EQ(r.err.rfind("rugosa: error: " + target + ".ply: cannot", 0), 0u) << r.err;
  }
  if (::geteuid() != 0) {  // permissions bind everyone but root
    const fs::path locked = dir_ / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    r = run("segment \"" + three.string() + "\" -o \"" + (locked / "seg").string() + "\"");
    EXPECT_EQ(r.code, 2);
    fs::permissions(locked, fs::perms::owner_all);
  }
}

// SIGINT or SIGTERM while the results are being written: the scratch folder goes, nothing is left half-written.
TEST_F(Cli, AnInterruptedRunLeavesNoPartialOutput) {
  const fs::path mesh = dir_ / "sphere.ply";
  ASSERT_EQ(run("example sphere --levels 7 -o \"" + mesh.string() + "\"").code, 0);
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path out = dir_ / ("seg" + std::to_string(sig));
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int devnull = ::open("/dev/null", O_WRONLY);
      ::dup2(devnull, 1), ::dup2(devnull, 2);
      ::execl(RUGOSA_CLI, RUGOSA_CLI, "segment", mesh.c_str(), "-o", out.c_str(), "--snapshots", nullptr);
      ::_exit(127);
    }
    // Wait until the scratch folder next to the output holds files, then interrupt.
    bool seen = false;
    for (int i = 0; i < 60000 && !seen; ++i) {
      // The run may remove a scratch folder between listing and looking into it: that one is not seen.
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir_, ec))
        if (e.path().filename().string().rfind("." + out.filename().string() + ".tmp-", 0) == 0 &&
            fs::is_directory(e.path(), ec) && !fs::is_empty(e.path(), ec) && !ec)
          seen = true;
      if (!seen) ::usleep(1000);
    }
    ASSERT_TRUE(seen) << "no scratch folder was seen";
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before the signal";
    EXPECT_EQ(WTERMSIG(status), sig);
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    EXPECT_FALSE(fs::exists(out));
  }
}

// Every command line of the README's tool section runs, bare (optional parts left out) and with every optional part
// (the first alternative of each, placeholders filled in), each in a fresh copy of a folder that holds the files
// the lines name.
namespace readme {

// The command lines of the first code block that starts with "rugosa ", continuation lines joined, comments cut.
std::vector<std::string> command_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  bool inside = false, tool_block = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) {
      if (inside && tool_block) break;
      inside = !inside;
      continue;
    }
    if (!inside) continue;
    if (line.rfind("rugosa ", 0) == 0) {
      tool_block = true;
      lines.push_back(line);
    } else if (tool_block && !line.empty() && line[0] == ' ' && !lines.empty()) {
      lines.back() += line;
    }
  }
  for (std::string& l : lines) {
    if (const auto hash = l.find("  #"); hash != std::string::npos) l.erase(hash);
    while (!l.empty() && l.back() == ' ') l.pop_back();
  }
  return lines;
}

// The text of the bracket opening at `open`, and the position after its closing bracket.
std::pair<std::string, std::size_t> group_at(const std::string& s, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < s.size(); ++i) {
    depth += s[i] == '[' ? 1 : s[i] == ']' ? -1 : 0;
    if (depth == 0) return {s.substr(open + 1, i - open - 1), i + 1};
  }
  return {s.substr(open + 1), s.size()};
}

// Placeholders by the option they follow, or alone.
std::string fill(std::string word, const std::string& option) {
  static const std::map<std::string, std::string> by_option = {
      {"--max-input-faces", "1000"}, {"--base-faces", "4"}, {"--levels", "2"}, {"--shuffle", "3"},
      {"--threshold", "0.5"}, {"--faces", "64"}, {"--remesh-faces", "64"}};
  static const std::map<std::string, std::string> alone = {{"j|all", "all"}, {"norm,log_norm,...", "norm,log_norm"}};
  if (const auto it = alone.find(word); it != alone.end()) return it->second;
  if (word == "N" || word == "T" || word == "SEED") return by_option.at(option);
  if (const auto bar = word.find('|'); bar != std::string::npos && word[0] != '\'') return word.substr(0, bar);
  return word;
}

// Drops every optional part (bare) or keeps each one's first alternative (full), filling placeholders.
std::string expand(const std::string& s, bool full) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (s[i] == '[') {
      auto [inner, next] = group_at(s, i);
      if (full) {
        int depth = 0;
        for (std::size_t k = 0; k < inner.size(); ++k) {
          depth += inner[k] == '[' ? 1 : inner[k] == ']' ? -1 : 0;
          if (depth == 0 && inner.compare(k, 3, " | ") == 0) {
            inner.erase(k);
            break;
          }
        }
        out += " " + expand(inner, true) + " ";
      }
      i = next;
    } else {
      out += s[i++];
    }
  }
  // Fill placeholders word by word.
  std::istringstream words(out);
  std::string result, word, previous;
  while (words >> word) {
    result += (result.empty() ? "" : " ") + fill(word, previous);
    previous = word;
  }
  return result;
}

}  // namespace readme

TEST_F(Cli, EveryReadmeCommandLineRuns) {
  const std::vector<std::string> lines = readme::command_lines(slurp(fs::path(RUGOSA_TEST_DIR) / ".." / "README.md"));
  ASSERT_GE(lines.size(), 15u);
  // The files the lines name.
  const fs::path fixture = dir_ / "fixture";
  fs::create_directories(fixture / "humans");
  const auto in_fixture = [&](const std::string& args) {
    return std::system(("cd \"" + fixture.string() + "\" && \"" + RUGOSA_CLI + "\" " + args + " > /dev/null 2>&1").c_str());
  };
  ASSERT_EQ(in_fixture("example sphere --levels 4 -o venus.off"), 0);
  fs::copy_file(fixture / "venus.truth.seg", fixture / "reference.seg");
  fs::copy_file(fixture / "venus.truth.seg", fixture / "humans" / "1.seg");
  fs::copy_file(fixture / "venus.truth.seg", fixture / "humans" / "2.seg");
  fs::copy_file(tetrahedron_file(), fixture / "armadillo.off");
  std::ofstream(fixture / "broken.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n";
  fs::copy_file(fixture / "venus.off", fixture / "mesh.off");  // semi-regular: `check --for segment` passes
  ASSERT_EQ(in_fixture("example sphere --levels 3 -o sphere.ply"), 0);
  ASSERT_EQ(in_fixture("segment venus.off -o out"), 0);
  ASSERT_EQ(in_fixture("analyze venus.off -o venus-wavelets"), 0);
  ASSERT_EQ(in_fixture("remesh armadillo.off -o armadillo-sr.ply"), 0);
  int runs = 0;
  for (const std::string& line : lines)
    for (bool full : {false, true}) {
      const std::string args = readme::expand(line, full).substr(std::string("rugosa ").size());
      const fs::path work = dir_ / ("work" + std::to_string(runs++));
      fs::copy(fixture, work, fs::copy_options::recursive);
      const std::string cmd = "cd \"" + work.string() + "\" && \"" + RUGOSA_CLI + "\" " + args + " > \"" +
                              (dir_ / "stdout").string() + "\" 2> \"" + (dir_ / "stderr").string() + "\"";
      const int status = std::system(cmd.c_str());
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
          << "rugosa " << args << "\n" << slurp(dir_ / "stderr");
      fs::remove_all(work);
    }
  EXPECT_EQ(runs, static_cast<int>(2 * lines.size()));
}

TEST_F(Cli, MessagesCountAsTheFileDoesAndSayWhatIsExpected) {
  // OBJ numbers vertices and faces from 1; so do the messages about an OBJ file.
  const fs::path dup = dir_ / "dup.obj", off_as_obj = dir_ / "off.obj", obj_as_off = dir_ / "obj.off";
  std::ofstream(dup) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 3 2 1\n";
  CliResult r = run("check \"" + dup.string() + "\"");
  EXPECT_EQ(r.code, 2);
  const std::string dup_message = "rugosa: error: " + dup.string() + ": not a manifold triangle mesh: face 3 uses the "
                                  "same vertices as an earlier face (3, 2, 1); `rugosa repair " + dup.string() +
                                  " -o FIXED.ply` can fix it\n";
  EXPECT_EQ(r.err, dup_message);
  r = run("segment \"" + dup.string() + "\" -o \"" + (dir_ / "seg").string() + "\"");
  EXPECT_EQ(r.err, dup_message);
  std::ofstream(dir_ / "short.obj") << "v 0 0 0\nv 1 0\n";
  EXPECT_EQ(run("info \"" + (dir_ / "short.obj").string() + "\"").err,
            "rugosa: error: " + (dir_ / "short.obj").string() + ": line 2: vertex 2 has fewer than 3 coordinates\n");
  // The content decides over a wrong name where it leaves no doubt, and the message says what it looks like.
  std::ofstream(off_as_obj) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  r = run("info \"" + off_as_obj.string() + "\" --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["format"], "off");
  std::ofstream(obj_as_off) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(run("info \"" + obj_as_off.string() + "\"").err,
            "rugosa: error: " + obj_as_off.string() + ": line 1: expected the OFF keyword, found 'v' (the content looks "
            "like OBJ, the name says OFF)\n");
  // A diagonal near the double range is finite.
  const fs::path huge = dir_ / "huge.off";
  std::ofstream(huge) << "OFF\n3 1 0\n0 0 0\n1e200 0 0\n0 1e200 0\n3 0 1 2\n";
  r = run("info \"" + huge.string() + "\" --json");
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(r.out)["bbox"]["diagonal"].get<double>(), std::sqrt(2.0) * 1e200);
  // Folders of the wrong kind, or none.
  const fs::path sphere = dir_ / "sphere.ply", wavelets = dir_ / "wavelets";
  ASSERT_EQ(run("example sphere --levels 2 -o \"" + sphere.string() + "\"").code, 0);
  ASSERT_EQ(run("analyze \"" + sphere.string() + "\" -o \"" + wavelets.string() + "\"").code, 0);
  r = run("report \"" + wavelets.string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + wavelets.string() + ": a `rugosa analyze` folder: the report needs the output "
                   "folder of `rugosa segment` (rugosa segment MESH -o DIR --report)\n");
  r = run("synthesize \"" + (dir_ / "nowhere").string() + "\" -o \"" + (dir_ / "x.ply").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + (dir_ / "nowhere").string() + ": no such folder (give the folder `rugosa "
                   "analyze` wrote)\n");
}

// Quads and non-manifold meshes have a way in: --triangulate on every command, and `rugosa repair`.
TEST_F(Cli, QuadsAndNonManifoldMeshesHaveAWayIn) {
  // A cube of non-planar quads (one corner pushed out), as scans have them.
  const fs::path quads = dir_ / "cube.obj", bowtie = dir_ / "bowtie.obj", fixed = dir_ / "fixed.ply";
  std::ofstream(quads) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1.3 1.3 1.3\nv 0 1 1\n"
                          "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  CliResult r = run("segment \"" + quads.string() + "\" --remesh -o \"" + (dir_ / "seg").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("(--triangulate splits polygons into triangles)"), std::string::npos) << r.err;
  for (const std::string& command :
       {"segment \"" + quads.string() + "\" --remesh --remesh-levels 2 -o \"" + (dir_ / "seg").string() + "\"",
        "remesh \"" + quads.string() + "\" --levels 2 -o \"" + (dir_ / "r.ply").string() + "\"",
        "check \"" + quads.string() + "\"", "info \"" + quads.string() + "\"",
        "convert \"" + quads.string() + "\" -o \"" + (dir_ / "c.off").string() + "\""}) {
    r = run(command + " --triangulate");
    EXPECT_EQ(r.code, 0) << command << "\n" << r.err;
  }
  EXPECT_EQ(rugosa::read_mesh(dir_ / "c.off").mesh.num_faces(), 12u);
  // Two fans on one vertex (ogre.obj has such vertices): refused with the way out, which works.
  std::ofstream(bowtie) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n";
  r = run("check \"" + bowtie.string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + bowtie.string() + ": not a manifold triangle mesh: vertex 1 joins separate "
                   "fans of faces; `rugosa repair " + bowtie.string() + " -o FIXED.ply` can fix it\n");
  r = run("repair \"" + bowtie.string() + "\" -o \"" + fixed.string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, bowtie.string() + ": repaired into " + fixed.string() +
                       " (6 vertices, 2 faces; was 5 vertices, 2 faces)\n  vertices split where separate fans or "
                       "sheets met: 1\n");
  EXPECT_EQ(run("check \"" + fixed.string() + "\"").code, 0);
  r = run("repair \"" + bowtie.string() + "\" -o \"" + fixed.string() + "\" --json");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["split_vertices"], 1);
  EXPECT_EQ(j["faces"], 2);
  r = run("repair \"" + fixed.string() + "\" -o \"" + (dir_ / "again.ply").string() + "\"");
  EXPECT_NE(r.out.find("nothing to repair"), std::string::npos) << r.out;
}

// With --remesh, "original" is the user's file and "remeshed" its semi-regular copy, in files, JSON and the report.
TEST_F(Cli, RemeshRunsNameTheOriginalAndTheRemeshedCopy) {
  const fs::path tetra = tetrahedron_file(), out = dir_ / "seg";
  CliResult r = run("segment \"" + tetra.string() + "\" --remesh --remesh-levels 3 --base-faces 4 -o \"" + out.string() +
                    "\" --snapshots --report --regions 2");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* file : {"remeshed.ply", "remeshed-segmented.ply", "remeshed-segmented.png", "original-segmented.ply",
                           "original-segmented.png", "labels-on-original.seg", "level2/labels-on-remeshed.seg",
                           "level2/snapshot-log_norm.png", "report.html"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  for (const char* file : {"input-segmented.ply", "input-segmented.png", "level2/labels-on-input.seg"})
    EXPECT_FALSE(fs::exists(out / file)) << file;
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["original_faces"], 4);
  EXPECT_EQ(summary["remeshed_faces"], 256);
  EXPECT_TRUE(summary["parameters"]["threshold"].is_null());
  // The tetrahedron's remeshing is flat between its corners: its details are zero, its one feature constant, so
  // one class for all (a class name either way).
  for (const auto& region : summary["levels"][2]["region_list"]) {
    const std::string c = region["roughness_class"];
    EXPECT_TRUE(c == "rough" || c == "smooth" || c == "all") << c;
  }
  const std::string page = slurp(out / "report.html");
  for (const char* id : {"rugosa-blob-original", "rugosa-blob-remeshed", "id=\"remesh-section\""})
    EXPECT_NE(page.find(id), std::string::npos) << id;
  // A mesh over the viewer's limit is named on the page.
  ASSERT_EQ(run("report \"" + out.string() + "\" --max-input-faces 100").code, 0);
  const std::string small = slurp(out / "report.html");
  EXPECT_EQ(small.find("rugosa-blob-remeshed"), std::string::npos);
  EXPECT_NE(small.find("\"left_out\":[{\"mesh\":\"remeshed\",\"faces\":256,\"limit\":100}]"), std::string::npos);

  // A semi-regular mesh is not remeshed unless forced.
  const fs::path sphere = dir_ / "sphere.ply";
  ASSERT_EQ(run("example sphere --levels 2 -o \"" + sphere.string() + "\"").code, 0);
  r = run("segment \"" + sphere.string() + "\" --remesh -o \"" + (dir_ / "s1").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("is already semi-regular (2 subdivision levels): segmenting it as it is (--force-remesh "
                       "remeshes it anyway)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "s1" / "input-segmented.ply"));
  EXPECT_FALSE(fs::exists(dir_ / "s1" / "remeshed.ply"));
  r = run("segment \"" + sphere.string() + "\" --force-remesh --remesh-levels 1 -o \"" + (dir_ / "s2").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "s2" / "remeshed.ply"));

  // Views: a roll is accepted, an unknown up axis is not.
  EXPECT_EQ(run("segment \"" + sphere.string() + "\" -o \"" + (dir_ / "s3").string() +
                "\" --snapshots --up z --view 10,20,30").code,
            0);
  EXPECT_EQ(run("roughness \"" + sphere.string() + "\" -o \"" + (dir_ / "r").string() + "\" --snapshots --up -x").code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "r" / "level1" / "snapshot-log_norm.png"));
  EXPECT_EQ(run("segment \"" + sphere.string() + "\" -o \"" + (dir_ / "s4").string() + "\" --up w").code, 2);
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("example cube -o x.ply").code, 2);
  EXPECT_EQ(run("example sphere --levels 11 -o x.ply").code, 2);
  EXPECT_EQ(run("segment x.ply -o y --merge-descriptor area").code, 2);
  const CliResult r = run("info \"" + (dir_ / "missing.off").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rugosa: error: " + (dir_ / "missing.off").string() + ": cannot open: No such file or directory\n");
  // Missing folders are made; a file in the way is an error before any work.
  EXPECT_EQ(run("example sphere --levels 1 -o \"" + (dir_ / "no" / "such" / "dir.ply").string() + "\"").code, 0);
  std::ofstream(dir_ / "file.txt") << "x";
  const CliResult w = run("example sphere --levels 1 -o \"" + (dir_ / "file.txt" / "x.ply").string() + "\"");
  EXPECT_EQ(w.code, 2);
  EXPECT_EQ(w.err, "rugosa: error: " + (dir_ / "file.txt" / "x.ply").string() + ": cannot create the folder " +
                       (dir_ / "file.txt").string() + ": Not a directory\n");
  EXPECT_EQ(run("example sphere --levels 1 -o \"" + (dir_ / "x.xyz").string() + "\"").err,
            "rugosa: error: " + (dir_ / "x.xyz").string() + ": unknown output format (use .off, .obj, .ply or .stl)\n");
  EXPECT_EQ(run("--help").code, 0);
}
