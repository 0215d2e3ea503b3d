// Output folders: checked before the work, written through a scratch folder, and marked so that the next run
// replaces only what rugosa wrote.

#include "io/io_internal.hpp"
#include "io/scratch_registry.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/output_folder.hpp>

#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace rugosa {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void fail(const fs::path& p, const std::string& problem) {
  throw OutputError(fmt::format("{}: {}", p.string(), problem));
}

void create_parents(const fs::path& path) {
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  if (fs::is_directory(parent, ec)) return;
  fs::create_directories(parent, ec);
  if (ec) fail(path, "cannot create the folder " + parent.string() + ": " + ec.message());
}

// Makes and removes a scratch file next to `path` (in its folder): the one check that tells for root, read-only
// file systems and ACLs alike.
void probe_file_next_to(const fs::path& path) {
  int fd = -1;
  const std::string probe = io_detail::make_scratch_next_to(path, "cannot write here", [&](const std::string& name) {
    fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    return fd >= 0;
  });
  ::close(fd);
  ::unlink(probe.c_str());
  io_detail::forget_scratch(probe);
}

std::vector<std::string> marker_files(const fs::path& dir) {
  std::ifstream in(dir / kOutputMarker);
  std::vector<std::string> files;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') files.push_back(line);
  return files;
}

// A listed path may only name a file inside `dir`: a marker edited by hand must not remove anything outside.
bool inside(const std::string& rel) {
  const fs::path p(rel);
  if (p.is_absolute()) return false;
  for (const auto& part : p)
    if (part == "..") return false;
  return true;
}

void write_marker(const fs::path& dir, const std::set<std::string>& files) {
  std::string text = "# files written by rugosa; the next run into this folder replaces them\n";
  for (const std::string& f : files) text += f + "\n";
  write_file_atomic(dir / kOutputMarker, text);
}

}  // namespace

void prepare_output_folder(const fs::path& dir, bool overwrite) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) fail(dir, "exists and is not a folder");
  create_parents(dir);
  if (fs::is_directory(st)) {
    const bool empty = fs::directory_iterator(dir, ec) == fs::directory_iterator();
    if (ec) fail(dir, "cannot read the folder: " + ec.message());
    if (!empty && !overwrite && !fs::exists(dir / kOutputMarker))
      fail(dir, "the folder is not empty and rugosa did not write it: choose another folder, or give --overwrite "
                "to write into it (other files are left alone)");
    probe_file_next_to(dir / "probe");
  }
  // The scratch folder goes next to `dir`, in its parent.
  const fs::path scratch = scratch_folder_for(dir);
  io_detail::forget_scratch(scratch.string());
  fs::remove(scratch, ec);
}

void prepare_output_file(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(path, "is a folder, not a file");
  create_parents(path);
  probe_file_next_to(path);
}

fs::path scratch_folder_for(const fs::path& dir) {
  // Mode 0777 through the umask, as mkdir gives (mkdtemp's 0700 would stay on the renamed folder).
  return io_detail::make_scratch_next_to(dir, "cannot create a folder next to it",
                                         [](const std::string& name) { return ::mkdir(name.c_str(), 0777) == 0; });
}

void move_files_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(to, ec)) {
    fs::rename(from, to, ec);
    if (!ec) return;
  }
  fs::create_directories(to, ec);
  if (ec) fail(to, "cannot create: " + ec.message());
  for (const auto& entry : fs::recursive_directory_iterator(from)) {
    const fs::path rel = fs::relative(entry.path(), from);
    if (entry.is_directory()) {
      fs::create_directories(to / rel, ec);
    } else {
      fs::rename(entry.path(), to / rel, ec);
    }
    if (ec) fail(to / rel, "cannot write: " + ec.message());
  }
  fs::remove_all(from, ec);
}

void write_folder(const fs::path& dir, const std::function<void(const fs::path&)>& fill) {
  const fs::path tmp = scratch_folder_for(dir);
  std::set<std::string> written;
  try {
    fill(tmp);
    for (const auto& entry : fs::recursive_directory_iterator(tmp))
      if (!entry.is_directory()) written.insert(fs::relative(entry.path(), tmp).generic_string());
    // The previous run's files go first, so that no level, snapshot or remeshing of it stays beside these.
    std::error_code ec;
    std::set<fs::path> emptied;
    for (const std::string& old : marker_files(dir)) {
      if (!inside(old) || written.count(old)) continue;
      if (fs::remove(dir / old, ec) && fs::path(old).has_parent_path()) emptied.insert(dir / fs::path(old).parent_path());
    }
    for (const fs::path& d : emptied)
      if (fs::is_empty(d, ec)) fs::remove(d, ec);
    move_files_into(tmp, dir);
    io_detail::forget_scratch(tmp.string());
    write_marker(dir, written);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    io_detail::forget_scratch(tmp.string());
    throw;
  }
}

void record_output_file(const fs::path& dir, const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(dir / kOutputMarker, ec)) return;
  const std::vector<std::string> old = marker_files(dir);
  std::set<std::string> files(old.begin(), old.end());
  files.insert(file.generic_string());
  write_marker(dir, files);
}

}  // namespace rugosa
