#pragma once
/// \file io.hpp
/// Reading and writing triangle meshes (OFF, OBJ, PLY, STL) and per-face label files (.seg).
/// Readers never allocate more than the file's size allows, whatever its header claims, and report
/// every problem as an InputError naming the file, the line or byte offset, and the problem.
/// Writers write to a temporary file and rename it, so no partial output survives a failure.

#include <rugosa/mesh.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rugosa {

/// Mesh file formats.
enum class MeshFormat { Off, Obj, Ply, Stl };

/// Precision in which a file stores coordinates.
enum class Precision { Float32, Float64 };

/// The format named by a path's extension (case-insensitive .off .obj .ply .stl), if any.
std::optional<MeshFormat> format_from_extension(const std::filesystem::path& path);

/// The number a format gives its first vertex and face (1 for OBJ, 0 for the others): messages about a mesh read
/// from a file count as the file does.
Index first_index_of(MeshFormat format);

/// Options of read_mesh().
struct ReadOptions {
  std::optional<MeshFormat> format;  ///< default: from the extension, else from the content
  bool triangulate = false;          ///< fan-split convex polygons instead of rejecting non-triangles
  bool attributes = false;           ///< PLY: also read the other vertex and face properties (MeshFile::attributes)
};

/// A named per-element scalar signal, written as a PLY property of that name.
struct NamedScalars {
  std::string name;
  std::vector<double> values;
};
/// A named per-element integer signal (a `label`, say), written as a PLY int property.
struct NamedIntegers {
  std::string name;
  std::vector<std::int32_t> values;
};
using Rgb = std::array<std::uint8_t, 3>;

/// Optional signals written next to a mesh. Each non-empty vector has one entry per vertex (or face).
struct MeshAttributes {
  std::vector<Rgb> vertex_colors;
  std::vector<Rgb> face_colors;
  std::vector<NamedScalars> vertex_scalars;
  std::vector<NamedIntegers> vertex_integers;
  std::vector<NamedScalars> face_scalars;
  std::vector<NamedIntegers> face_integers;
};

/// A mesh read from a file.
struct MeshFile {
  TriangleMesh mesh;
  MeshFormat format = MeshFormat::Off;      ///< format the file was read as
  Precision precision = Precision::Float64;  ///< coordinate precision of the file (binary PLY/STL: as stored)
  std::size_t polygons_split = 0;           ///< polygons fan-split by ReadOptions::triangulate
  /// With ReadOptions::attributes, a PLY file's other scalar properties: `red green blue` as colours, integer
  /// types as integers, floating-point types as scalars. Face properties are dropped when polygons were split.
  MeshAttributes attributes;
};

/// Reads a mesh file. \throw InputError on any problem with the file.
MeshFile read_mesh(const std::filesystem::path& path, const ReadOptions& options = {});

/// Reads a mesh from bytes in memory; `name` is used in messages. \throw InputError.
MeshFile read_mesh_from_memory(std::string_view bytes, const std::string& name, const ReadOptions& options);

/// Options of write_mesh().
struct WriteOptions {
  std::optional<MeshFormat> format;         ///< default: from the extension
  bool binary = true;                       ///< PLY and STL: binary (default) or ASCII
  Precision precision = Precision::Float64; ///< binary PLY coordinates (STL is always float32)
};

/// Serialises a mesh to bytes. Colours go to every format that has them (OFF, OBJ vertex colours, PLY);
/// named scalars only to PLY. Text coordinates are written with the shortest digits that read back the
/// same double. \throw InvalidArgument if an attribute has the wrong length.
std::string encode_mesh(const TriangleMesh& mesh, MeshFormat format, const MeshAttributes& attributes = {},
                        const WriteOptions& options = {});

/// Writes a mesh atomically. \throw OutputError, InvalidArgument.
void write_mesh(const std::filesystem::path& path, const TriangleMesh& mesh,
                const MeshAttributes& attributes = {}, const WriteOptions& options = {});

/// Writes one integer label per line (the Princeton Segmentation Benchmark .seg format), atomically.
void write_labels(const std::filesystem::path& path, const std::vector<std::int32_t>& labels);

/// Reads a .seg file. \throw InputError naming the line of any entry that is not an integer or is outside 32 bits.
std::vector<std::int32_t> read_labels(const std::filesystem::path& path);
/// Reads a .seg file whose labels may be any 64-bit integers (the names of regions, as compare takes them).
/// \throw InputError naming the line of any entry that is not an integer.
std::vector<std::int64_t> read_label_values(const std::filesystem::path& path);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the scratch files and folders of the outputs being
/// written (so that an interrupted run leaves no partial output), then end the process as the signal would.
void remove_scratch_on_interrupt();

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename. \throw OutputError.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace rugosa
