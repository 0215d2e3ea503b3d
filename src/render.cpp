// Offscreen rendering of meshes to PNG (a plain z-buffer rasteriser; PNG chunks with zlib's deflate and CRC).

#include <rugosa/errors.hpp>
#include <rugosa/render.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <zlib.h>

namespace rugosa {

Vec3 front_for_up(const Vec3& up) {
  if (up.z() != 0) return Vec3(0, -up.z(), 0);
  const double sign = up.x() + up.y();
  return Vec3(0, 0, sign);
}

Vec3 front_of(const TriangleMesh& mesh, const Vec3& up) {
  int along = 0;
  up.cwiseAbs().maxCoeff(&along);
  const BoundingBox box = bounding_box(mesh);
  if (mesh.num_faces() == 0 || !(box.diagonal() > 0)) return front_for_up(up);
  const int a = (along + 1) % 3, b = (along + 2) % 3;
  const Vec3 size = box.max - box.min, middle = 0.5 * (box.min + box.max);
  double area = 0;
  const Vec3 centroid = surface_centroid(mesh, &area);
  if (!(area > 0)) return front_for_up(up);
  Vec3 front = Vec3::Zero();
  auto asymmetry = [&](int axis) { return size[axis] > 0 ? (centroid[axis] - middle[axis]) / size[axis] : 0.0; };
  const int depth = std::abs(asymmetry(a)) >= std::abs(asymmetry(b)) ? a : b;
  front[depth] = asymmetry(depth) < 0 ? -1 : 1;
  return front;
}

Image render(const TriangleMesh& mesh, std::span<const Rgb> face_colors, std::span<const Rgb> vertex_colors,
             const RenderOptions& o) {
  if (!(o.up.norm() > 0) || !(o.front.norm() > 0) || std::abs(o.up.normalized().dot(o.front.normalized())) > 1e-9)
    throw InvalidArgument("render: up and front must be non-zero and orthogonal");
  if (!face_colors.empty() && face_colors.size() != mesh.num_faces())
    throw InvalidArgument("render: one face colour per face expected");
  if (!vertex_colors.empty() && vertex_colors.size() != mesh.num_vertices())
    throw InvalidArgument("render: one vertex colour per vertex expected");
  const int ss = std::max(1, o.supersample);
  const int W = o.width * ss, H = o.height * ss;
  // The model's frame (right, up, front) onto the picture's (x, y, z), then the turns.
  Eigen::Matrix3d frame;
  frame.row(0) = o.up.cross(o.front).normalized();
  frame.row(1) = o.up.normalized();
  frame.row(2) = o.front.normalized();
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(o.roll, Vec3::UnitZ()) * Eigen::AngleAxisd(o.pitch, Vec3::UnitX()) *
                               Eigen::AngleAxisd(o.yaw, Vec3::UnitY()))
                                  .toRotationMatrix() *
                              frame;
  const BoundingBox box = bounding_box(mesh);
  const Vec3 centre = 0.5 * (box.min + box.max);
  std::vector<Vec3> p(mesh.num_vertices());
  double extent = 1e-30;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    p[v] = rot * (mesh.positions[v] - centre);
    extent = std::max({extent, std::abs(p[v].x()), std::abs(p[v].y())});
  }
  const double scale = 0.45 * std::min(W, H) / extent;
  for (Vec3& q : p) q = Vec3(0.5 * W + scale * q.x(), 0.5 * H - scale * q.y(), q.z());

  std::vector<float> depth(std::size_t(W) * H, -INFINITY);
  std::vector<float> img(std::size_t(W) * H * 3);
  for (std::size_t i = 0; i < std::size_t(W) * H; ++i)
    for (int c = 0; c < 3; ++c) img[3 * i + c] = o.background[c];
  const Rgb grey = {200, 200, 200};
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 n = rot * face_normal(mesh, f);
    const double shade = 0.3 + 0.7 * std::abs(n.z());
    const Vec3 &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (area == 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(W - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(H - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
        const double w1 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
        const double w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = static_cast<float>(w0 * a.z() + w1 * b.z() + w2 * c.z());
        const std::size_t i = std::size_t(y) * W + x;
        if (z <= depth[i]) continue;
        depth[i] = z;
        for (int k = 0; k < 3; ++k) {
          double col;
          if (!face_colors.empty())
            col = face_colors[f][k];
          else if (!vertex_colors.empty())
            col = w0 * vertex_colors[t[0]][k] + w1 * vertex_colors[t[1]][k] + w2 * vertex_colors[t[2]][k];
          else
            col = grey[k];
          img[3 * i + k] = static_cast<float>(col * shade);
        }
      }
  }
  Image out;
  out.width = o.width;
  out.height = o.height;
  out.rgb.resize(std::size_t(o.width) * o.height * 3);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        for (int dy = 0; dy < ss; ++dy)
          for (int dx = 0; dx < ss; ++dx) s += img[3 * (std::size_t(y * ss + dy) * W + (x * ss + dx)) + k];
        out.rgb[3 * (std::size_t(y) * o.width + x) + k] =
            static_cast<std::uint8_t>(std::clamp(std::lround(s / (ss * ss)), 0L, 255L));
      }
  return out;
}

namespace {
void put_be32(std::string& s, std::uint32_t v) {
  for (int i = 3; i >= 0; --i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}
void chunk(std::string& png, const char* type, const std::string& data) {
  put_be32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  put_be32(png, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
}
}  // namespace

void write_png(const std::filesystem::path& path, const Image& im) {
  std::string raw;
  raw.reserve((std::size_t(im.width) * 3 + 1) * im.height);
  for (int y = 0; y < im.height; ++y) {
    raw += '\0';  // filter: none
    raw.append(reinterpret_cast<const char*>(im.rgb.data()) + std::size_t(y) * im.width * 3, std::size_t(im.width) * 3);
  }
  uLongf size = compressBound(raw.size());
  std::string z(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6) != Z_OK)
    throw OutputError(path.string() + ": PNG compression failed");
  z.resize(size);
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put_be32(ihdr, static_cast<std::uint32_t>(im.width));
  put_be32(ihdr, static_cast<std::uint32_t>(im.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  write_file_atomic(path, png);
}

}  // namespace rugosa
