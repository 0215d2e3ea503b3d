// STL reader (ASCII and binary). STL stores every triangle's corners separately; corners with exactly the
// same coordinates are welded into one vertex (-0 and +0 count as the same).

#include "io/io_internal.hpp"

#include <bit>
#include <cstring>
#include <fmt/format.h>
#include <unordered_map>

namespace rugosa::io_detail {
namespace {

struct KeyHash {
  std::size_t operator()(const std::array<std::uint64_t, 3>& k) const noexcept {
    std::uint64_t h = k[0] * 0x9e3779b97f4a7c15ULL;
    h = (h ^ (h >> 29) ^ k[1]) * 0xbf58476d1ce4e5b9ULL;
    h = (h ^ (h >> 32) ^ k[2]) * 0x94d049bb133111ebULL;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

class Welder {
 public:
  Welder(TriangleMesh& mesh, std::size_t expected) : mesh_(mesh) { map_.reserve(expected); }
  Index add(const Vec3& p) {
    std::array<std::uint64_t, 3> key;
    for (int c = 0; c < 3; ++c) key[c] = std::bit_cast<std::uint64_t>(p[c] == 0.0 ? 0.0 : p[c]);
    auto [it, inserted] = map_.try_emplace(key, mesh_.num_vertices());
    if (inserted) mesh_.positions.push_back(p);
    return it->second;
  }

 private:
  TriangleMesh& mesh_;
  std::unordered_map<std::array<std::uint64_t, 3>, Index, KeyHash> map_;
};

MeshFile read_binary(std::string_view b, const std::string& name) {
  std::uint32_t n = 0;
  std::memcpy(&n, b.data() + 80, 4);
  const std::uint64_t need = 84 + 50 * std::uint64_t{n};
  if (need != b.size())
    throw InputError(name, "byte 80",
                     fmt::format("binary STL declares {} triangles ({} bytes) but the file has {} bytes", n, need,
                                 b.size()));
  MeshFile out;
  out.format = MeshFormat::Stl;
  out.precision = Precision::Float32;
  out.mesh.triangles.reserve(n);
  Welder weld(out.mesh, std::size_t{n} / 2 + 3);
  const char* p = b.data() + 84;
  for (std::uint32_t f = 0; f < n; ++f, p += 50) {
    Triangle t;
    for (int c = 0; c < 3; ++c) {
      float xyz[3];
      std::memcpy(xyz, p + 12 + 12 * c, 12);
      const Vec3 v(xyz[0], xyz[1], xyz[2]);
      if (!v.allFinite())
        throw InputError(name, "byte " + std::to_string(p + 12 + 12 * c - b.data()),
                         fmt::format("triangle {} has a non-finite coordinate", f));
      t[c] = weld.add(v);
    }
    out.mesh.triangles.push_back(t);
  }
  return out;
}

MeshFile read_ascii(std::string_view b, const std::string& name) {
  TextCursor cur(b, name);
  MeshFile out;
  out.format = MeshFormat::Stl;
  Welder weld(out.mesh, b.size() / 200);
  auto expect = [&](std::string_view word) {
    cur.skip_space();
    const char* at = cur.pos();
    const std::string_view t = cur.token();
    if (t != word) cur.fail_at(at, fmt::format("expected '{}', found {}", word, t.empty() ? "end of file" : quote_token(t)));
  };
  cur.skip_space();
  bool any_solid = false;
  while (!cur.at_end()) {
    expect("solid");
    any_solid = true;
    cur.skip_line();  // the solid's name
    while (true) {
      cur.skip_space();
      const char* at = cur.pos();
      const std::string_view t = cur.token();
      if (t == "endsolid") {
        cur.skip_line();
        break;
      }
      if (t != "facet") cur.fail_at(at, fmt::format("expected 'facet' or 'endsolid', found {}", t.empty() ? "end of file" : quote_token(t)));
      expect("normal");
      for (int c = 0; c < 3; ++c) cur.number("a normal coordinate");
      expect("outer");
      expect("loop");
      Triangle tri;
      for (int k = 0; k < 3; ++k) {
        expect("vertex");
        Vec3 v;
        for (int c = 0; c < 3; ++c) v[c] = cur.number("a coordinate");
        if (!v.allFinite()) cur.fail("non-finite coordinate");
        tri[k] = weld.add(v);
      }
      expect("endloop");
      expect("endfacet");
      out.mesh.triangles.push_back(tri);
    }
    cur.skip_space();
  }
  if (!any_solid) throw InputError(name, "", "no solid found");
  return out;
}

}  // namespace

MeshFile read_stl(std::string_view bytes, const std::string& name, const ReadOptions&) {
  std::size_t i = 0;
  while (i < bytes.size() && TextCursor::is_space(bytes[i])) ++i;
  const bool looks_ascii = bytes.substr(i).starts_with("solid");
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    // Binary files may also start with "solid": the exact size decides.
    if (!looks_ascii || 84 + 50 * std::uint64_t{n} == bytes.size()) return read_binary(bytes, name);
  }
  if (!looks_ascii) throw InputError(name, "", "neither ASCII STL (no 'solid') nor binary STL (under 84 bytes)");
  return read_ascii(bytes, name);
}

}  // namespace rugosa::io_detail
