// rugosa remesh: any manifold triangle mesh into a semi-regular one, with a quality report.

#include "commands.hpp"
#include "remesh_report.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/validation.hpp>

#include <fmt/format.h>
#include <memory>

namespace rugosa::cli {

void add_remesh_command(CLI::App& app) {
  struct Settings {
    std::string input, output;
    RemeshFlags remesh;
    bool json = false, triangulate = false;
  };
  auto s = std::make_shared<Settings>();
  CLI::App* cmd = app.add_subcommand(
      "remesh", "Remesh any manifold triangle mesh into a semi-regular mesh of about its size, with a quality report");
  cmd->add_option("input", s->input, "Mesh to remesh")->required();
  cmd->add_option("-o,--output", s->output, "Semi-regular mesh to write (OFF, OBJ, PLY, STL)")->required();
  add_remesh_flags(cmd, s->remesh, "");
  cmd->add_flag("--json", s->json, "Print the quality report as one JSON object");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->callback([s] {
    prepare_mesh_output(s->output);
    const MeshFile file = read_mesh(s->input, {.triangulate = s->triangulate});
    const TriangleMesh input = remesh_input(file, s->input, s->remesh);
    const RemeshResult r = remesh_with_progress(input, file, s->input, s->remesh.options());
    nlohmann::ordered_json report = remesh_report(input, r, s->remesh.targets(input.num_faces()));
    // The paper's setting, a Butterfly-built normal mesh analysed by midpoints: how tangential its details are
    // to the default analysis.
    if (s->remesh.predict != "midpoint")
      report["tangential_percent_under_midpoint_analysis"] = tangential_percent(r.mesh, Prediction::Midpoint);
    check_targets(report, s->input, s->remesh);
    write_mesh(s->output, r.mesh);
    if (s->json)
      fmt::print("{}\n", report.dump(2));
    else
      fmt::print("{}: remeshed into {}\n{}", s->input, s->output, remesh_report_text(report));
  });
}

}  // namespace rugosa::cli
