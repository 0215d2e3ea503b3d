// OFF reader: Geomview's Object File Format with the [ST][C][N]OFF variants. Colours, normals and texture
// coordinates after the three coordinates of a vertex, and colours after a face's indices, are ignored.

#include "io/io_internal.hpp"

#include <cctype>
#include <cmath>
#include <fmt/format.h>

namespace rugosa::io_detail {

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

  mesh.positions.resize(nv);
  for (std::uint64_t i = 0; i < nv; ++i) {
    cur.skip_space('#');
    if (cur.at_end())
      cur.fail(fmt::format("unexpected end of file: the header declares {} vertices, found {}", nv, i));
    Vec3& p = mesh.positions[i];
    for (int c = 0; c < 3; ++c) {
      if (c > 0 && cur.at_line_end('#'))
        cur.fail(fmt::format("vertex {} has fewer than 3 coordinates", i));
      p[c] = cur.number("a coordinate");
    }
    if (!p.allFinite()) cur.fail(fmt::format("vertex {} has a non-finite coordinate", i));
    cur.skip_line();
  }

  FaceSink sink(mesh, options.triangulate);
  mesh.triangles.reserve(nf);
  std::vector<Index> ids;
  for (std::uint64_t i = 0; i < nf; ++i) {
    cur.skip_space('#');
    if (cur.at_end()) cur.fail(fmt::format("unexpected end of file: the header declares {} faces, found {}", nf, i));
    const char* face_at = cur.pos();
    const std::uint64_t n = cur.unsigned_integer("the number of vertices of a face");
    if (n != 3 && !options.triangulate) cur.fail_at(face_at, non_triangle_message(n));
    if (n < 3 || n > cur.remaining()) cur.fail_at(face_at, fmt::format("face with {} vertices", n));
    ids.resize(n);
    for (std::uint64_t c = 0; c < n; ++c) {
      if (cur.at_line_end('#')) cur.fail(fmt::format("face {} lists fewer than {} vertex indices", i, n));
      const std::uint64_t v = cur.unsigned_integer("a vertex index");
      if (v >= nv) cur.fail(fmt::format("face {} uses vertex {} but there are {} vertices", i, v, nv));
      ids[c] = static_cast<Index>(v);
    }
    if (n == 3)
      sink.add_triangle(ids[0], ids[1], ids[2]);
    else
      sink.add_polygon(ids.data(), n, "line " + std::to_string(cur.line_of(face_at)));
    cur.skip_line();
  }
  cur.skip_space('#');
  if (!cur.at_end()) cur.fail(fmt::format("unexpected content after the {} faces the header declares", nf));
  out.polygons_split = sink.finish(name);
  return out;
}

}  // namespace rugosa::io_detail
