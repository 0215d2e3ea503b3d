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
    int levels = 4;
    std::size_t base_faces = 0;
    std::size_t max_faces = RemeshOptions{}.max_faces;
    double max_hausdorff = 0.5;
    int unfold_rounds = RemeshOptions{}.unfold_rounds;
    bool json = false, triangulate = false;
  };
  auto s = std::make_shared<Settings>();
  CLI::App* cmd = app.add_subcommand("remesh", "Remesh any manifold triangle mesh into a semi-regular mesh");
  cmd->add_option("input", s->input, "Mesh to remesh")->required();
  cmd->add_option("-o,--output", s->output, "Semi-regular mesh to write (OFF, OBJ, PLY, STL)")->required();
  cmd->add_option("--levels", s->levels, "Rounds of 1-to-4 subdivision over the base mesh")
      ->default_val(4)
      ->check(CLI::Range(1, 8));
  cmd->add_option("--base-faces", s->base_faces,
                  "Faces of the base mesh (default: the input's faces / 16 within --max-faces, doubled while "
                  "--max-hausdorff is not met)");
  cmd->add_option("--max-faces", s->max_faces,
                  "Most faces of the output: the automatic base fits it, a larger --base-faces is refused")
      ->default_val(RemeshOptions{}.max_faces)
      ->check(CLI::Range(std::size_t{1}, kMaxRemeshFaces));
  cmd->add_option("--max-hausdorff", s->max_hausdorff,
                  "Target Hausdorff distance in % of the bounding-box diagonal for the automatic base (0: one try)")
      ->default_val(0.5)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--unfold-rounds", s->unfold_rounds,
                  "While faces are flipped: rounds of keeping the input around the base faces they descend from and "
                  "remeshing again (each about as long as one remeshing; the result with the fewest flipped faces is "
                  "kept)")
      ->default_val(RemeshOptions{}.unfold_rounds)
      ->check(CLI::Range(0, 16));
  cmd->add_flag("--json", s->json, "Print the quality report as one JSON object");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->callback([s] {
    prepare_mesh_output(s->output);
    const MeshFile file = read_mesh(s->input, {.triangulate = s->triangulate});
    const RemeshResult r = remesh_with_progress(file, s->input,
                                                {.levels = s->levels,
                                                 .base_faces = s->base_faces,
                                                 .max_hausdorff_percent = s->max_hausdorff,
                                                 .max_faces = s->max_faces,
                                                 .unfold_rounds = s->unfold_rounds});
    write_mesh(s->output, r.mesh);
    const nlohmann::ordered_json report = remesh_report(file.mesh, r, s->levels);
    if (s->json)
      fmt::print("{}\n", report.dump(2));
    else
      fmt::print("{}: remeshed into {}\n{}", s->input, s->output, remesh_report_text(report));
  });
}

}  // namespace rugosa::cli
