#pragma once
/// \file render.hpp
/// A small offscreen renderer for pictures of results (segmentations, roughness maps): orthographic view,
/// z-buffer, two-sided Lambert shading, per-face or per-vertex colours, supersampled. PNG output through zlib.

#include <rugosa/io.hpp>
#include <rugosa/mesh.hpp>

#include <filesystem>
#include <span>
#include <vector>

namespace rugosa {

/// Options of render().
struct RenderOptions {
  int width = 800, height = 800;
  /// The model's up axis and the direction it faces the viewer from (unit, orthogonal): the picture shows `up`
  /// upwards and looks at the model from `front` before yaw, pitch and roll turn it.
  Vec3 up = Vec3::UnitY(), front = Vec3::UnitZ();
  double yaw = 0.6;    ///< rotation about the vertical (up) axis, radians
  double pitch = 0.3;  ///< then about the horizontal axis, radians
  double roll = 0;     ///< then about the viewing direction, radians
  int supersample = 2; ///< samples per pixel along each axis
  Rgb background = {255, 255, 255};
};

/// An RGB image, row major, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel
};

/// The front direction that goes with an up axis (+Y: +Z, -Y: -Z, +Z: -Y, -Z: +Y, +X: +Z, -X: -Z), as the report's
/// viewer takes it: a model is seen upright from its front. \pre `up` is a signed unit axis.
Vec3 front_for_up(const Vec3& up);

/// The front of a model standing along `up` (a signed unit axis), by a heuristic: of the two axes across `up`,
/// the one along which the surface's centroid lies farthest from the bounding box's middle (relative to the
/// extent: models are mostly symmetric from left to right, not from front to back), towards the centroid (a face
/// and chest weigh more than a bun of hair or a back). A turn of `--view 180,0` shows the other side.
Vec3 front_of(const TriangleMesh& mesh, const Vec3& up);

/// Renders the mesh fitted to the image. Colours: `face_colors` (one per face) if given, else `vertex_colors`
/// (interpolated), else light grey. \throw InvalidArgument for a colour array of the wrong size.
Image render(const TriangleMesh& mesh, std::span<const Rgb> face_colors, std::span<const Rgb> vertex_colors,
             const RenderOptions& options = {});

/// Writes an 8-bit RGB PNG atomically. \throw OutputError.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace rugosa
