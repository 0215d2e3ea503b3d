// Writers for OFF, OBJ, PLY and STL. Text coordinates use std::to_chars' shortest round-trip form.

#include "io/io_internal.hpp"

#include <cstring>

namespace rugosa::io_detail {
namespace {

void append_vec(std::string& out, const Vec3& p) {
  append_number(out, p.x());
  out += ' ';
  append_number(out, p.y());
  out += ' ';
  append_number(out, p.z());
}

void append_rgb(std::string& out, const Rgb& c) {
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, std::uint64_t{c[k]});
  }
}

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little endian on every platform rugosa builds on (checked in encode_ply)
  out.append(b, sizeof(T));
}

}  // namespace

void encode_off(ByteSink& sink, const TriangleMesh& mesh, const MeshAttributes& a) {
  std::string& out = sink.out();
  sink.reserve(mesh.num_vertices() * 60 + mesh.num_faces() * 24 + 64);
  const bool vc = !a.vertex_colors.empty(), fc = !a.face_colors.empty();
  out += vc ? "COFF\n" : "OFF\n";
  append_number(out, std::uint64_t{mesh.num_vertices()});
  out += ' ';
  append_number(out, std::uint64_t{mesh.num_faces()});
  out += " 0\n";
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    append_vec(out, mesh.positions[v]);
    if (vc) {
      append_rgb(out, a.vertex_colors[v]);
      out += " 255";
    }
    out += '\n';
    sink.record_done();
  }
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    out += '3';
    for (Index v : mesh.triangles[f]) {
      out += ' ';
      append_number(out, std::uint64_t{v});
    }
    if (fc) append_rgb(out, a.face_colors[f]);
    out += '\n';
    sink.record_done();
  }
}

void encode_obj(ByteSink& sink, const TriangleMesh& mesh, const MeshAttributes& a) {
  std::string& out = sink.out();
  sink.reserve(mesh.num_vertices() * 60 + mesh.num_faces() * 24 + 64);
  out += "# written by rugosa\n";
  const bool vc = !a.vertex_colors.empty();
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    out += "v ";
    append_vec(out, mesh.positions[v]);
    if (vc)  // the common "v x y z r g b" extension, colours in [0, 1]
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_number(out, a.vertex_colors[v][k] / 255.0);
      }
    out += '\n';
    sink.record_done();
  }
  for (const Triangle& t : mesh.triangles) {
    out += 'f';
    for (Index v : t) {
      out += ' ';
      append_number(out, std::uint64_t{v} + 1);
    }
    out += '\n';
    sink.record_done();
  }
}

void encode_ply(ByteSink& sink, const TriangleMesh& mesh, const MeshAttributes& a, const WriteOptions& options) {
  static_assert(std::endian::native == std::endian::little, "the binary PLY writer assumes a little-endian host");
  const bool binary = options.binary;
  const bool single = options.precision == Precision::Float32;
  std::string& out = sink.out();
  out += "ply\n";
  out += binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  out += "comment written by rugosa\n";
  out += "element vertex " + std::to_string(mesh.num_vertices()) + "\n";
  const char* coord = single ? "float" : "double";
  for (const char* c : {"x", "y", "z"}) out += std::string("property ") + coord + " " + c + "\n";
  if (!a.vertex_colors.empty()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& s : a.vertex_scalars) out += "property float " + s.name + "\n";
  for (const auto& s : a.vertex_integers) out += "property int " + s.name + "\n";
  out += "element face " + std::to_string(mesh.num_faces()) + "\n";
  out += "property list uchar int vertex_indices\n";
  if (!a.face_colors.empty()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& s : a.face_integers) out += "property int " + s.name + "\n";
  for (const auto& s : a.face_scalars) out += "property float " + s.name + "\n";
  out += "end_header\n";

  const std::size_t vbytes =
      (single ? 12 : 24) + 3 * !a.vertex_colors.empty() + 4 * (a.vertex_scalars.size() + a.vertex_integers.size());
  const std::size_t fbytes = 13 + 3 * !a.face_colors.empty() + 4 * (a.face_integers.size() + a.face_scalars.size());
  sink.reserve(out.size() + (binary ? 1 : 3) * (mesh.num_vertices() * vbytes + mesh.num_faces() * fbytes));
  auto scalar = [&](double v) {
    if (binary)
      put(out, static_cast<float>(v));
    else {
      out += ' ';
      append_number(out, static_cast<float>(v));
    }
  };
  auto integer = [&](std::int32_t v) {
    if (binary)
      put(out, v);
    else {
      out += ' ';
      append_number(out, std::int64_t{v});
    }
  };
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3& p = mesh.positions[v];
    if (binary) {
      for (int c = 0; c < 3; ++c) single ? put(out, static_cast<float>(p[c])) : put(out, p[c]);
      if (!a.vertex_colors.empty()) out.append(reinterpret_cast<const char*>(a.vertex_colors[v].data()), 3);
    } else {
      if (single)
        for (int c = 0; c < 3; ++c) {
          if (c) out += ' ';
          append_number(out, static_cast<float>(p[c]));
        }
      else
        append_vec(out, p);
      if (!a.vertex_colors.empty()) append_rgb(out, a.vertex_colors[v]);
    }
    for (const auto& s : a.vertex_scalars) scalar(s.values[v]);
    for (const auto& s : a.vertex_integers) integer(s.values[v]);
    if (!binary) out += '\n';
    sink.record_done();
  }
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (binary) {
      out += '\3';
      for (Index v : t) put(out, static_cast<std::int32_t>(v));
      if (!a.face_colors.empty()) out.append(reinterpret_cast<const char*>(a.face_colors[f].data()), 3);
      for (const auto& s : a.face_integers) put(out, s.values[f]);
    } else {
      out += '3';
      for (Index v : t) {
        out += ' ';
        append_number(out, std::uint64_t{v});
      }
      if (!a.face_colors.empty()) append_rgb(out, a.face_colors[f]);
      for (const auto& s : a.face_integers) {
        out += ' ';
        append_number(out, std::int64_t{s.values[f]});
      }
    }
    for (const auto& s : a.face_scalars) scalar(s.values[f]);
    if (!binary) out += '\n';
    sink.record_done();
  }
}

void encode_stl(ByteSink& sink, const TriangleMesh& mesh, const WriteOptions& options) {
  std::string& out = sink.out();
  if (options.binary) {
    out.assign(80, '\0');
    const char title[] = "binary STL written by rugosa";
    std::memcpy(out.data(), title, sizeof title - 1);
    put(out, static_cast<std::uint32_t>(mesh.num_faces()));
    sink.reserve(84 + 50 * std::size_t{mesh.num_faces()});
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const Vec3 n = face_normal(mesh, f);
      for (int c = 0; c < 3; ++c) put(out, static_cast<float>(n[c]));
      for (Index v : mesh.triangles[f])
        for (int c = 0; c < 3; ++c) put(out, static_cast<float>(mesh.positions[v][c]));
      put(out, std::uint16_t{0});
      sink.record_done();
    }
    return;
  }
  out += "solid rugosa\n";
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    out += "facet normal ";
    append_vec(out, face_normal(mesh, f));
    out += "\nouter loop\n";
    for (Index v : mesh.triangles[f]) {
      out += "vertex ";
      append_vec(out, mesh.positions[v]);
      out += '\n';
    }
    out += "endloop\nendfacet\n";
    sink.record_done();
  }
  out += "endsolid rugosa\n";
}

}  // namespace rugosa::io_detail
