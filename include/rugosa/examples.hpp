#pragma once
/// \file examples.hpp
/// Built-in semi-regular meshes with known ground truth: a test corpus and the default input of the CLI.

#include <rugosa/mesh.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace rugosa {

/// The built-in shapes.
enum class ExampleShape {
  Sphere,  ///< unit sphere over an icosahedron (12 vertices of valence 5, 20 faces); closed, genus 0
  Torus,   ///< ring torus (R = 1, r = 0.4) over a 8 x 4 grid with alternating diagonals (valences 4 and 8); genus 1
  Patch,   ///< open height field over a 4 x 4 grid with alternating diagonals; one boundary loop
};

/// Parses "sphere", "torus" or "patch". \throw InvalidArgument otherwise.
ExampleShape parse_example_shape(const std::string& name);
/// The names of all shapes, for help texts.
std::vector<std::string> example_shape_names();

/// Options of make_example().
struct ExampleOptions {
  int levels = 5;           ///< rounds of 1-to-4 subdivision over the base mesh (0..10)
  std::uint64_t seed = 1;   ///< seeds the noise: same seed, same mesh, on every platform
  double roughness = 0.5;   ///< noise amplitude in units of the level's mean edge length (0 = smooth)
  /// Tangential part of the noise, relative to the normal part: real rough surfaces are not displaced along the
  /// normal only, and the polar-angle measures need a direction to see.
  double tangential = 0.5;
};

/// A built-in example and its ground truth.
struct Example {
  TriangleMesh mesh;                  ///< the semi-regular mesh (level-ordered vertices: base first)
  TriangleMesh base;                  ///< its level-0 base mesh (the first #V0 vertices of `mesh`)
  std::vector<std::int32_t> face_truth;    ///< #F: 1 where the face's centre lies in the rough region, else 0
  std::vector<std::int32_t> vertex_truth;  ///< #V: 1 where the vertex lies in the rough region, else 0
  int levels = 0;
};

/// Builds an example: `levels` rounds of 1-to-4 subdivision in which every new vertex is placed on the smooth
/// shape and, inside a fixed rough region, displaced by uniform noise of amplitude `roughness` x the level's
/// mean edge length along the normal (and `tangential` times that in a random tangent direction). Every
/// wavelet level therefore sees the noise.
/// \throw InvalidArgument for levels outside 0..10 or negative roughness.
Example make_example(ExampleShape shape, const ExampleOptions& options = {});

/// Options of roughen().
struct RoughenOptions {
  /// Edges on the dense side (position along `dense_axis` above the surface centroid) are split until they are at
  /// most the input's mean edge length over this; the other side keeps the input's edges. 1: no density change.
  double refine = 3.0;
  /// Share of the input's edges split once more at random, anywhere, so that the connectivity is irregular on
  /// both sides (valences other than the input's).
  double random_splits = 0.2;
  /// Noise amplitude along the vertex normals on the rough side (position along `rough_axis` above the centroid),
  /// in units of the input's mean edge length: one length for the whole mesh, however dense it is locally.
  double amplitude = 0.5;
  int dense_axis = 0;  ///< 0, 1, 2: x, y, z
  int rough_axis = 1;  ///< 0, 1, 2: x, y, z
  std::uint64_t seed = 1;  ///< seeds the random splits and the noise
  std::size_t max_faces = 50'000'000;  ///< refused beyond this (a split makes at most 3 more faces per edge)
};

/// A mesh with a rough region known by construction.
struct RoughenedMesh {
  TriangleMesh mesh;
  std::vector<std::int32_t> face_truth;    ///< #F: 1 where the face's centre (before the noise) is on the rough side
  std::vector<std::int32_t> vertex_truth;  ///< #V: 1 for the vertices the noise moved
  double amplitude = 0;                    ///< the noise amplitude in the mesh's units
};

/// Retriangulates `smooth` unevenly and roughens one side of it, for tests with a truth on irregular meshes:
/// edges are split at their midpoints (the surface does not move) until the dense side's are short enough, plus
/// random splits everywhere, then the vertices on the rough side move along their normals by uniform noise in
/// [-amplitude, amplitude]. The two sides cut across each other, so the rough region is dense in one part and
/// sparse in another. Deterministic for a seed on every platform.
/// 	hrow InvalidArgument for refine < 1, random_splits outside [0, 1], a negative amplitude or an axis outside
/// 0..2; MeshError for a mesh without faces or without edge length.
RoughenedMesh roughen(const TriangleMesh& smooth, const RoughenOptions& options = {});

}  // namespace rugosa
