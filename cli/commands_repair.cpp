// rugosa repair: a mesh the pipeline refuses (non-manifold, duplicate or degenerate faces, seams) made manifold,
// with what was changed.

#include "commands.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>
#include <rugosa/repair.hpp>
#include <rugosa/validation.hpp>

#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>

namespace rugosa::cli {
namespace {

struct RepairSettings {
  std::string input, output;
  bool json = false, triangulate = false;
};

void run_repair(const RepairSettings& s) {
  prepare_mesh_output(s.output);
  const MeshFile file = read_mesh(s.input, {.triangulate = s.triangulate});
  RepairResult r;
  try {
    r = repair(file.mesh);
  } catch (const MeshError& e) {
    throw MeshError(s.input + ": " + e.what());
  }
  WriteOptions w;
  w.precision = file.precision;
  write_mesh(s.output, r.mesh, {}, w);
  const RepairReport& p = r.report;
  const std::pair<const char*, std::size_t> steps[] = {
      {"removed_degenerate_faces", p.removed_degenerate_faces},
      {"removed_duplicate_faces", p.removed_duplicate_faces},
      {"removed_isolated_vertices", p.removed_isolated_vertices},
      {"reoriented_faces", p.reoriented_faces},
      {"split_vertices", p.split_vertices},
      {"stitched_edges", p.stitched_edges}};
  if (s.json) {
    nlohmann::ordered_json j = {{"input", s.input},
                                {"output", s.output},
                                {"input_vertices", file.mesh.num_vertices()},
                                {"input_faces", file.mesh.num_faces()},
                                {"vertices", r.mesh.num_vertices()},
                                {"faces", r.mesh.num_faces()}};
    for (const auto& [name, n] : steps) j[name] = n;
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("{}: repaired into {} ({}, {}; was {}, {})\n", s.input, s.output,
             count_of(r.mesh.num_vertices(), "vertex"), count_of(r.mesh.num_faces(), "face"),
             count_of(file.mesh.num_vertices(), "vertex"), count_of(file.mesh.num_faces(), "face"));
  const char* words[] = {"faces with a repeated vertex removed",
                         "duplicate faces removed", "isolated vertices removed", "faces turned over to agree with "
                         "their neighbours", "vertices split where separate fans or sheets met",
                         "boundary edge pairs stitched (seams)"};
  for (std::size_t k = 0; k < std::size(steps); ++k)
    if (steps[k].second > 0) fmt::print("  {}: {}\n", words[k], steps[k].second);
  if (!p.changed()) fmt::print("  nothing to repair\n");
}

}  // namespace

void add_repair_command(CLI::App& app) {
  auto s = std::make_shared<RepairSettings>();
  CLI::App* cmd = app.add_subcommand(
      "repair", "Make a broken mesh manifold: drop degenerate and duplicate faces, orient, split non-manifold "
                "vertices and edges, stitch seams");
  cmd->add_option("input", s->input, "Mesh file")->required();
  cmd->add_option("-o,--output", s->output, "Repaired mesh (.off .obj .ply .stl)")->required();
  cmd->add_flag("--json", s->json, "Print what was changed as one JSON object");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->callback([s] { run_repair(*s); });
}

}  // namespace rugosa::cli
