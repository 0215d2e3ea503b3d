#pragma once
// Internal helpers shared by the mesh readers and writers.

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace rugosa::io_detail {

// Makes a scratch file or folder next to `path`, named `.NAME.tmp-PID-N`: create(name) makes it and returns false
// (errno set) when it cannot; a name already taken is passed over for the next N. Returns the name made.
// \throw OutputError "PATH: WHAT: reason" for any other failure. Lets the kernel apply the umask to the mode
// create() asks for (mkstemp and mkdtemp force 0600 and 0700).
std::string make_scratch_next_to(const std::filesystem::path& path, const char* what,
                                 const std::function<bool(const std::string&)>& create);

// A token from a file, quoted for a one-line message: at most 16 characters, unprintable bytes as '.'.
inline std::string quote_token(std::string_view token) {
  std::string s = "'";
  for (std::size_t i = 0; i < token.size() && i < 16; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    s += (c >= 32 && c < 127) ? static_cast<char>(c) : '.';
  }
  return s + "'";
}

// A text buffer walked by a pointer. Errors name the line, counted only when an error happens.
class TextCursor {
 public:
  TextCursor(std::string_view text, const std::string& name)
      : begin_(text.data()), p_(text.data()), end_(text.data() + text.size()), name_(name) {}

  const char* pos() const { return p_; }
  void set_pos(const char* p) { p_ = p; }
  bool at_end() const { return p_ >= end_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const std::string& name() const { return name_; }

  [[noreturn]] void fail(const std::string& problem) const { fail_at(p_, problem); }
  [[noreturn]] void fail_at(const char* at, const std::string& problem) const {
    throw InputError(name_, "line " + std::to_string(line_of(at)), problem);
  }
  std::size_t line_of(const char* at) const {
    std::size_t line = 1;
    for (const char* q = begin_; q < at && q < end_; ++q) line += (*q == '\n');
    return line;
  }

  // Spaces and tabs (and \r, \v, \f), not newlines.
  void skip_blanks() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\v' || *p_ == '\f')) ++p_;
  }
  // All white space, and comments from `comment` to the end of the line (0: no comments).
  void skip_space(char comment = 0) {
    while (p_ < end_) {
      const char c = *p_;
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f') {
        ++p_;
      } else if (comment != 0 && c == comment) {
        skip_line();
      } else {
        break;
      }
    }
  }
  void skip_line() {
    const void* nl = std::memchr(p_, '\n', remaining());
    p_ = nl ? static_cast<const char*>(nl) + 1 : end_;
  }
  // True at a newline, a comment or the end (after blanks).
  bool at_line_end(char comment = 0) {
    skip_blanks();
    return p_ >= end_ || *p_ == '\n' || (comment != 0 && *p_ == comment);
  }
  std::string_view token() {
    const char* s = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return {s, static_cast<std::size_t>(p_ - s)};
  }
  // A double at the cursor (after blanks); `what` names it in the message.
  double number(const char* what) {
    skip_blanks();
    const char* s = p_ < end_ && *p_ == '+' ? p_ + 1 : p_;
    double v = 0;
    auto [ptr, ec] = std::from_chars(s, end_, v);
    if (ec == std::errc::result_out_of_range) fail(std::string(what) + " is out of the range of a double");
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr) && *ptr != '/' && *ptr != '#'))
      fail("expected " + std::string(what) + ", found " + describe());
    p_ = ptr;
    return v;
  }
  // An unsigned integer at the cursor (after blanks). Hand-written: std::from_chars costs 3x more here and
  // indices are most of an OFF file.
  std::uint64_t unsigned_integer(const char* what) {
    skip_blanks();
    const char* q = p_ < end_ && *p_ == '+' ? p_ + 1 : p_;
    const char* first = q;
    std::uint64_t v = 0;
    while (q < end_ && static_cast<unsigned>(*q - '0') < 10u && q - first < 19) v = v * 10 + static_cast<unsigned>(*q++ - '0');
    if (q < end_ && static_cast<unsigned>(*q - '0') < 10u) fail(std::string(what) + " is too large");
    if (q == first || (q < end_ && !is_space(*q) && *q != '/' && *q != '#'))
      fail("expected " + std::string(what) + " (a non-negative integer), found " + describe());
    p_ = q;
    return v;
  }
  std::int64_t signed_integer(const char* what) {
    skip_blanks();
    const char* s = p_ < end_ && *p_ == '+' ? p_ + 1 : p_;
    std::int64_t v = 0;
    auto [ptr, ec] = std::from_chars(s, end_, v);
    if (ec == std::errc::result_out_of_range) fail(std::string(what) + " is too large");
    if (ec != std::errc() || (ptr < end_ && !is_space(*ptr) && *ptr != '/' && *ptr != '#'))
      fail("expected " + std::string(what) + " (an integer), found " + describe());
    p_ = ptr;
    return v;
  }
  // What stands at the cursor, for messages: a short quoted token or "end of file".
  std::string describe() const {
    if (p_ >= end_) return "end of file";
    if (*p_ == '\n') return "end of line";
    const char* q = p_;
    while (q < end_ && !is_space(*q) && q - p_ < 16) ++q;
    return quote_token(std::string_view(p_, static_cast<std::size_t>(q - p_)));
  }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

 private:
  const char* begin_;
  const char* p_;
  const char* end_;
  const std::string& name_;
};

// Collects faces. Triangles go straight to the mesh; larger polygons are triangulated at the end when allowed (quads
// along the shorter diagonal, convex polygons as fans, others by ear clipping), in the places they were read at.
class FaceSink {
 public:
  FaceSink(TriangleMesh& mesh, bool triangulate) : mesh_(mesh), triangulate_(triangulate) {}
  bool triangulate() const { return triangulate_; }
  void add_triangle(Index a, Index b, Index c) { mesh_.triangles.push_back({a, b, c}); }
  // Any polygon; `location` names it in messages (only computed by callers for non-triangles).
  void add_polygon(const Index* ids, std::size_t n, std::string location);
  // Triangulates the polygons (vertex positions must be complete). Returns their number.
  // \throw InputError for a polygon that is not simple.
  std::size_t finish(const std::string& name);

 private:
  struct Polygon {
    std::size_t first, count, first_triangle;
    std::string location;
  };
  TriangleMesh& mesh_;
  bool triangulate_;
  std::vector<Index> polygon_ids_;  // vertex ids of the polygons, triangulated in finish()
  std::vector<Polygon> polygons_;
};

// Message shared by the readers for a polygon that is not a triangle.
std::string non_triangle_message(std::size_t n);

// Fails unless `count` elements of at least `min_bytes` each fit in `available` bytes: no header can make a
// reader allocate more than the file could hold.
void check_count_fits(std::uint64_t count, std::uint64_t min_bytes, std::uint64_t available, const char* what,
                      const std::string& name, const std::string& location);

MeshFile read_off(std::string_view bytes, const std::string& name, const ReadOptions& options);
MeshFile read_obj(std::string_view bytes, const std::string& name, const ReadOptions& options);
MeshFile read_ply(std::string_view bytes, const std::string& name, const ReadOptions& options);
MeshFile read_stl(std::string_view bytes, const std::string& name, const ReadOptions& options);

// Where a writer's bytes go: kept in one string (encode_mesh), or drained every kChunk bytes (write_mesh), so that
// writing a large mesh needs a 1 MiB buffer, not the whole file in memory.
class ByteSink {
 public:
  using Drain = std::function<void(std::string_view)>;
  explicit ByteSink(Drain drain = {}) : drain_(std::move(drain)) {}
  std::string& out() { return out_; }
  // The whole output will be about `total` bytes.
  void reserve(std::size_t total) { out_.reserve(drain_ ? std::min(total, kChunk + 4096) : total); }
  // Called between records: drains the buffer once it is full.
  void record_done() {
    if (drain_ && out_.size() >= kChunk) {
      drain_(out_);
      out_.clear();
    }
  }
  // Drains what is left; returns the bytes when there is no drain.
  std::string finish() {
    if (drain_) {
      drain_(out_);
      out_.clear();
    }
    return std::move(out_);
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;
  Drain drain_;
  std::string out_;
};

void encode_off(ByteSink& sink, const TriangleMesh& mesh, const MeshAttributes& attributes);
void encode_obj(ByteSink& sink, const TriangleMesh& mesh, const MeshAttributes& attributes);
void encode_ply(ByteSink& sink, const TriangleMesh& mesh, const MeshAttributes& attributes, const WriteOptions& options);
void encode_stl(ByteSink& sink, const TriangleMesh& mesh, const WriteOptions& options);

// Appends the shortest decimal that reads back as the same value.
inline void append_number(std::string& out, double v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}
inline void append_number(std::string& out, float v) {
  char buf[32];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}
inline void append_number(std::string& out, std::uint64_t v) {
  char buf[24];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}
inline void append_number(std::string& out, std::int64_t v) {
  char buf[24];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ptr);
}

}  // namespace rugosa::io_detail
