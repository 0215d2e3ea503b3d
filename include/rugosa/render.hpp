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
  double yaw = 0.6;    ///< rotation about the vertical (y) axis, radians
  double pitch = 0.3;  ///< then about the horizontal (x) axis, radians
  int supersample = 2; ///< samples per pixel along each axis
  Rgb background = {255, 255, 255};
};

/// An RGB image, row major, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< 3 bytes per pixel
};

/// Renders the mesh fitted to the image. Colours: `face_colors` (one per face) if given, else `vertex_colors`
/// (interpolated), else light grey. \throw InvalidArgument for a colour array of the wrong size.
Image render(const TriangleMesh& mesh, std::span<const Rgb> face_colors, std::span<const Rgb> vertex_colors,
             const RenderOptions& options = {});

/// Writes an 8-bit RGB PNG atomically. \throw OutputError.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace rugosa
