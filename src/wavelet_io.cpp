// Wavelet decompositions on disk (format in include/rugosa/wavelet_io.hpp).

#include "io/io_internal.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/io.hpp>
#include <rugosa/wavelet_io.hpp>

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace rugosa {
namespace fs = std::filesystem;
namespace {

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string(), "", "cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A binary little-endian PLY written by rugosa: checks the header is exactly `header` and returns the body.
std::string_view body_after(const std::string& bytes, const std::string& header, const fs::path& p) {
  if (bytes.compare(0, header.size(), header) != 0)
    throw InputError(p.string(), "line 1", "not a rugosa wavelet file of the expected layout");
  return std::string_view(bytes).substr(header.size());
}

std::string coefficient_header(std::size_t n) {
  return fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment rugosa wavelet coefficients\nelement coefficient {}\n"
      "property double dx\nproperty double dy\nproperty double dz\nproperty uint a\nproperty uint b\nend_header\n",
      n);
}

std::string order_header(std::size_t nv, std::size_t nf) {
  return fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment rugosa input order\nelement vertex {}\nproperty uint rank\n"
      "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
      nv, nf);
}

}  // namespace

void save_decomposition(const fs::path& dir, const SubdivisionHierarchy& h, const TriangleMesh& input,
                        const WaveletDecomposition& d, const LiftingOptions& options) {
  write_folder(dir, [&](const fs::path& tmp) {
    TriangleMesh base;
    base.positions = d.base;
    base.triangles = h.levels[0].triangles;
    write_mesh(tmp / "base.ply", base);
    for (int j = 0; j < h.depth(); ++j) {
      const auto& c = d.coefficients[j];
      std::string out = coefficient_header(c.size());
      out.reserve(out.size() + c.size() * 32);
      for (std::size_t e = 0; e < c.size(); ++e) {
        for (int k = 0; k < 3; ++k) put(out, c[e][k]);
        put(out, h.levels[j].edges[e][0]);
        put(out, h.levels[j].edges[e][1]);
      }
      write_file_atomic(tmp / fmt::format("coefficients-{}.ply", j), out);
    }
    std::string order = order_header(input.num_vertices(), input.num_faces());
    for (Index v = 0; v < input.num_vertices(); ++v) put(order, h.vertex_rank[v]);
    for (const Triangle& t : input.triangles) {
      order += '\3';
      for (Index v : t) put(order, v);
    }
    write_file_atomic(tmp / "input-order.ply", order);
    nlohmann::ordered_json j = {{"format", "rugosa-wavelets-1"},      {"levels", h.depth()},
                                {"predict", to_string(options.predict)}, {"update", to_string(options.update)},
                                {"order", to_string(options.order)},     {"normalize", options.normalize}};
    write_file_atomic(tmp / "lifting.json", j.dump(2) + "\n");
  });
}

StoredDecomposition load_decomposition(const fs::path& dir) {
  StoredDecomposition s;
  const fs::path meta = dir / "lifting.json";
  std::error_code ec;
  if (!fs::exists(dir, ec)) throw InputError(dir.string(), "", "no such folder (give the folder `rugosa analyze` wrote)");
  if (!fs::is_directory(dir, ec))
    throw InputError(dir.string(), "", "not a folder (give the folder `rugosa analyze` wrote)");
  if (!fs::exists(meta)) throw InputError(dir.string(), "", "not a rugosa analysis folder (no lifting.json)");
  int levels = 0;
  try {
    const auto j = nlohmann::json::parse(slurp(meta));
    if (j.at("format") != "rugosa-wavelets-1") throw InputError(meta.string(), "", "unknown format");
    levels = j.at("levels").get<int>();
    s.options.predict = parse_prediction(j.at("predict").get<std::string>());
    s.options.update = parse_update(j.at("update").get<std::string>());
    s.options.order = parse_order(j.at("order").get<std::string>());
    s.options.normalize = j.at("normalize").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(meta.string(), "", std::string("bad JSON: ") + e.what());
  } catch (const InvalidArgument& e) {
    throw InputError(meta.string(), "", e.what());
  }
  if (levels < 0 || levels > 16) throw InputError(meta.string(), "", fmt::format("bad level count {}", levels));
  const MeshFile base = read_mesh(dir / "base.ply");
  // The finest level has 4^J times the base's faces, and input-order.ply 13 bytes for each: a level count the
  // files cannot hold is refused before the hierarchy is built (16 levels over 20 faces would be 86 billion).
  const fs::path op = dir / "input-order.ply";
  std::error_code error;
  const std::uintmax_t order_bytes = fs::file_size(op, error);
  if (error) throw InputError(op.string(), "", "cannot read: " + error.message());
  const std::uint64_t finest_faces = std::uint64_t{base.mesh.num_faces()} << (2 * levels);
  if (order_bytes / 13 < finest_faces)
    throw InputError(
        op.string(), "",
        fmt::format("{} bytes, too few for the {} faces of {} levels over the base's {} (lifting.json)",
                    order_bytes, finest_faces, levels, base.mesh.num_faces()));
  s.hierarchy = hierarchy_from_base(base.mesh.triangles, base.mesh.num_vertices(), levels);
  s.decomposition.base = base.mesh.positions;
  s.decomposition.coefficients.resize(levels);
  for (int j = 0; j < levels; ++j) {
    const fs::path p = dir / fmt::format("coefficients-{}.ply", j);
    const std::string bytes = slurp(p);
    const std::size_t n = s.hierarchy.levels[j].edges.size();
    const std::string_view body = body_after(bytes, coefficient_header(n), p);
    if (body.size() != n * 32)
      throw InputError(p.string(), "", fmt::format("{} bytes of coefficients, expected {}", body.size(), n * 32));
    auto& c = s.decomposition.coefficients[j];
    c.resize(n);
    for (std::size_t e = 0; e < n; ++e) {
      std::memcpy(c[e].data(), body.data() + 32 * e, 24);
      Index ab[2];
      std::memcpy(ab, body.data() + 32 * e + 24, 8);
      if (ab[0] != s.hierarchy.levels[j].edges[e][0] || ab[1] != s.hierarchy.levels[j].edges[e][1])
        throw InputError(p.string(), fmt::format("coefficient {}", e), "edge does not match the base mesh's hierarchy");
    }
  }
  const std::string bytes = slurp(op);
  const Index nv = s.hierarchy.levels[levels].num_vertices;
  const std::size_t nf = s.hierarchy.levels[levels].triangles.size();
  const std::string_view body = body_after(bytes, order_header(nv, nf), op);
  if (body.size() != std::size_t{nv} * 4 + nf * 13)
    throw InputError(op.string(), "", "size does not match the hierarchy");
  s.hierarchy.vertex_rank.resize(nv);
  std::memcpy(s.hierarchy.vertex_rank.data(), body.data(), std::size_t{nv} * 4);
  s.hierarchy.vertex_order.assign(nv, kInvalidIndex);
  for (Index v = 0; v < nv; ++v) {
    const Index r = s.hierarchy.vertex_rank[v];
    if (r >= nv || s.hierarchy.vertex_order[r] != kInvalidIndex)
      throw InputError(op.string(), fmt::format("vertex {}", v), "ranks are not a permutation");
    s.hierarchy.vertex_order[r] = v;
  }
  s.input_triangles.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const char* p = body.data() + std::size_t{nv} * 4 + 13 * f;
    if (*p != 3) throw InputError(op.string(), fmt::format("face {}", f), "not a triangle");
    std::memcpy(s.input_triangles[f].data(), p + 1, 12);
    for (Index v : s.input_triangles[f])
      if (v >= nv) throw InputError(op.string(), fmt::format("face {}", f), "vertex index out of range");
  }
  return s;
}

TriangleMesh input_order_mesh(const SubdivisionHierarchy& h, const std::vector<Triangle>& tris,
                              std::span<const Vec3> x) {
  TriangleMesh m;
  m.triangles = tris;
  m.positions.resize(x.size());
  for (Index v = 0; v < m.positions.size(); ++v) m.positions[v] = x[h.vertex_rank[v]];
  return m;
}

TriangleMesh synthesize_mesh(const StoredDecomposition& s) {
  const std::vector<Vec3> x = LiftingTransform(s.hierarchy, s.options).synthesize(s.decomposition);
  return input_order_mesh(s.hierarchy, s.input_triangles, x);
}

}  // namespace rugosa
