// Format dispatch, file mapping, atomic writes and label files.

#include "io/io_internal.hpp"
#include "io/scratch_registry.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rugosa {
namespace io_detail {

std::string non_triangle_message(std::size_t n) {
  return fmt::format("face has {} vertices; rugosa needs triangles (--triangulate splits polygons into triangles)", n);
}

void check_count_fits(std::uint64_t count, std::uint64_t min_bytes, std::uint64_t available, const char* what,
                      const std::string& name, const std::string& location) {
  if (count > 0xfffffffeULL)
    throw InputError(name, location, fmt::format("{} {} exceed the 32-bit limit of rugosa", count, what));
  if (count > available / std::max<std::uint64_t>(min_bytes, 1))
    throw InputError(name, location,
                     fmt::format("header declares {} {} but only {} bytes follow", count, what, available));
}

void FaceSink::add_polygon(const Index* ids, std::size_t n, std::string location) {
  if (n == 3) {
    add_triangle(ids[0], ids[1], ids[2]);
    return;
  }
  if (!triangulate_ || n < 3) {
    if (n < 3) throw InputError("", location, fmt::format("face has {} vertices, fewer than 3", n));
    throw InputError("", location, non_triangle_message(n));
  }
  // Its n - 2 triangles are made in finish(), once every vertex position is known; their places are kept.
  polygons_.push_back({polygon_ids_.size(), n, mesh_.triangles.size(), std::move(location)});
  polygon_ids_.insert(polygon_ids_.end(), ids, ids + n);
  mesh_.triangles.resize(mesh_.triangles.size() + n - 2);
}

namespace {

// Twice the signed area of the corner (a, b, c) seen along `normal`.
double turn(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal) {
  return (b - a).cross(c - b).dot(normal);
}

bool inside_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& normal) {
  return turn(a, b, p, normal) >= 0 && turn(b, c, p, normal) >= 0 && turn(c, a, p, normal) >= 0;
}

// Whether two sides of the polygon, seen along `normal`, cross (sides that share a corner are not compared).
bool sides_cross(const Index* ids, std::size_t n, const std::vector<Vec3>& x, const Vec3& normal) {
  // Coordinates in the plane across the normal's largest component.
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  auto orient = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const double d = (b[u] - a[u]) * (c[v] - a[v]) - (b[v] - a[v]) * (c[u] - a[u]);
    return (d > 0) - (d < 0);
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const Vec3 &a = x[ids[i]], &b = x[ids[(i + 1) % n]], &c = x[ids[j]], &d = x[ids[(j + 1) % n]];
      if (orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0) return true;
    }
  return false;
}

// Ear clipping of a simple polygon seen along its Newell normal: n - 2 triangles written to `out`, or false when
// the polygon is not simple (no ear left). O(n^2): callers bound n.
bool clip_ears(const Index* ids, std::size_t n, const std::vector<Vec3>& x, const Vec3& normal, Triangle* out) {
  std::vector<Index> ring(ids, ids + n);
  std::size_t made = 0;
  // Strict ears first; a corner that is flat (collinear points) is taken only when no strict ear is left.
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t ear = m;
    for (int pass = 0; pass < 2 && ear == m; ++pass)
      for (std::size_t i = 0; i < m && ear == m; ++i) {
        const Vec3& a = x[ring[(i + m - 1) % m]];
        const Vec3& b = x[ring[i]];
        const Vec3& c = x[ring[(i + 1) % m]];
        const double t = turn(a, b, c, normal);
        if (pass == 0 ? !(t > 0) : t < 0) continue;
        bool empty = true;
        for (std::size_t k = 0; k < m && empty; ++k) {
          if (k == i || k == (i + 1) % m || k == (i + m - 1) % m) continue;
          const Vec3& p = x[ring[k]];
          if (p != a && p != b && p != c && inside_triangle(p, a, b, c, normal)) empty = false;
        }
        if (empty) ear = i;
      }
    if (ear == m) return false;
    out[made++] = {ring[(ear + m - 1) % m], ring[ear], ring[(ear + 1) % m]};
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  out[made] = {ring[0], ring[1], ring[2]};
  return true;
}

}  // namespace

std::size_t FaceSink::finish(const std::string& name) {
  // Ear clipping costs n^2 per polygon: a polygon larger than this is split only if it is convex (a fan).
  constexpr std::size_t kMaxClipped = 4096;
  const auto& x = mesh_.positions;
  for (const Polygon& poly : polygons_) {
    const Index* ids = polygon_ids_.data() + poly.first;
    Triangle* out = mesh_.triangles.data() + poly.first_triangle;
    const std::size_t n = poly.count;
    Vec3 normal = Vec3::Zero();  // Newell's normal
    for (std::size_t i = 0; i < n; ++i) normal += x[ids[i]].cross(x[ids[(i + 1) % n]]);
    if (n == 4) {
      // A quad (planar or not, as scans have them) along its shorter diagonal, unless that diagonal lies outside
      // (a dart): then along the other.
      const bool first = (x[ids[0]] - x[ids[2]]).squaredNorm() <= (x[ids[1]] - x[ids[3]]).squaredNorm();
      auto corner = [&](int k) { return turn(x[ids[(k + 3) % 4]], x[ids[k % 4]], x[ids[(k + 1) % 4]], normal); };
      // Diagonal d (0: 0-2, 1: 1-3) makes triangles (d, d+1, d+2) and (d, d+2, d+3): both turn the quad's way when
      // the corners at d+1 and d+3 do.
      auto valid = [&](int d) { return corner(d + 1) >= 0 && corner(d + 3) >= 0; };
      const int shorter = first ? 0 : 1;
      const int d = valid(shorter) || !valid(1 - shorter) ? shorter : 1 - shorter;
      out[0] = {ids[d], ids[d + 1], ids[(d + 2) & 3]};
      out[1] = {ids[d], ids[(d + 2) & 3], ids[(d + 3) & 3]};
      continue;
    }
    if (n <= kMaxClipped && sides_cross(ids, n, x, normal))
      throw InputError(name, poly.location,
                       fmt::format("polygon with {} vertices is not simple (its sides cross); cannot triangulate it", n));
    bool convex = true;
    for (std::size_t i = 0; i < n && convex; ++i)
      convex = turn(x[ids[i]], x[ids[(i + 1) % n]], x[ids[(i + 2) % n]], normal) >= -1e-12 * normal.squaredNorm();
    if (convex) {
      for (std::size_t i = 1; i + 1 < n; ++i) out[i - 1] = {ids[0], ids[i], ids[i + 1]};
      continue;
    }
    if (n > kMaxClipped)
      throw InputError(name, poly.location,
                       fmt::format("polygon with {} vertices is not convex, and too large to triangulate (at most {})",
                                   n, kMaxClipped));
    if (!clip_ears(ids, n, x, normal, out))
      throw InputError(name, poly.location,
                       fmt::format("polygon with {} vertices is not simple (its sides cross); cannot triangulate it", n));
  }
  return polygons_.size();
}

}  // namespace io_detail

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A read-only view of a whole file: mapped when it is a regular file, read otherwise.
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path) {
    const std::string name = path.string();
    fd_ = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw InputError(name, "", fmt::format("cannot open: {}", std::strerror(errno)));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw InputError(name, "", fmt::format("cannot stat: {}", std::strerror(errno)));
    if (S_ISDIR(st.st_mode)) throw InputError(name, "", "is a directory, not a mesh file");
    if (S_ISREG(st.st_mode) && st.st_size > 0) {
      size_ = static_cast<std::size_t>(st.st_size);
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p != MAP_FAILED) {
        map_ = p;
        ::madvise(p, size_, MADV_SEQUENTIAL);
        return;
      }
    }
    char buf[1 << 16];  // pipes and special files
    for (ssize_t n; (n = ::read(fd_, buf, sizeof buf)) != 0;) {
      if (n < 0) {
        if (errno == EINTR) continue;
        throw InputError(name, "", fmt::format("cannot read: {}", std::strerror(errno)));
      }
      data_.append(buf, static_cast<std::size_t>(n));
    }
  }
  ~FileBytes() {
    if (map_) ::munmap(map_, size_);
    if (fd_ >= 0) ::close(fd_);
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view view() const {
    return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(data_);
  }

 private:
  int fd_ = -1;
  void* map_ = nullptr;
  std::size_t size_ = 0;
  std::string data_;
};

// A binary STL's triangle count (bytes 80-83) gives its exact size.
bool sized_as_binary_stl(std::string_view b) {
  if (b.size() < 84) return false;
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  return 84 + 50 * std::uint64_t{n} == b.size();
}

// The format the content shows, when it shows one.
std::optional<MeshFormat> content_format(std::string_view b) {
  std::size_t i = 0;
  while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
  const std::string_view s = b.substr(i);
  if (s.starts_with("ply")) return MeshFormat::Ply;
  const std::string_view first = s.substr(0, s.find_first_of(" \t\r\n"));
  if (first.ends_with("OFF")) return MeshFormat::Off;
  if (s.starts_with("solid")) return MeshFormat::Stl;
  for (const char* key : {"v ", "f ", "#", "o ", "g ", "mtllib", "vn ", "vt "})
    if (s.starts_with(key)) return MeshFormat::Obj;
  if (sized_as_binary_stl(b)) return MeshFormat::Stl;
  return std::nullopt;
}

// The content's format where it leaves no doubt (a PLY or OFF header), whatever the file is named.
std::optional<MeshFormat> certain_content_format(std::string_view b) {
  const auto f = content_format(b);
  return f == MeshFormat::Ply || f == MeshFormat::Off ? f : std::nullopt;
}

MeshFormat sniff(std::string_view b, const std::string& name) {
  if (const auto f = content_format(b)) return *f;
  throw InputError(name, "", "unknown mesh format (use a .off, .obj, .ply or .stl file)");
}

const char* format_label(MeshFormat f) {
  switch (f) {
    case MeshFormat::Off: return "OFF";
    case MeshFormat::Obj: return "OBJ";
    case MeshFormat::Ply: return "PLY";
    case MeshFormat::Stl: return "STL";
  }
  return "?";
}

}  // namespace

std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".stl") return MeshFormat::Stl;
  return std::nullopt;
}

Index first_index_of(MeshFormat format) { return format == MeshFormat::Obj ? 1 : 0; }

MeshFile read_mesh_from_memory(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  if (bytes.empty()) throw InputError(name, "", "empty file");
  const MeshFormat format = options.format ? *options.format : sniff(bytes, name);
  try {
    switch (format) {
      case MeshFormat::Off: return io_detail::read_off(bytes, name, options);
      case MeshFormat::Obj: return io_detail::read_obj(bytes, name, options);
      case MeshFormat::Ply: return io_detail::read_ply(bytes, name, options);
      case MeshFormat::Stl: return io_detail::read_stl(bytes, name, options);
    }
  } catch (const InputError& e) {
    // Where the content looks like another format than the name says, the message says so.
    const auto looks = content_format(bytes);
    const std::string hint = looks && *looks != format ? fmt::format(" (the content looks like {}, the name says {})",
                                                                     format_label(*looks), format_label(format))
                                                       : "";
    if (e.file().empty() || !hint.empty()) throw InputError(name, e.location(), e.problem() + hint);
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(name, "", "out of memory while reading");
  }
  throw InputError(name, "", "unknown mesh format");
}

MeshFile read_mesh(const std::filesystem::path& path, const ReadOptions& options) {
  ReadOptions opts = options;
  FileBytes bytes(path);
  if (!opts.format) {
    opts.format = format_from_extension(path);
    // A PLY or OFF header decides over the name (an OFF file saved as .obj).
    // (A binary STL's free-text header may start like anything: its size decides.)
    const auto certain = certain_content_format(bytes.view());
    if (certain && !(opts.format == MeshFormat::Stl && sized_as_binary_stl(bytes.view()))) opts.format = certain;
  }
  return read_mesh_from_memory(bytes.view(), path.string(), opts);
}

namespace {

// \throw InvalidArgument when an attribute does not have one entry per vertex or face.
void check_attributes(const TriangleMesh& mesh, const MeshAttributes& attributes) {
  auto check = [](std::size_t got, std::size_t want, const std::string& what) {
    if (got != 0 && got != want)
      throw InvalidArgument(fmt::format("{} has {} entries, expected {}", what, got, want));
  };
  check(attributes.vertex_colors.size(), mesh.num_vertices(), "vertex colours");
  check(attributes.face_colors.size(), mesh.num_faces(), "face colours");
  for (const auto& s : attributes.vertex_scalars) check(s.values.size(), mesh.num_vertices(), "vertex " + s.name);
  for (const auto& s : attributes.vertex_integers) check(s.values.size(), mesh.num_vertices(), "vertex " + s.name);
  for (const auto& s : attributes.face_scalars) check(s.values.size(), mesh.num_faces(), "face " + s.name);
  for (const auto& s : attributes.face_integers) check(s.values.size(), mesh.num_faces(), "face " + s.name);
}

void encode_into(io_detail::ByteSink& sink, const TriangleMesh& mesh, MeshFormat format,
                 const MeshAttributes& attributes, const WriteOptions& options) {
  switch (format) {
    case MeshFormat::Off: return io_detail::encode_off(sink, mesh, attributes);
    case MeshFormat::Obj: return io_detail::encode_obj(sink, mesh, attributes);
    case MeshFormat::Ply: return io_detail::encode_ply(sink, mesh, attributes, options);
    case MeshFormat::Stl: return io_detail::encode_stl(sink, mesh, options);
  }
  throw InvalidArgument("unknown mesh format");
}

}  // namespace

std::string io_detail::make_scratch_next_to(const std::filesystem::path& path, const char* what,
                                            const std::function<bool(const std::string&)>& create) {
  static std::atomic<std::uint64_t> counter{0};
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  for (int attempt = 0;; ++attempt) {
    const std::string name =
        (dir / fmt::format(".{}.tmp-{}-{}", path.filename().string(), ::getpid(), counter.fetch_add(1))).string();
    if (create(name)) {
      io_detail::remember_scratch(name);
      return name;
    }
    if (errno != EEXIST || attempt == 100)
      throw OutputError(fmt::format("{}: {}: {}", path.string(), what, std::strerror(errno)));
  }
}

namespace {

// A file written under a temporary name next to its destination and renamed when complete, so that readers
// never see part of it; removed if anything fails first.
class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& path) : path_(path) {
    // Mode 0666 through the umask, as a plain creat() would give. (Not mkstemp and then reading the umask: that
    // means setting it, which races with other threads creating files.)
    tmp_ = io_detail::make_scratch_next_to(path, "cannot create", [&](const std::string& name) {
      fd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      return fd_ >= 0;
    });
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(tmp_.c_str());
    io_detail::forget_scratch(tmp_);
  }
  void write(std::string_view bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail();
      done += static_cast<std::size_t>(n);
    }
  }
  void commit() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 || ::rename(tmp_.c_str(), path_.c_str()) != 0) fail();
    committed_ = true;
  }

 private:
  [[noreturn]] void fail() const {
    throw OutputError(fmt::format("{}: cannot write: {}", path_.string(), std::strerror(errno)));
  }
  std::filesystem::path path_;
  std::string tmp_;
  int fd_ = -1;
  bool committed_ = false;
};

}  // namespace

std::string encode_mesh(const TriangleMesh& mesh, MeshFormat format, const MeshAttributes& attributes,
                        const WriteOptions& options) {
  check_attributes(mesh, attributes);
  io_detail::ByteSink sink;
  encode_into(sink, mesh, format, attributes, options);
  return sink.finish();
}

void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh, const MeshAttributes& attributes,
                const WriteOptions& options) {
  const auto format = options.format ? options.format : format_from_extension(path);
  if (!format)
    throw InvalidArgument(fmt::format("{}: unknown output format (use .off, .obj, .ply or .stl)", path.string()));
  check_attributes(mesh, attributes);  // before any file is made
  AtomicFile file(path);
  io_detail::ByteSink sink([&](std::string_view bytes) { file.write(bytes); });
  encode_into(sink, mesh, *format, attributes, options);
  sink.finish();
  file.commit();
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile file(path);
  file.write(bytes);
  file.commit();
}

void write_labels(const std::filesystem::path& path, const std::vector<std::int32_t>& labels) {
  // A command writes one such file per level for every input face: the digits go straight into a fixed buffer
  // (about 2 ns a label with the write, against 6.5 through the general text sink).
  AtomicFile file(path);
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  std::vector<char> buffer(kChunk + 16);
  char* const begin = buffer.data();
  char* p = begin;
  for (std::int32_t l : labels) {
    if (l >= 0 && l < 10)
      *p++ = static_cast<char>('0' + l);
    else
      p = std::to_chars(p, p + 12, l).ptr;
    *p++ = '\n';
    if (static_cast<std::size_t>(p - begin) >= kChunk) {
      file.write({begin, static_cast<std::size_t>(p - begin)});
      p = begin;
    }
  }
  file.write({begin, static_cast<std::size_t>(p - begin)});
  file.commit();
}

namespace {

// Calls take(value, cursor) for every label of a .seg file.
template <class Take>
void for_each_label(const std::filesystem::path& path, Take take) {
  FileBytes bytes(path);
  const std::string name = path.string();
  io_detail::TextCursor cur(bytes.view(), name);
  cur.skip_space('#');
  while (!cur.at_end()) {
    take(cur.signed_integer("a label"), cur);
    cur.skip_space('#');
  }
}

}  // namespace

std::vector<std::int32_t> read_labels(const std::filesystem::path& path) {
  std::vector<std::int32_t> labels;
  for_each_label(path, [&](std::int64_t v, io_detail::TextCursor& cur) {
    if (v < INT32_MIN || v > INT32_MAX) cur.fail("label out of the 32-bit range");
    labels.push_back(static_cast<std::int32_t>(v));
  });
  return labels;
}

std::vector<std::int64_t> read_label_values(const std::filesystem::path& path) {
  std::vector<std::int64_t> labels;
  for_each_label(path, [&](std::int64_t v, io_detail::TextCursor&) { labels.push_back(v); });
  return labels;
}

}  // namespace rugosa
