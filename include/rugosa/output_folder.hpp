#pragma once
/// \file output_folder.hpp
/// Output folders that never hold a mix of runs: written whole through a scratch folder, with a marker file that
/// lists what rugosa wrote, so that the next run removes its own old files and leaves the user's alone.

#include <filesystem>
#include <functional>

namespace rugosa {

/// The marker file in every folder rugosa writes: one relative path per line, the files of the last run.
inline constexpr const char* kOutputMarker = ".rugosa-output";

/// Checks, before any work, that results can go to the folder `dir`: creates its missing parents, refuses a path
/// that is a file, refuses a non-empty folder without the marker (rugosa did not write it) unless `overwrite`, and
/// checks that a scratch folder can be made next to it and a file inside it. \throw OutputError naming `dir`.
void prepare_output_folder(const std::filesystem::path& dir, bool overwrite);

/// The same for one output file: creates its missing parents, refuses a folder, and checks that a file can be
/// made next to it. \throw OutputError naming `path`.
void prepare_output_file(const std::filesystem::path& path);

/// Writes a folder of results without leaving a partial one: `fill` writes into a scratch folder next to `dir`;
/// then the files the marker of `dir` lists from an earlier run are removed, the new files are moved in and the
/// marker lists them. Other files in `dir` are left alone. If `fill` throws, the scratch folder is removed and
/// the error passed on, and `dir` is as it was.
void write_folder(const std::filesystem::path& dir, const std::function<void(const std::filesystem::path&)>& fill);

/// Adds `file` (relative to `dir`) to the marker of `dir`, for a file written there later (report.html). Nothing
/// happens when `dir` has no marker.
void record_output_file(const std::filesystem::path& dir, const std::filesystem::path& file);

/// Moves every file of `from` into `to` (created if missing) by rename, then removes `from`. \throw OutputError.
void move_files_into(const std::filesystem::path& from, const std::filesystem::path& to);

/// A fresh scratch folder next to `dir` (same file system, so renames are atomic). \throw OutputError.
std::filesystem::path scratch_folder_for(const std::filesystem::path& dir);

}  // namespace rugosa
