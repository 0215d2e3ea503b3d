#include "remesh_report.hpp"

#include "commands.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/validation.hpp>

#include <fmt/format.h>
#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <memory>

namespace rugosa::cli {

RemeshOptions RemeshFlags::options() const {
  return {.levels = levels,
          .base_faces = base_faces,
          .faces = faces,
          .max_hausdorff_percent = max_hausdorff,
          .max_faces = max_faces,
          .unfold_rounds = unfold_rounds,
          .predict = parse_prediction(predict)};
}

RemeshTargets RemeshFlags::targets(std::size_t input_faces) const {
  RemeshTargets t;
  if (max_hausdorff > 0) t.max_percent = max_hausdorff;
  t.faces = faces > 0 ? faces : base_faces == 0 && levels == 0 ? input_faces : 0;
  return t;
}

void add_remesh_flags(CLI::App* cmd, RemeshFlags& f, const std::string& prefix) {
  cmd->add_option("--" + prefix + "levels", f.levels,
                  "Rounds of 1-to-4 subdivision over the base mesh (default: automatic, up to 4, leaving the base at "
                  "least 256 faces)")
      ->check(CLI::Range(0, 8));
  cmd->add_option("--" + prefix + "faces", f.faces,
                  "Faces the remeshing should have (default: as many as the input)")
      ->check(CLI::Range(std::size_t{1}, kMaxRemeshFaces));
  cmd->add_option("--base-faces", f.base_faces,
                  "Faces of the base mesh (default: the faces asked for over 4^levels; with it, the levels default "
                  "to what keeps the output within twice the input's size)");
  cmd->add_option("--max-faces", f.max_faces, "Most faces of the remeshing: larger requests are refused")
      ->default_val(RemeshOptions{}.max_faces)
      ->check(CLI::Range(std::size_t{1}, kMaxRemeshFaces));
  cmd->add_option("--max-hausdorff", f.max_hausdorff,
                  "Target Hausdorff distance in % of the bounding-box diagonal: while it is missed, the automatic base "
                  "gets four times finer and one level fewer (0: one try)")
      ->default_val(RemeshOptions{}.max_hausdorff_percent)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--unfold-rounds", f.unfold_rounds,
                  "While faces are flipped: rounds of keeping the input as it is around them and remeshing again (the "
                  "kept parts are not semi-regular at the input's scale)")
      ->default_val(RemeshOptions{}.unfold_rounds)
      ->check(CLI::Range(0, 16));
  cmd->add_option("--" + prefix + "predict", f.predict,
                  "Prediction the new vertices start from before moving along the normal: midpoint (the analysis's "
                  "default, whose coefficients then lie along the normal), or zorin/butterfly/compact (the paper's "
                  "Butterfly-built normal meshes)")
      ->default_val("midpoint")
      ->check(CLI::IsMember({"midpoint", "butterfly", "zorin", "compact"}));
  cmd->add_flag("--strict", f.strict,
                "Exit 3, writing nothing, when the remeshing misses a target (Hausdorff 0.5% max and 0.05% RMS of the "
                "diagonal, no flipped face, edge lengths within 2.5x, details at most 5% tangential, topology kept)");
  cmd->add_flag("--drop-outliers", f.drop_outliers,
                "Remove the faces of vertices far outside the rest of the mesh (over 100 times its size away) "
                "instead of refusing the mesh");
}

TriangleMesh remesh_input(const MeshFile& file, const std::string& source, const RemeshFlags& flags) {
  const std::vector<Index> far = far_outliers(file.mesh);
  if (far.empty()) return file.mesh;
  const Index first = far[0] + static_cast<Index>(first_index_of(file.format));
  const Vec3& p = file.mesh.positions[far[0]];
  if (!flags.drop_outliers)
    throw MeshError(fmt::format("{}: vertex {} at ({:.3g}, {:.3g}, {:.3g}) lies more than 100 times the size of the "
                                "rest of the mesh away from it{}: an outlier (--drop-outliers removes its faces)",
                                source, first, p.x(), p.y(), p.z(),
                                far.size() > 1 ? fmt::format(", with {} more", far.size() - 1) : ""));
  TriangleMesh kept = without_vertices(file.mesh, far);
  std::fprintf(stderr, "rugosa: %s: dropped %s far outside the rest (vertex %u first) and %s\n", source.c_str(),
               count_of(far.size(), "vertex").c_str(), first,
               count_of(file.mesh.num_faces() - kept.num_faces(), "face").c_str());
  if (kept.num_faces() == 0) throw MeshError(source + ": no faces left once the outliers are dropped");
  return kept;
}

void check_targets(const nlohmann::ordered_json& report, const std::string& source, const RemeshFlags& flags) {
  const auto& missed = report["missed_targets"];
  for (const auto& m : missed)
    std::fprintf(stderr, "rugosa: %s: the remeshing misses a target: %s\n", source.c_str(),
                 m.get<std::string>().c_str());
  if (flags.strict && !missed.empty())
    throw TargetsMissed(fmt::format("{}: the remeshing misses {} (--strict): nothing written", source,
                                    count_of(missed.size(), "target")));
}

RemeshResult remesh_with_progress(const TriangleMesh& input, const MeshFile& file, const std::string& source,
                                  RemeshOptions options) {
  require_manifold(input, source, first_index_of(file.format));  // here, for a message with the file name; remesh() need not check again
  options.check_manifold = false;
  // Shown once the remeshing has taken a second: a small mesh with many folds can take longer than a large
  // smooth one, so the input's size does not tell.
  const bool tty = isatty(fileno(stderr)) != 0;
  struct State {
    int last = -1;  // the percentage shown last
    int attempt = 1;
    std::chrono::steady_clock::time_point attempt_start = std::chrono::steady_clock::now();
  };
  auto state = std::make_shared<State>();
  const auto start = std::chrono::steady_clock::now();
  auto slow = [start] { return std::chrono::steady_clock::now() - start >= std::chrono::seconds(1); };
  options.restarted = [tty, state, slow](const std::string& why) {
    ++state->attempt;
    state->attempt_start = std::chrono::steady_clock::now();
    if (!slow()) return;
    std::fprintf(stderr, "%srugosa: %s\n", tty && state->last >= 0 && state->last < 100 ? "\n" : "", why.c_str());
    state->last = -1;
  };
  options.progress = [tty, state, slow](double f) {
    const int pc = static_cast<int>(f * 100);
    if (!slow() || pc == state->last || (!tty && pc / 25 == state->last / 25 && pc != 100)) return;
    state->last = pc;
    const int bar = pc * 30 / 100;
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - state->attempt_start).count();
    const std::string left = f > 0.05 && f < 1 ? fmt::format(", about {:.0f} s left", spent * (1 - f) / f) : "";
    std::fprintf(stderr, "%srugosa: remeshing, attempt %d [%.*s%*s] %3d%%%s%s", tty ? "\r" : "", state->attempt,
                 bar, "##############################", 30 - bar, "", pc, left.c_str(),
                 tty && pc < 100 ? "\x1b[K" : "\n");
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

RemeshResult reuse_remeshing(const TriangleMesh& original, const std::string& path, bool triangulate) {
  const MeshFile file = read_mesh(path, {.triangulate = triangulate});
  SubdivisionHierarchy h;
  try {
    h = recover_hierarchy(file.mesh);
  } catch (const MeshError& e) {
    throw MeshError(path + ": " + e.what());
  }
  if (h.depth() == 0) throw MeshError(path + ": no subdivision levels, so not a remeshing (--remesh makes one)");
  RemeshResult r;
  r.levels = h.depth();
  r.base.triangles = h.levels[0].triangles;
  for (Index v = 0; v < h.levels[0].num_vertices; ++v) r.base.positions.push_back(file.mesh.positions[h.vertex_order[v]]);
  r.quality = remesh_quality(original, file.mesh);
  r.tangential_percent = tangential_percent(file.mesh);
  r.attempts = 0;
  r.mesh = file.mesh;
  return r;
}

nlohmann::ordered_json remesh_report(const TriangleMesh& input, const RemeshResult& r, const RemeshTargets& targets,
                                     int recovered_levels) {
  const ValidationReport vi = validate(input), vo = validate(r.mesh);
  if (recovered_levels < 0) recovered_levels = recover_hierarchy(r.mesh).depth();
  auto topology = [](const ValidationReport& v) {
    return nlohmann::ordered_json{{"genus", v.genus}, {"components", v.components}, {"boundary_loops", v.boundary_loops}};
  };
  const RemeshQuality& q = r.quality;
  std::vector<std::string> missed = r.missed_targets(targets);
  if (vi.genus != vo.genus || vi.components != vo.components || vi.boundary_loops != vo.boundary_loops)
    missed.push_back(fmt::format("topology changed: genus {}, {}, {} (input: genus {}, {}, {})", vo.genus,
                                 count_of(vo.components, "component"), count_of(vo.boundary_loops, "boundary loop"),
                                 vi.genus, count_of(vi.components, "component"),
                                 count_of(vi.boundary_loops, "boundary loop")));
  return {{"input", {{"vertices", input.num_vertices()}, {"faces", input.num_faces()}}},
          {"levels", r.levels},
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
          {"edge_length_ratio", q.edge_length_ratio},
          {"tangential_percent", r.tangential_percent},
          {"new_vertices", {{"along_normal", r.along_normal}, {"closest_point", r.closest_point},
                            {"relaxed", r.relaxed}, {"kept_prediction", r.kept_prediction},
                            {"midpoint", r.midpoint}}},
          {"topology", {{"input", topology(vi)}, {"output", topology(vo)}}},
          {"missed_targets", missed}};
}

std::string remesh_report_text(const nlohmann::ordered_json& j) {
  const auto& hd = j["hausdorff_percent_of_diagonal"];
  const auto& ti = j["topology"]["input"];
  const auto& to = j["topology"]["output"];
  return fmt::format(
      "  {} over a base of {}: {} vertices, {} faces (rugosa info finds {})\n"
      "  Hausdorff distance: max {:.4f}% (input to output {:.4f}%, output to input {:.4f}%), RMS {:.4f}% "
      "of the bounding-box diagonal\n"
      "  flipped faces {}, degenerate faces {}; edge lengths within {:.2f}x (95th over 5th percentile), "
      "details {:.2f}% tangential\n"
      "  new vertices: {} along the normal, {} at the closest point, {} relaxed, {} kept at the "
      "prediction, {} at the edge midpoint\n"
      "  topology: genus {}, components {}, boundary loops {} (input: {}, {}, {})\n",
      count_of(j["levels"].get<std::size_t>(), "level"),
      count_of(j["base"]["faces"].get<std::size_t>(), "face"), j["output"]["vertices"].get<std::size_t>(),
      j["output"]["faces"].get<std::size_t>(), count_of(j["recovered_levels"].get<std::size_t>(), "level"),
      hd["max"].get<double>(), hd["input_to_output_max"].get<double>(),
      hd["output_to_input_max"].get<double>(), hd["rms"].get<double>(), j["flipped_faces"].get<std::size_t>(),
      j["degenerate_faces"].get<std::size_t>(), j["edge_length_ratio"].get<double>(),
      j["tangential_percent"].get<double>(), j["new_vertices"]["along_normal"].get<std::size_t>(),
      j["new_vertices"]["closest_point"].get<std::size_t>(), j["new_vertices"]["relaxed"].get<std::size_t>(),
      j["new_vertices"]["kept_prediction"].get<std::size_t>(),
      j["new_vertices"]["midpoint"].get<std::size_t>(), to["genus"].get<long>(),
      to["components"].get<std::size_t>(), to["boundary_loops"].get<std::size_t>(), ti["genus"].get<long>(),
      ti["components"].get<std::size_t>(), ti["boundary_loops"].get<std::size_t>());
}

}  // namespace rugosa::cli
