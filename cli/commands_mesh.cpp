// Subcommands on plain meshes: info, check, convert, example, roughen.

#include "commands.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/output_folder.hpp>
#include <rugosa/remesh.hpp>
#include <rugosa/roughness.hpp>
#include <rugosa/topology.hpp>
#include <rugosa/validation.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

namespace rugosa::cli {

void add_triangulate_flag(CLI::App* cmd, bool& triangulate) {
  cmd->add_flag("--triangulate", triangulate,
                "Split polygons into triangles instead of refusing them: quads along the shorter diagonal, other "
                "simple polygons by ear clipping");
}

void add_coefficient_scale_option(CLI::App* cmd, std::string& scale) {
  cmd->add_option("--coefficient-scale", scale,
                  "local: each wavelet coefficient rescaled to its level's mean edge length before the norm "
                  "measures, so that triangle size does not show in them; paper: as they are")
      ->check(CLI::IsMember({"local", "paper"}))
      ->default_val("local");
}

void add_overwrite_flag(CLI::App* cmd, bool& overwrite) {
  cmd->add_flag("--overwrite", overwrite,
                "Write into a non-empty folder that rugosa did not write (its other files are left alone); a folder "
                "rugosa wrote is always replaced: the files of its last run are removed first");
}

void prepare_mesh_output(const std::string& path) {
  if (!format_from_extension(path))
    throw InvalidArgument(fmt::format("{}: unknown output format (use .off, .obj, .ply or .stl)", path));
  prepare_output_file(path);
}

std::string count_of(std::size_t n, const std::string& noun) {
  if (n == 1) return "1 " + noun;
  if (noun.ends_with("vertex")) return fmt::format("{} {}ices", n, noun.substr(0, noun.size() - 2));
  return fmt::format("{} {}s", n, noun);
}

MeshError no_levels_error(const std::string& path, const TriangleMesh& mesh, const SubdivisionHierarchy& h) {
  const std::string why = path + ": 0 subdivision levels: " + h.stop_reason;
  return MeshError(mesh.num_faces() == 0 ? why
                                         : why + "; remesh it first (rugosa remesh " + path + " -o OUT.ply)");
}

namespace {

const char* format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::Off: return "off";
    case MeshFormat::Obj: return "obj";
    case MeshFormat::Ply: return "ply";
    case MeshFormat::Stl: return "stl";
  }
  return "?";
}

// Over the distinct edges, numbered as build_topology() does (the edges alone: a third of its cost).
double mean_edge_length(const TriangleMesh& mesh) {
  const std::vector<std::array<Index, 2>> edges = number_edges(mesh.triangles, mesh.num_vertices()).edges;
  if (edges.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& e : edges) sum += (mesh.positions[e[0]] - mesh.positions[e[1]]).norm();
  return sum / static_cast<double>(edges.size());
}

struct InfoSettings {
  std::string mesh;
  bool json = false;
  bool triangulate = false;
  int max_levels = -1;
};

void run_info(const InfoSettings& s) {
  const MeshFile file = read_mesh(s.mesh, {.triangulate = s.triangulate});
  const TriangleMesh& mesh = file.mesh;
  const ValidationReport r = validate(mesh, first_index_of(file.format));
  const BoundingBox box = bounding_box(mesh);
  const double mel = r.out_of_range_indices == 0 ? mean_edge_length(mesh) : 0.0;
  nlohmann::ordered_json j;
  j["file"] = s.mesh;
  j["format"] = format_name(file.format);
  j["precision"] = file.precision == Precision::Float32 ? "float32" : "float64";
  j["vertices"] = mesh.num_vertices();
  j["faces"] = mesh.num_faces();
  j["edges"] = r.edges;
  j["components"] = r.components;
  j["boundary_loops"] = r.boundary_loops;
  j["genus"] = r.genus;
  j["manifold"] = r.manifold();
  if (mesh.num_vertices() > 0)
    j["bbox"] = {{"min", {box.min.x(), box.min.y(), box.min.z()}},
                 {"max", {box.max.x(), box.max.y(), box.max.z()}},
                 {"diagonal", box.diagonal()}};
  else
    j["bbox"] = nullptr;
  j["mean_edge_length"] = mel;
  j["problems"] = {{"nonmanifold_edges", r.nonmanifold_edges},
                   {"nonmanifold_vertices", r.nonmanifold_vertices},
                   {"degenerate_faces", r.degenerate_faces},
                   {"zero_area_faces", r.zero_area_faces},
                   {"duplicate_faces", r.duplicate_faces},
                   {"inconsistent_orientation_edges", r.inconsistent_orientation_edges},
                   {"isolated_vertices", r.isolated_vertices},
                   {"first", r.first_problem}};
  if (file.polygons_split > 0) j["polygons_split"] = file.polygons_split;
  SubdivisionHierarchy h;
  if (r.manifold()) {
    h = recover_hierarchy(mesh, {.max_levels = s.max_levels, .check_manifold = false});  // validated above
    j["subdivision_levels"] = h.depth();
    nlohmann::ordered_json levels = nlohmann::ordered_json::array();
    for (int l = 0; l <= h.depth(); ++l)
      levels.push_back({{"level", l},
                        {"vertices", h.levels[l].num_vertices},
                        {"edges", h.levels[l].num_edges},
                        {"faces", h.levels[l].triangles.size()}});
    j["levels"] = levels;
    j["component_levels"] = h.component_levels;
    j["hierarchy_stop"] = h.stop_reason;
  } else {
    j["subdivision_levels"] = 0;
    j["hierarchy_stop"] = "not a manifold mesh";
  }
  if (s.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  fmt::print("{}: {} mesh, {} coordinates\n", s.mesh, format_name(file.format),
             file.precision == Precision::Float32 ? "float32" : "float64");
  fmt::print("  vertices        {}\n  faces           {}\n  edges           {}\n", mesh.num_vertices(),
             mesh.num_faces(), r.edges);
  fmt::print("  components      {}\n  boundary loops  {}\n  genus           {}\n", r.components, r.boundary_loops,
             r.genus);
  fmt::print("  manifold        {}\n", r.manifold() ? "yes" : "no: " + r.first_problem);
  if (mesh.num_vertices() > 0)
    fmt::print("  bounding box    ({:.6g}, {:.6g}, {:.6g}) to ({:.6g}, {:.6g}, {:.6g}), diagonal {:.6g}\n",
               box.min.x(), box.min.y(), box.min.z(), box.max.x(), box.max.y(), box.max.z(), box.diagonal());
  fmt::print("  mean edge       {:.6g}\n", mel);
  if (!r.manifold()) {
    fmt::print("  subdivision levels 0 (not a manifold mesh)\n");
  } else if (h.depth() == 0 && mesh.num_faces() == 0) {
    fmt::print("  subdivision levels 0: {}\n", h.stop_reason);
  } else if (h.depth() == 0) {
    fmt::print("  subdivision levels 0: {}\n    not semi-regular: `rugosa remesh {} -o OUT.ply` makes a semi-regular "
               "copy,\n    `rugosa segment {} --remesh -o DIR` segments one and carries the labels back\n",
               h.stop_reason, s.mesh, s.mesh);
  } else {
    fmt::print("  subdivision levels {}{}\n", h.depth(), h.stop_reason.empty() ? "" : " (" + h.stop_reason + ")");
    for (int l = 0; l <= h.depth(); ++l)
      fmt::print("    level {}: {}, {}, {}\n", l, count_of(h.levels[l].num_vertices, "vertex"),
                 count_of(h.levels[l].num_edges, "edge"), count_of(h.levels[l].triangles.size(), "face"));
  }
  if (h.component_levels.size() > 1) fmt::print("  levels of each component {}\n", fmt::join(h.component_levels, ", "));
  if (r.isolated_vertices) fmt::print("  isolated vertices {}\n", r.isolated_vertices);
  if (r.zero_area_faces) fmt::print("  zero-area faces {}\n", r.zero_area_faces);
  if (r.inconsistent_orientation_edges)
    fmt::print("  edges with inconsistent orientation {}\n", r.inconsistent_orientation_edges);
}

struct ConvertSettings {
  std::string input, output;
  bool ascii = false, single = false, triangulate = false, no_validate = false;
  std::optional<std::uint32_t> shuffle_seed;
};

void run_convert(const ConvertSettings& s) {
  prepare_mesh_output(s.output);
  const MeshFormat out = *format_from_extension(s.output);
  if (s.ascii && out != MeshFormat::Ply && out != MeshFormat::Stl)
    throw InvalidArgument(s.output + ": --ascii chooses between ASCII and binary PLY or STL; OFF and OBJ are always text");
  if (s.single && out != MeshFormat::Ply)
    throw InvalidArgument(s.output + ": --float writes PLY coordinates as float32; " +
                          (out == MeshFormat::Stl ? "STL always has float32 coordinates"
                                                  : "OFF and OBJ are text, written with the shortest exact digits"));
  const MeshFile file = read_mesh(s.input, {.triangulate = s.triangulate});
  if (!s.no_validate) require_manifold(file.mesh, s.input, first_index_of(file.format));
  WriteOptions w;
  w.binary = !s.ascii;
  w.precision = s.single ? Precision::Float32 : file.precision;
  write_mesh(s.output, s.shuffle_seed ? shuffled(file.mesh, *s.shuffle_seed) : file.mesh, {}, w);
}

struct ExampleSettings {
  std::string shape, output;
  ExampleOptions options;
};

void run_example(const ExampleSettings& s) {
  prepare_mesh_output(s.output);
  const Example ex = make_example(parse_example_shape(s.shape), s.options);
  std::filesystem::path truth = s.output;
  truth.replace_extension(".truth.seg");
  write_mesh(s.output, ex.mesh);
  write_labels(truth, ex.face_truth);
  fmt::print("wrote {} ({}, {}, {}) and {}\n", s.output, count_of(ex.mesh.num_vertices(), "vertex"),
             count_of(ex.mesh.num_faces(), "face"), count_of(ex.levels, "level"), truth.string());
}

struct RoughenSettings {
  std::string mesh, output;
  RoughenOptions options;
  std::string dense_axis = "x", rough_axis = "y";
  bool triangulate = false;
};

void run_roughen(RoughenSettings s) {
  const MeshFile file = read_mesh(s.mesh, {.triangulate = s.triangulate});
  prepare_mesh_output(s.output);
  s.options.dense_axis = s.dense_axis[0] - 'x';
  s.options.rough_axis = s.rough_axis[0] - 'x';
  RoughenedMesh r;
  try {
    r = roughen(file.mesh, s.options);
  } catch (const MeshError& e) {
    throw MeshError(s.mesh + ": " + e.what());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(s.mesh + ": " + e.what());
  }
  std::filesystem::path truth = s.output;
  truth.replace_extension(".truth.seg");
  write_mesh(s.output, r.mesh);
  write_labels(truth, r.face_truth);
  fmt::print("wrote {} ({}, {}; noise of {:.4g} on the rough side) and {}\n", s.output,
             count_of(r.mesh.num_vertices(), "vertex"), count_of(r.mesh.num_faces(), "face"), r.amplitude,
             truth.string());
}

struct CheckSettings {
  std::string mesh, stage = "pipeline";
  bool triangulate = false;
};

// Answers for a stage of the pipeline: what segment, analyze or remesh would refuse, they refuse here.
void run_check(const CheckSettings& s) {
  const MeshFile file = read_mesh(s.mesh, {.triangulate = s.triangulate});
  const TriangleMesh& m = file.mesh;
  require_manifold(m, s.mesh, first_index_of(file.format));
  if (m.num_faces() == 0)
    throw MeshError(s.mesh + ": no faces (" + count_of(m.num_vertices(), "vertex") +
                    "): rugosa analyses surfaces, not point clouds");
  const std::string counts = count_of(m.num_vertices(), "vertex") + ", " + count_of(m.num_faces(), "face");
  if (s.stage == "remesh") {
    try {
      check_remesh_input(m);
    } catch (const MeshError& e) {
      throw MeshError(s.mesh + ": " + e.what());
    }
    fmt::print("{}: ok for remesh ({})\n", s.mesh, counts);
    return;
  }
  const SubdivisionHierarchy h = recover_hierarchy(m, {.check_manifold = false});
  if (h.depth() > 0) {
    if (s.stage != "analyze") {
      try {
        roughness_length_scale(m);
      } catch (const MeshError& e) {
        throw MeshError(s.mesh + ": " + e.what());
      }
    }
    fmt::print("{}: ok ({}, {})\n", s.mesh, counts, count_of(h.depth(), "subdivision level"));
    return;
  }
  if (s.stage != "pipeline") throw no_levels_error(s.mesh, m, h);
  try {
    check_remesh_input(m);
  } catch (const MeshError& e) {
    throw MeshError(s.mesh + ": 0 subdivision levels (" + h.stop_reason + ") and it cannot be remeshed: " + e.what());
  }
  fmt::print("{}: ok for segment --remesh and remesh ({}; 0 subdivision levels: {})\n", s.mesh, counts,
             h.stop_reason);
}

struct CoarsenSettings {
  std::string input, output;
  int level = 0;
  bool triangulate = false;
};

void run_coarsen(const CoarsenSettings& s) {
  prepare_mesh_output(s.output);
  const MeshFile file = read_mesh(s.input, {.triangulate = s.triangulate});
  require_manifold(file.mesh, s.input, first_index_of(file.format));
  const SubdivisionHierarchy h = recover_hierarchy(file.mesh, {.check_manifold = false});
  if (h.depth() == 0) throw no_levels_error(s.input, file.mesh, h);
  if (s.level > h.depth())
    throw InvalidArgument(fmt::format("{}: --level {} but the mesh has levels 0 to {}", s.input, s.level, h.depth()));
  const TriangleMesh m = level_mesh(h, file.mesh, s.level);
  WriteOptions w;
  w.precision = file.precision;
  write_mesh(s.output, m, {}, w);
  fmt::print("wrote {}: level {} of {}, {}, {}\n", s.output, s.level, h.depth(),
             count_of(m.num_vertices(), "vertex"), count_of(m.num_faces(), "face"));
}

}  // namespace

void add_coarsen_command(CLI::App& app) {
  auto s = std::make_shared<CoarsenSettings>();
  CLI::App* cmd = app.add_subcommand("coarsen", "Write the approximation M^j of a semi-regular mesh");
  cmd->add_option("mesh", s->input, "Semi-regular mesh file")->required();
  cmd->add_option("--level", s->level, "Level j (0 = base mesh)")->required()->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", s->output, "Output mesh")->required();
  add_triangulate_flag(cmd, s->triangulate);
  cmd->callback([s] { run_coarsen(*s); });
}

void add_info_command(CLI::App& app) {
  auto s = std::make_shared<InfoSettings>();
  CLI::App* cmd = app.add_subcommand("info", "Counts, bounding box, components, boundaries, genus, manifoldness");
  cmd->add_option("mesh", s->mesh, "Mesh file (.off .obj .ply .stl)")->required();
  cmd->add_flag("--json", s->json, "Print one JSON object on stdout");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->add_option("--levels", s->max_levels, "Recover at most this many subdivision levels")->check(CLI::NonNegativeNumber);
  cmd->callback([s] { run_info(*s); });
}

void add_check_command(CLI::App& app) {
  auto s = std::make_shared<CheckSettings>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Exit 0 if rugosa can process the mesh (segment it, or remesh and segment it), else 2 with the reason");
  cmd->add_option("mesh", s->mesh, "Mesh file")->required();
  cmd->add_option("--for", s->stage,
                  "The command to answer for: segment and analyze need subdivision levels, remesh a manifold mesh "
                  "with faces; default: any route through the pipeline (segment, or segment --remesh)")
      ->check(CLI::IsMember({"pipeline", "segment", "analyze", "remesh"}))
      ->default_val("pipeline");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->callback([s] { run_check(*s); });
}

void add_convert_command(CLI::App& app) {
  auto s = std::make_shared<ConvertSettings>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert between OFF, OBJ, PLY and STL (format from the extension)");
  cmd->add_option("input", s->input, "Input mesh")->required();
  cmd->add_option("-o,--output", s->output, "Output mesh")->required();
  cmd->add_flag("--ascii", s->ascii, "ASCII PLY or STL instead of binary");
  cmd->add_flag("--float", s->single, "PLY coordinates as float32 (default: the input's precision)");
  add_triangulate_flag(cmd, s->triangulate);
  cmd->add_flag("--no-validate", s->no_validate, "Convert even a non-manifold mesh");
  cmd->add_option("--shuffle", s->shuffle_seed,
                  "Write vertices and faces in a random order from this seed (each face from a random corner)");
  cmd->callback([s] { run_convert(*s); });
}

void add_example_command(CLI::App& app) {
  auto s = std::make_shared<ExampleSettings>();
  CLI::App* cmd = app.add_subcommand(
      "example", "Write a built-in semi-regular mesh with a rough region, and its ground truth OUT.truth.seg");
  cmd->add_option("name", s->shape, "sphere, torus or patch")->required()->check(CLI::IsMember(example_shape_names()));
  cmd->add_option("-o,--output", s->output, "Output mesh (.ply .off .obj .stl)")->required();
  cmd->add_option("--levels", s->options.levels, "Subdivision levels")->default_val(5)->check(CLI::Range(0, 10));
  cmd->add_option("--seed", s->options.seed, "Noise seed")->default_val(1);
  cmd->add_option("--roughness", s->options.roughness, "Noise amplitude in level edge lengths")
      ->default_val(0.5)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--tangential", s->options.tangential,
                  "Tangential part of the noise, relative to its normal part")
      ->default_val(ExampleOptions{}.tangential)
      ->check(CLI::NonNegativeNumber);
  cmd->callback([s] { run_example(*s); });
}

void add_roughen_command(CLI::App& app) {
  auto s = std::make_shared<RoughenSettings>();
  CLI::App* cmd = app.add_subcommand(
      "roughen", "Retriangulate a mesh unevenly and add normal noise on one side, writing the truth OUT.truth.seg");
  cmd->add_option("mesh", s->mesh, "Input mesh")->required();
  cmd->add_option("-o,--output", s->output, "Output mesh (.ply .off .obj .stl)")->required();
  const RoughenOptions d;
  cmd->add_option("--refine", s->options.refine,
                  "The dense side's edges are at most the input's mean edge length over this")
      ->default_val(d.refine)
      ->check(CLI::Range(1.0, 64.0));
  cmd->add_option("--random-splits", s->options.random_splits, "Share of the input's edges split at random")
      ->default_val(d.random_splits)
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--amplitude", s->options.amplitude,
                  "Noise amplitude along the normal on the rough side, in the input's mean edge lengths")
      ->default_val(d.amplitude)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--dense-axis", s->dense_axis, "The dense side: above the centroid along x, y or z")
      ->default_val("x")
      ->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--rough-axis", s->rough_axis, "The rough side: above the centroid along x, y or z")
      ->default_val("y")
      ->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--seed", s->options.seed, "Seed of the random splits and the noise")->default_val(1);
  add_triangulate_flag(cmd, s->triangulate);
  cmd->callback([s] { run_roughen(*s); });
}

}  // namespace rugosa::cli
