// OFF reader: Geomview's Object File Format with the [ST][C][N]OFF variants. Colours, normals and texture
// coordinates after the three coordinates of a vertex, and colours after a face's indices, are ignored.
// Large files are parsed by two threads: a quick scan finds the middle record of each section, then each half
// is parsed on its own (the parse dominates; the scan only looks for newlines).

#include "io/io_internal.hpp"
#include "parallel.hpp"

#include <fmt/format.h>
#include <cctype>
#include <cmath>

namespace rugosa::io_detail {
namespace {

constexpr std::uint64_t kParallelRecords = 1 << 16;

// Start of the `count`-th record line from p (records are non-blank lines not starting with '#'), or nullptr
// when the file ends first. `half` receives the start of record count / 2.
const char* scan_records(const char* p, const char* end, std::uint64_t count, const char*& half) {
  half = nullptr;
  for (std::uint64_t i = 0; i < count; ++i) {
    while (true) {  // to the next record line
      while (p < end && TextCursor::is_space(*p)) ++p;
      if (p < end && *p == '#') {
        const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
        p = nl ? static_cast<const char*>(nl) + 1 : end;
        continue;
      }
      break;
    }
    if (p >= end) return nullptr;
    if (i == count / 2) half = p;
    const void* nl = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    p = nl ? static_cast<const char*>(nl) + 1 : end;
  }
  return p;
}

void parse_vertices(TextCursor& cur, std::vector<Vec3>& positions, std::uint64_t first, std::uint64_t last,
                    std::uint64_t total) {
  for (std::uint64_t i = first; i < last; ++i) {
    cur.skip_space('#');
    if (cur.at_end())
      cur.fail(fmt::format("unexpected end of file: the header declares {} vertices, found {}", total, i));
    Vec3& p = positions[i];
    for (int c = 0; c < 3; ++c) {
      if (c > 0 && cur.at_line_end('#')) cur.fail(fmt::format("vertex {} has fewer than 3 coordinates", i));
      p[c] = cur.number("a coordinate");
    }
    if (!p.allFinite()) cur.fail(fmt::format("vertex {} has a non-finite coordinate", i));
    cur.skip_line();
  }
}

// Reads "3 a b c" followed by the end of the line, a comment or more fields, with no call per number. Leaves
// the cursor untouched and returns false on anything else (the general parser then reports it).
bool plain_triangle(const char* p, TextCursor& cur, Triangle& t) {
  const char* end = p + cur.remaining();
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  if (end - p < 8 || p[0] != '3' || !blank(p[1])) return false;
  p += 2;
  for (int k = 0; k < 3; ++k) {
    while (p < end && blank(*p)) ++p;
    const char* first = p;
    std::uint64_t v = 0;
    while (p < end && static_cast<unsigned>(*p - '0') < 10u && p - first < 10) v = v * 10 + static_cast<unsigned>(*p++ - '0');
    if (p == first || v > 0xfffffffeULL || (p < end && !TextCursor::is_space(*p) && *p != '#')) return false;
    t[k] = static_cast<Index>(v);
  }
  cur.set_pos(p);
  return true;
}

// Faces [first, last). Triangles go to `out[i]` when `out` is given (no splitting), else through `sink`.
void parse_faces(TextCursor& cur, std::uint64_t first, std::uint64_t last, std::uint64_t total, std::uint64_t nv,
                 Triangle* out, FaceSink* sink, bool triangulate) {
  std::vector<Index> ids;
  for (std::uint64_t i = first; i < last; ++i) {
    cur.skip_space('#');
    if (cur.at_end())
      cur.fail(fmt::format("unexpected end of file: the header declares {} faces, found {}", total, i));
    const char* face_at = cur.pos();
    if (Triangle t; plain_triangle(face_at, cur, t)) {  // "3 a b c": most of an OFF file
      if (t[0] >= nv || t[1] >= nv || t[2] >= nv) {
        const Index bad = t[0] >= nv ? t[0] : t[1] >= nv ? t[1] : t[2];
        cur.fail(fmt::format("face {} uses vertex {} but there are {} vertices", i, bad, nv));
      }
      if (out != nullptr)
        out[i] = t;
      else
        sink->add_triangle(t[0], t[1], t[2]);
      cur.skip_line();
      continue;
    }
    const std::uint64_t n = cur.unsigned_integer("the number of vertices of a face");
    if (n != 3 && !triangulate) cur.fail_at(face_at, non_triangle_message(n));
    if (n < 3 || n > cur.remaining()) cur.fail_at(face_at, fmt::format("face with {} vertices", n));
    ids.resize(n);
    for (std::uint64_t c = 0; c < n; ++c) {
      if (cur.at_line_end('#')) cur.fail(fmt::format("face {} lists fewer than {} vertex indices", i, n));
      const std::uint64_t v = cur.unsigned_integer("a vertex index");
      if (v >= nv) cur.fail(fmt::format("face {} uses vertex {} but there are {} vertices", i, v, nv));
      ids[c] = static_cast<Index>(v);
    }
    if (out != nullptr)
      out[i] = {ids[0], ids[1], ids[2]};
    else if (n == 3)
      sink->add_triangle(ids[0], ids[1], ids[2]);
    else
      sink->add_polygon(ids.data(), n, "line " + std::to_string(cur.line_of(face_at)));
    cur.skip_line();
  }
}

// Runs f(cursor, first, last) on [0, half) here and on [half, count) on the helper thread, from `mid`.
// The first error in file order wins (run_two_parts() rethrows the first part's first).
template <typename F>
void in_two_halves(std::string_view bytes, const std::string& name, const char* start, const char* mid,
                   std::uint64_t count, F f) {
  detail::run_two_parts(true, [&](int part) {
    TextCursor c(bytes, name);
    c.set_pos(part == 0 ? start : mid);
    f(c, part == 0 ? 0 : count / 2, part == 0 ? count / 2 : count);
  });
}

}  // namespace

MeshFile read_off(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  TextCursor cur(bytes, name);
  MeshFile out;
  out.format = MeshFormat::Off;
  TriangleMesh& mesh = out.mesh;

  cur.skip_space('#');
  if (cur.at_end()) throw InputError(name, "", "empty file");
  const char* keyword_at = cur.pos();
  if (!(std::isdigit(static_cast<unsigned char>(*cur.pos())))) {  // the keyword is optional in practice
    const std::string_view kw = cur.token();
    std::string_view k = kw;
    if (k.starts_with("ST")) k.remove_prefix(2);
    if (k.starts_with("C")) k.remove_prefix(1);
    if (k.starts_with("N")) k.remove_prefix(1);
    if (k.starts_with("4") || k.starts_with("n"))
      cur.fail_at(keyword_at, fmt::format("{} is not a 3-D OFF file", quote_token(kw)));
    if (k != "OFF") cur.fail_at(keyword_at, fmt::format("expected the OFF keyword, found {}", quote_token(kw)));
    if (!cur.at_line_end('#')) {
      const char* at = cur.pos();
      if (cur.token() == "BINARY") cur.fail_at(at, "binary OFF is not supported; convert it to binary PLY");
      cur.set_pos(at);
    }
  }
  cur.skip_space('#');
  const char* counts_at = cur.pos();
  const std::uint64_t nv = cur.unsigned_integer("the vertex count");
  const std::uint64_t nf = cur.unsigned_integer("the face count");
  if (!cur.at_line_end('#')) cur.unsigned_integer("the edge count");
  const std::string counts_line = "line " + std::to_string(cur.line_of(counts_at));  // once: O(header)
  // Every vertex needs at least "0 0 0\n" (6 bytes), every face "3 0 1 2\n" (8 bytes).
  check_count_fits(nv, 6, cur.remaining(), "vertices", name, counts_line);
  check_count_fits(nf, 8, cur.remaining(), "faces", name, counts_line);
  cur.skip_line();

  const char* end = bytes.data() + bytes.size();
  mesh.positions.resize(nv);
  const char* mid = nullptr;
  const char* faces_start = nv >= kParallelRecords ? scan_records(cur.pos(), end, nv, mid) : nullptr;
  if (faces_start != nullptr) {
    in_two_halves(bytes, name, cur.pos(), mid, nv, [&](TextCursor& c, std::uint64_t a, std::uint64_t b) {
      parse_vertices(c, mesh.positions, a, b, nv);
    });
    cur.set_pos(faces_start);
  } else {
    parse_vertices(cur, mesh.positions, 0, nv, nv);  // small, or cut short: the sequential parse names the line
  }

  FaceSink sink(mesh, options.triangulate);
  const char* tail = nf >= kParallelRecords && !options.triangulate ? scan_records(cur.pos(), end, nf, mid) : nullptr;
  if (tail != nullptr) {
    mesh.triangles.resize(nf);
    in_two_halves(bytes, name, cur.pos(), mid, nf, [&](TextCursor& c, std::uint64_t a, std::uint64_t b) {
      parse_faces(c, a, b, nf, nv, mesh.triangles.data(), nullptr, false);
    });
    cur.set_pos(tail);
  } else {
    mesh.triangles.reserve(nf);
    parse_faces(cur, 0, nf, nf, nv, nullptr, &sink, options.triangulate);
  }
  cur.skip_space('#');
  if (!cur.at_end()) cur.fail(fmt::format("unexpected content after the {} faces the header declares", nf));
  out.polygons_split = sink.finish(name);
  return out;
}

}  // namespace rugosa::io_detail
