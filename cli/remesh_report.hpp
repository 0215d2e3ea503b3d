#pragma once
// What `remesh` and `segment --remesh` share: remeshing with a progress bar, and its quality report.

#include <rugosa/io.hpp>
#include <rugosa/remesh.hpp>

#include <nlohmann/json.hpp>
#include <string>

namespace rugosa::cli {

/// remesh() with a progress bar on stderr for inputs of 20,000 faces or more. Errors name `source`.
RemeshResult remesh_with_progress(const MeshFile& file, const std::string& source, RemeshOptions options);

/// The quality report: levels, base and output sizes, Hausdorff distances (% of the bounding-box diagonal),
/// flipped and degenerate faces, how new vertices were placed, and the topology of input and output.
/// `recovered_levels`: the depth recover_hierarchy() finds in result.mesh, when the caller has it (-1: find it).
nlohmann::ordered_json remesh_report(const TriangleMesh& input, const RemeshResult& result, int levels,
                                     int recovered_levels = -1);

/// The report as indented lines for stdout.
std::string remesh_report_text(const nlohmann::ordered_json& report);

}  // namespace rugosa::cli
