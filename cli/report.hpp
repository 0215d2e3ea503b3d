#pragma once
// The HTML report of a `rugosa segment` output folder: one self-contained page with a WebGL viewer (three.js,
// embedded), the roughness maps, K-means classes and regions of every level, histograms and tables.

#include <cstddef>
#include <filesystem>
#include <string>

namespace rugosa::cli {

/// Options of write_report().
struct ReportOptions {
  /// The input mesh joins the levels in the viewer up to this many faces (the page grows by ~60 bytes a face).
  std::size_t max_input_faces = std::size_t{1} << 20;
  /// The viewer's initial up axis: +Y, +Z, +X, -Y, -Z or -X (the page has a selector too).
  std::string up = "+Y";
};

/// An up axis as the user typed it ("z", "-x") in the form ReportOptions::up takes ("+Z", "-X").
std::string up_axis(std::string typed);

/// Reads the folder `dir` written by `rugosa segment` (summary.json, level<j>/mesh.ply, input-segmented.ply)
/// and writes `dir`/report.html atomically. Returns its path.
/// \throw InputError naming the folder's file that is missing or bad; Error when this build has no viewer.
std::filesystem::path write_report(const std::filesystem::path& dir, const ReportOptions& options = {});

}  // namespace rugosa::cli
