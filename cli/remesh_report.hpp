#pragma once
// What `remesh` and `segment --remesh` share: remeshing with a progress bar, and its quality report.

#include <rugosa/io.hpp>
#include <rugosa/remesh.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace rugosa::cli {

/// The remeshing options of `remesh` and `segment --remesh`, as parsed.
struct RemeshFlags {
  int levels = 0;
  std::size_t base_faces = 0, faces = 0;
  std::size_t max_faces = RemeshOptions{}.max_faces;
  double max_hausdorff = RemeshOptions{}.max_hausdorff_percent;
  int unfold_rounds = RemeshOptions{}.unfold_rounds;
  std::string predict = "midpoint";
  bool strict = false, drop_outliers = false;
  RemeshOptions options() const;
  /// The defaults, with --max-hausdorff as the distance target, and the size asked for (--faces, or the input's
  /// `input_faces` when neither --base-faces nor --levels sets it).
  RemeshTargets targets(std::size_t input_faces) const;
};

/// Adds the remeshing options to `cmd`; `prefix` ("" or "remesh-") goes before the names that would be ambiguous
/// in `segment` (--levels, --faces, --predict).
void add_remesh_flags(CLI::App* cmd, RemeshFlags& flags, const std::string& prefix);

/// Thrown by check_targets() with --strict; main() exits 3.
class TargetsMissed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input with --drop-outliers applied (far_outliers() removed, with a note on stderr naming `source`), or
/// the input itself. Without the flag, an input with far outliers is refused (MeshError naming `source`).
TriangleMesh remesh_input(const MeshFile& file, const std::string& source, const RemeshFlags& flags);

/// The targets `report` misses (remesh_report()'s "missed_targets"), each on one stderr line naming `source`;
/// with flags.strict, then TargetsMissed.
void check_targets(const nlohmann::ordered_json& report, const std::string& source, const RemeshFlags& flags);

/// remesh() of `input` (read from `file`) with a progress bar on stderr once it has taken a second. Errors name
/// `source`.
RemeshResult remesh_with_progress(const TriangleMesh& input, const MeshFile& file, const std::string& source,
                                  RemeshOptions options);

/// An earlier remeshing of `original`, read from `path` (for segment --remeshed): its levels, base and quality.
/// \throw MeshError naming `path` when it has no subdivision levels.
RemeshResult reuse_remeshing(const TriangleMesh& original, const std::string& path, bool triangulate);

/// The quality report: levels, base and output sizes, Hausdorff distances (% of the bounding-box diagonal),
/// flipped and degenerate faces, the sampling's uniformity, the details' tangential share, how new vertices
/// were placed, the topology of input and output, and the targets missed (RemeshResult::missed_targets(), and
/// a topology that changed).
/// `recovered_levels`: the depth recover_hierarchy() finds in result.mesh, when the caller has it (-1: find it).
nlohmann::ordered_json remesh_report(const TriangleMesh& input, const RemeshResult& result,
                                     const RemeshTargets& targets, int recovered_levels = -1);

/// The report as indented lines for stdout.
std::string remesh_report_text(const nlohmann::ordered_json& report);

}  // namespace rugosa::cli
