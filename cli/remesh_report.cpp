#include "remesh_report.hpp"

#include "commands.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/validation.hpp>

#include <fmt/format.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <memory>

namespace rugosa::cli {

RemeshResult remesh_with_progress(const MeshFile& file, const std::string& source, RemeshOptions options) {
  const TriangleMesh& input = file.mesh;
  require_manifold(input, source, first_index_of(file.format));  // here, for a message with the file name; remesh() need not check again
  options.check_manifold = false;
  // Shown once the remeshing has taken a second: a small mesh with many folds can take longer than a large
  // smooth one, so the input's size does not tell.
  const bool tty = isatty(fileno(stderr)) != 0;
  auto last = std::make_shared<int>(-1);  // the percentage shown last
  const auto start = std::chrono::steady_clock::now();
  auto slow = [start] { return std::chrono::steady_clock::now() - start >= std::chrono::seconds(1); };
  options.restarted = [tty, last, slow](const std::string& why) {
    if (!slow()) return;
    std::fprintf(stderr, "%srugosa: %s\n", tty && *last >= 0 && *last < 100 ? "\n" : "", why.c_str());
    *last = -1;
  };
  options.progress = [tty, last, slow](double f) {
    const int pc = static_cast<int>(f * 100);
    if (!slow() || pc == *last || (!tty && pc / 25 == *last / 25 && pc != 100)) return;
    *last = pc;
    const int bar = pc * 30 / 100;
    std::fprintf(stderr, "%srugosa: remeshing [%.*s%*s] %3d%%%s", tty ? "\r" : "", bar,
                 "##############################", 30 - bar, "", pc, tty && pc < 100 ? "" : "\n");
    std::fflush(stderr);
  };
  try {
    return remesh(input, options);
  } catch (const MeshError& e) {
    throw MeshError(source + ": " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(source + ": " + e.what());
  }
}

nlohmann::ordered_json remesh_report(const TriangleMesh& input, const RemeshResult& r, int levels,
                                     int recovered_levels) {
  const ValidationReport vi = validate(input), vo = validate(r.mesh);
  if (recovered_levels < 0) recovered_levels = recover_hierarchy(r.mesh).depth();
  auto topology = [](const ValidationReport& v) {
    return nlohmann::ordered_json{{"genus", v.genus}, {"components", v.components}, {"boundary_loops", v.boundary_loops}};
  };
  const RemeshQuality& q = r.quality;
  return {{"levels", levels},
          {"recovered_levels", recovered_levels},
          {"base",
           {{"vertices", r.base.num_vertices()},
            {"faces", r.base.num_faces()},
            {"attempts", r.attempts},
            {"unfolded", r.unfolded}}},
          {"output", {{"vertices", r.mesh.num_vertices()}, {"faces", r.mesh.num_faces()}}},
          {"hausdorff_percent_of_diagonal",
           {{"max", q.max_percent},
            {"rms", q.rms_percent},
            {"input_to_output_max", q.input_to_output_max_percent},
            {"output_to_input_max", q.output_to_input_max_percent}}},
          {"diagonal", q.diagonal},
          {"flipped_faces", q.flipped_faces},
          {"degenerate_faces", q.degenerate_faces},
          {"new_vertices", {{"along_normal", r.along_normal}, {"closest_point", r.closest_point},
                            {"relaxed", r.relaxed}, {"kept_prediction", r.kept_prediction},
                            {"midpoint", r.midpoint}}},
          {"topology", {{"input", topology(vi)}, {"output", topology(vo)}}}};
}

std::string remesh_report_text(const nlohmann::ordered_json& j) {
  const auto& hd = j["hausdorff_percent_of_diagonal"];
  const auto& ti = j["topology"]["input"];
  const auto& to = j["topology"]["output"];
  return fmt::format(
      "  {} over a base of {}: {} vertices, {} faces (rugosa info finds {})\n"
      "  Hausdorff distance: max {:.4f}% (input to output {:.4f}%, output to input {:.4f}%), RMS {:.4f}% "
      "of the bounding-box diagonal\n"
      "  flipped faces {}, degenerate faces {}\n"
      "  new vertices: {} along the normal, {} at the closest point, {} relaxed, {} kept at the "
      "prediction, {} at the edge midpoint\n"
      "  topology: genus {}, components {}, boundary loops {} (input: {}, {}, {})\n",
      count_of(j["levels"].get<std::size_t>(), "level"),
      count_of(j["base"]["faces"].get<std::size_t>(), "face"), j["output"]["vertices"].get<std::size_t>(),
      j["output"]["faces"].get<std::size_t>(), count_of(j["recovered_levels"].get<std::size_t>(), "level"),
      hd["max"].get<double>(), hd["input_to_output_max"].get<double>(),
      hd["output_to_input_max"].get<double>(), hd["rms"].get<double>(), j["flipped_faces"].get<std::size_t>(),
      j["degenerate_faces"].get<std::size_t>(), j["new_vertices"]["along_normal"].get<std::size_t>(),
      j["new_vertices"]["closest_point"].get<std::size_t>(), j["new_vertices"]["relaxed"].get<std::size_t>(),
      j["new_vertices"]["kept_prediction"].get<std::size_t>(),
      j["new_vertices"]["midpoint"].get<std::size_t>(), to["genus"].get<long>(),
      to["components"].get<std::size_t>(), to["boundary_loops"].get<std::size_t>(), ti["genus"].get<long>(),
      ti["components"].get<std::size_t>(), ti["boundary_loops"].get<std::size_t>());
}

}  // namespace rugosa::cli
