#pragma once
// The CLI's subcommands. Each registers itself on the app and runs from the parsed settings.

#include <rugosa/errors.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/mesh.hpp>

#include <CLI/CLI.hpp>
#include <string>

namespace rugosa::cli {

/// Checks before any work that a mesh can be written to `path`: a known extension (.off .obj .ply .stl), its
/// missing parent folders made, a file can be created there. \throw InvalidArgument, OutputError.
void prepare_mesh_output(const std::string& path);

/// "1 face", "2 faces", "2 vertices": a count and its noun.
std::string count_of(std::size_t n, const std::string& noun);

/// The error of a command that needs subdivision levels, for `mesh` (read from `path`) whose hierarchy `h`
/// has none: why, and the command that remeshes it (unless the mesh has no faces to remesh).
MeshError no_levels_error(const std::string& path, const TriangleMesh& mesh, const SubdivisionHierarchy& h);

/// --overwrite: write into a non-empty output folder that rugosa did not write (its other files are left).
void add_overwrite_flag(CLI::App* cmd, bool& overwrite);

/// --triangulate: split polygons into triangles on reading (every command that reads a mesh has it).
void add_triangulate_flag(CLI::App* cmd, bool& triangulate);
/// --coefficient-scale local|paper (RoughnessOptions::scale), default local.
void add_coefficient_scale_option(CLI::App* cmd, std::string& scale);

void add_info_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_example_command(CLI::App& app);
void add_roughen_command(CLI::App& app);
void add_coarsen_command(CLI::App& app);
void add_analyze_command(CLI::App& app);
void add_synthesize_command(CLI::App& app);
void add_filter_command(CLI::App& app);
void add_roughness_command(CLI::App& app);
void add_segment_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_remesh_command(CLI::App& app);
void add_repair_command(CLI::App& app);

}  // namespace rugosa::cli
