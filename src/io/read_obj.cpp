// Wavefront OBJ reader: `v` and `f` lines (with v, v/vt, v//vn, v/vt/vn corners and negative indices);
// every other statement (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) is skipped. Messages number vertices from 1, as
// OBJ does.

#include "io/io_internal.hpp"

#include <fmt/format.h>

namespace rugosa::io_detail {

MeshFile read_obj(std::string_view bytes, const std::string& name, const ReadOptions& options) {
  TextCursor cur(bytes, name);
  MeshFile out;
  out.format = MeshFormat::Obj;
  TriangleMesh& mesh = out.mesh;
  FaceSink sink(mesh, options.triangulate);
  std::vector<Index> ids;
  // Positive indices may name vertices defined later; they are range-checked once all vertices are known.
  std::uint64_t max_index = 0;
  const char* max_index_at = nullptr;

  while (true) {
    cur.skip_space();
    if (cur.at_end()) break;
    const char* line_at = cur.pos();
    const std::string_view key = cur.token();
    if (key == "v") {
      Vec3 p;
      for (int c = 0; c < 3; ++c) {
        if (cur.at_line_end('#')) cur.fail(fmt::format("vertex {} has fewer than 3 coordinates", mesh.positions.size() + 1));
        p[c] = cur.number("a coordinate");
      }
      if (!p.allFinite()) cur.fail(fmt::format("vertex {} has a non-finite coordinate", mesh.positions.size() + 1));
      if (mesh.positions.size() >= 0xfffffffeULL) cur.fail("more vertices than rugosa's 32-bit indices allow");
      mesh.positions.push_back(p);
    } else if (key == "f") {
      ids.clear();
      while (!cur.at_line_end('#')) {
        const char* at = cur.pos();
        const std::int64_t raw = cur.signed_integer("a vertex index");
        std::int64_t v = raw;
        if (raw < 0) v = static_cast<std::int64_t>(mesh.positions.size()) + raw;
        else if (raw > 0) v = raw - 1;
        if (raw == 0 || v < 0)
          cur.fail_at(at, fmt::format("vertex index {} is out of range ({} vertices so far)", raw,
                                      mesh.positions.size()));
        if (static_cast<std::uint64_t>(v) >= max_index && raw > 0) {
          max_index = static_cast<std::uint64_t>(v);
          max_index_at = at;
        }
        if (v > 0xfffffffeLL) cur.fail_at(at, "vertex index exceeds rugosa's 32-bit limit");
        ids.push_back(static_cast<Index>(v));
        // Skip /vt/vn parts of the corner.
        while (!cur.at_end() && !TextCursor::is_space(*cur.pos()) && *cur.pos() != '#') cur.set_pos(cur.pos() + 1);
      }
      if (ids.size() == 3)
        sink.add_triangle(ids[0], ids[1], ids[2]);
      else
        sink.add_polygon(ids.data(), ids.size(), "line " + std::to_string(cur.line_of(line_at)));
    }
    cur.skip_line();
  }
  if (max_index_at != nullptr && max_index >= mesh.positions.size())
    cur.fail_at(max_index_at, fmt::format("vertex index {} is out of range ({} vertices in the file)", max_index + 1,
                                          mesh.positions.size()));
  if (mesh.positions.empty() && mesh.triangles.empty()) throw InputError(name, "", "no vertices or faces found");
  out.polygons_split = sink.finish(name);
  return out;
}

}  // namespace rugosa::io_detail
