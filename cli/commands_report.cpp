// rugosa report: the HTML report of an existing `rugosa segment` output folder.

#include "commands.hpp"
#include "report.hpp"

#include <rugosa/output_folder.hpp>

#include <cctype>
#include <fmt/format.h>
#include <memory>

namespace rugosa::cli {

std::string up_axis(std::string v) {
  for (char& c : v) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return v.size() == 1 ? "+" + v : v;
}

void add_report_command(CLI::App& app) {
  struct Settings {
    std::string dir;
    std::size_t max_input_faces = ReportOptions{}.max_input_faces;
    std::string up = "+Y";
  };
  auto s = std::make_shared<Settings>();
  CLI::App* cmd = app.add_subcommand(
      "report", "Write DIR/report.html (3-D viewer, roughness maps, histograms, tables) for a `rugosa segment` folder");
  cmd->add_option("dir", s->dir, "Output folder of rugosa segment")->required();
  cmd->add_option("--max-input-faces", s->max_input_faces, "Show the input mesh in the viewer up to this many faces")
      ->default_val(s->max_input_faces);
  cmd->add_option("--up", s->up, "The viewer's initial up axis (+Y +Z +X -Y -Z -X; the page has a selector)")
      ->default_val("+Y")
      ->transform(up_axis);
  cmd->callback([s] {
    const auto path = write_report(s->dir, {.max_input_faces = s->max_input_faces, .up = s->up});
    record_output_file(s->dir, "report.html");
    fmt::print("{}: open it in a browser (it works offline)\n", path.string());
  });
}

}  // namespace rugosa::cli
