#include "test_helpers.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/io.hpp>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <bit>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

using namespace rugosa;

namespace {

MeshFile parse(const std::string& bytes, MeshFormat f, bool triangulate = false) {
  return read_mesh_from_memory(bytes, "mem", {.format = f, .triangulate = triangulate});
}

std::string error_of(const std::string& bytes, MeshFormat f, bool triangulate = false) {
  try {
    parse(bytes, f, triangulate);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// A mesh whose coordinates need all 17 significant digits.
TriangleMesh awkward_mesh() {
  TriangleMesh m = make_example(ExampleShape::Sphere, {.levels = 2, .seed = 7}).mesh;
  m.positions[0] = Vec3(0.1, 1.0 / 3.0, -2.0e-300);
  m.positions[1] = Vec3(1e22, 5e-324, 123456789.123456789);
  return m;
}

void expect_same(const TriangleMesh& a, const TriangleMesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  for (Index v = 0; v < a.num_vertices(); ++v) EXPECT_EQ(a.positions[v], b.positions[v]) << "vertex " << v;
  EXPECT_EQ(a.triangles, b.triangles);
}

}  // namespace

TEST(IoRoundTrip, TextFormatsAndDoublePlyAreBitExact) {
  const TriangleMesh m = awkward_mesh();
  for (MeshFormat f : {MeshFormat::Off, MeshFormat::Obj, MeshFormat::Ply}) {
    expect_same(m, parse(encode_mesh(m, f), f).mesh);
  }
  WriteOptions ascii;
  ascii.binary = false;
  expect_same(m, parse(encode_mesh(m, MeshFormat::Ply, {}, ascii), MeshFormat::Ply).mesh);
  EXPECT_EQ(parse(encode_mesh(m, MeshFormat::Ply), MeshFormat::Ply).precision, Precision::Float64);
}

TEST(IoRoundTrip, FloatPlyAndStlKeepFloatPrecision) {
  const TriangleMesh m = make_example(ExampleShape::Torus, {.levels = 1}).mesh;
  WriteOptions single;
  single.precision = Precision::Float32;
  const MeshFile ply = parse(encode_mesh(m, MeshFormat::Ply, {}, single), MeshFormat::Ply);
  EXPECT_EQ(ply.precision, Precision::Float32);
  const MeshFile stl = parse(encode_mesh(m, MeshFormat::Stl), MeshFormat::Stl);
  EXPECT_EQ(stl.precision, Precision::Float32);
  for (const MeshFile* f : {&ply, &stl}) {
    ASSERT_EQ(f->mesh.num_vertices(), m.num_vertices());  // STL corners welded back to shared vertices
    ASSERT_EQ(f->mesh.num_faces(), m.num_faces());
  }
  for (Index v = 0; v < m.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ply.mesh.positions[v][c], double(float(m.positions[v][c])));
  // STL renumbers vertices in order of first use; faces keep their order and corners.
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(stl.mesh.positions[stl.mesh.triangles[f][k]], ply.mesh.positions[m.triangles[f][k]]);
  WriteOptions ascii;
  ascii.binary = false;
  const MeshFile stl_text = parse(encode_mesh(m, MeshFormat::Stl, {}, ascii), MeshFormat::Stl);
  EXPECT_EQ(stl_text.mesh.num_vertices(), m.num_vertices());
  EXPECT_EQ(stl_text.mesh.num_faces(), m.num_faces());
}

TEST(IoRoundTrip, AttributesAreWrittenAndSkippedOnRead) {
  const TriangleMesh m = test::tetrahedron();
  MeshAttributes a;
  a.vertex_colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 9, 9}};
  a.face_colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
  a.vertex_scalars = {{"norm", {0.5, 1.5, 2.5, 3.5}}};
  a.face_integers = {{"label", {0, 1, 1, 2}}};
  a.face_scalars = {{"quality", {0.1, 0.2, 0.3, 0.4}}};
  for (MeshFormat f : {MeshFormat::Off, MeshFormat::Obj, MeshFormat::Ply}) expect_same(m, parse(encode_mesh(m, f, a), f).mesh);
  WriteOptions ascii;
  ascii.binary = false;
  const std::string text = encode_mesh(m, MeshFormat::Ply, a, ascii);
  EXPECT_NE(text.find("property float norm\n"), std::string::npos);
  EXPECT_NE(text.find("property int label\n"), std::string::npos);
  EXPECT_NE(text.find("\n3 0 1 2 1 2 3 0 0.1\n"), std::string::npos);
  a.face_colors.pop_back();
  EXPECT_THROW(encode_mesh(m, MeshFormat::Ply, a), InvalidArgument);
}

TEST(IoRoundTrip, PlyAttributesReadBackInBinaryAndAscii) {
  const TriangleMesh m = test::tetrahedron();
  MeshAttributes a;
  a.vertex_colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 9, 9}};
  a.face_colors = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
  a.vertex_scalars = {{"norm", {0.5, 1.5, 2.5, 3.5}}, {"angle", {0.25, 0, -1, 8}}};
  a.vertex_integers = {{"class", {1, 0, 1, -7}}};
  a.face_integers = {{"label", {0, 1, 1, 2}}};
  a.face_scalars = {{"quality", {0.5, 0.25, 0.125, 4}}};
  for (bool binary : {true, false}) {
    WriteOptions w;
    w.binary = binary;
    const MeshFile f = read_mesh_from_memory(encode_mesh(m, MeshFormat::Ply, a, w), "mem",
                                             {.format = MeshFormat::Ply, .attributes = true});
    expect_same(m, f.mesh);
    const MeshAttributes& b = f.attributes;
    EXPECT_EQ(b.vertex_colors, a.vertex_colors);
    EXPECT_EQ(b.face_colors, a.face_colors);
    ASSERT_EQ(b.vertex_scalars.size(), 2u);
    EXPECT_EQ(b.vertex_scalars[1].name, "angle");
    EXPECT_EQ(b.vertex_scalars[1].values, a.vertex_scalars[1].values);
    ASSERT_EQ(b.vertex_integers.size(), 1u);
    EXPECT_EQ(b.vertex_integers[0].values, a.vertex_integers[0].values);
    ASSERT_EQ(b.face_integers.size(), 1u);
    EXPECT_EQ(b.face_integers[0].name, "label");
    EXPECT_EQ(b.face_integers[0].values, a.face_integers[0].values);
    ASSERT_EQ(b.face_scalars.size(), 1u);
    EXPECT_EQ(b.face_scalars[0].values, a.face_scalars[0].values);
  }
  // Without the option nothing is kept.
  EXPECT_TRUE(parse(encode_mesh(m, MeshFormat::Ply, a), MeshFormat::Ply).attributes.vertex_scalars.empty());
}

TEST(OffReader, VariantsCommentsAndColours) {
  const std::string coff =
      "# a comment\nCOFF 4 2 0 # counts on the keyword line\n"
      "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 1 1 1 1\n"
      "# faces\n3 0 1 2 200 10 10\n3 0 2 3\n";
  const MeshFile f = parse(coff, MeshFormat::Off);
  EXPECT_EQ(f.mesh.num_vertices(), 4u);
  EXPECT_EQ(f.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(f.mesh.positions[2], Vec3(1, 1, 0));
  for (const char* kw : {"NOFF", "STOFF", "CNOFF", "STCNOFF", "OFF"}) {
    const std::string s = std::string(kw) + "\n3 1 0\n0 0 0 9 9 9\n1 0 0 9 9 9\n0 1 0 9 9 9\n3 0 1 2\n";
    EXPECT_EQ(parse(s, MeshFormat::Off).mesh.num_faces(), 1u) << kw;
  }
  EXPECT_EQ(parse("3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::Off).mesh.num_faces(), 1u);  // no keyword
}

// Twice the area of a triangle seen along +z, and whether it turns counter-clockwise.
double signed_area_z(const MeshFile& f, const Triangle& t) {
  const Vec3& a = f.mesh.positions[t[0]];
  return (f.mesh.positions[t[1]] - a).cross(f.mesh.positions[t[2]] - a).z();
}

TEST(OffReader, PolygonsAreRejectedOrTriangulated) {
  const std::string quad = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  EXPECT_EQ(error_of(quad, MeshFormat::Off),
            "mem: line 7: face has 4 vertices; rugosa needs triangles (--triangulate splits polygons into triangles)");
  const MeshFile f = parse(quad, MeshFormat::Off, true);
  EXPECT_EQ(f.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(f.polygons_split, 1u);
  // A non-planar scan quad: along its shorter diagonal (1-3).
  const MeshFile bent = parse("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 1\n0 1 0\n4 0 1 2 3\n", MeshFormat::Off, true);
  EXPECT_EQ(bent.mesh.triangles, (std::vector<Triangle>{{1, 2, 3}, {1, 3, 0}}));
  // A dart whose shorter diagonal (1-3) lies outside it: along the other.
  const MeshFile dart = parse("OFF\n4 1 0\n0 10 0\n-1 0 0\n0 0.5 0\n1 0 0\n4 0 1 2 3\n", MeshFormat::Off, true);
  EXPECT_EQ(dart.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}}));
  // A concave pentagon between two triangles, by ear clipping: 3 triangles in its place, all turning its way,
  // covering its area (16 - 6 = 10, twice that 20).
  const MeshFile five = parse("OFF\n7 3 0\n0 0 0\n4 0 0\n4 4 0\n2 1 0\n0 4 0\n2 -1 0\n9 9 9\n"
                              "3 0 5 1\n5 0 1 2 3 4\n3 6 6 6\n",
                              MeshFormat::Off, true);
  ASSERT_EQ(five.mesh.num_faces(), 5u);
  EXPECT_EQ(five.mesh.triangles.front(), (Triangle{0, 5, 1}));
  EXPECT_EQ(five.mesh.triangles.back(), (Triangle{6, 6, 6}));
  double twice_area = 0;
  for (int k = 1; k <= 3; ++k) {
    EXPECT_GT(signed_area_z(five, five.mesh.triangles[k]), 0) << k;
    twice_area += signed_area_z(five, five.mesh.triangles[k]);
  }
  EXPECT_DOUBLE_EQ(twice_area, 20.0);
  // A hexagon whose sides cross cannot be triangulated.
  EXPECT_EQ(error_of("OFF\n6 1 0\n0 0 0\n4 0 0\n4 2 0\n0 2 0\n0 4 0\n2 -2 0\n6 0 1 2 3 4 5\n", MeshFormat::Off, true),
            "mem: line 9: polygon with 6 vertices is not simple (its sides cross); cannot triangulate it");
  // A pentagram turns the same way at every corner, but is not simple either.
  EXPECT_EQ(error_of("OFF\n5 1 0\n0 1 0\n0.951 0.309 0\n0.588 -0.809 0\n-0.588 -0.809 0\n-0.951 0.309 0\n"
                     "5 0 2 4 1 3\n",
                     MeshFormat::Off, true),
            "mem: line 8: polygon with 5 vertices is not simple (its sides cross); cannot triangulate it");
}

TEST(OffReader, HugeHeaderFailsBeforeAllocating) {
  EXPECT_EQ(error_of("OFF\n4000000000 1 0\n0 0 0\n", MeshFormat::Off),
            "mem: line 2: header declares 4000000000 vertices but only 7 bytes follow");
  EXPECT_EQ(error_of("OFF\n5000000000 1 0\n0 0 0\n", MeshFormat::Off),
            "mem: line 2: 5000000000 vertices exceed the 32-bit limit of rugosa");
  EXPECT_EQ(error_of("OFF\n400000000 1 0\n0 0 0\n", MeshFormat::Off),
            "mem: line 2: header declares 400000000 vertices but only 7 bytes follow");
}

TEST(ObjReader, CornerFormsNegativeIndicesAndOtherStatements) {
  const std::string obj =
      "mtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nv 0 1 0\ng group\ns off\n"
      "usemtl m\nf 1/1/1 2/1/1 3/1/1\nf -4//1 -2//1 -1//1\nf 1/1 3/1 4/1\nl 1 2\n";
  const MeshFile f = parse(obj, MeshFormat::Obj);
  EXPECT_EQ(f.mesh.num_vertices(), 4u);
  EXPECT_EQ(f.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 2, 3}}));
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", MeshFormat::Obj),
            "mem: line 4: vertex index 4 is out of range (3 vertices in the file)");
  EXPECT_EQ(error_of("v 0 0 0\nf 0 1 2\n", MeshFormat::Obj),
            "mem: line 2: vertex index 0 is out of range (1 vertices so far)");
}

namespace {
template <typename T>
void put_be(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}
template <typename T>
void put_le(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}
}  // namespace

TEST(PlyReader, BigEndianShortCoordinatesUshortIndicesAndExtraElements) {
  std::string s =
      "ply\nformat binary_big_endian 1.0\ncomment made in a test\nelement vertex 3\nproperty short x\n"
      "property uchar flag\nproperty short y\nproperty short z\nelement face 1\nproperty uchar nx\n"
      "property list ushort ushort vertex_indices\nproperty list uchar float texcoord\nelement edge 1\n"
      "property int a\nproperty int b\nend_header\n";
  for (std::int16_t i = 0; i < 3; ++i) {
    put_be<std::int16_t>(s, std::int16_t(i == 1 ? 10 : 0));
    s += '\7';
    put_be<std::int16_t>(s, std::int16_t(i == 2 ? -20 : 0));
    put_be<std::int16_t>(s, std::int16_t(3));
  }
  s += '\0';
  put_be<std::uint16_t>(s, 3);
  for (std::uint16_t v : {0, 1, 2}) put_be<std::uint16_t>(s, v);
  s += '\2';
  put_be<float>(s, 0.5f);
  put_be<float>(s, 0.25f);
  put_be<std::int32_t>(s, 0);
  put_be<std::int32_t>(s, 1);
  const MeshFile f = parse(s, MeshFormat::Ply);
  EXPECT_EQ(f.precision, Precision::Float64);
  EXPECT_EQ(f.mesh.positions, (std::vector<Vec3>{{0, 0, 3}, {10, 0, 3}, {0, -20, 3}}));
  EXPECT_EQ(f.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
}

TEST(PlyReader, LittleEndianDoublesAndIntCounts) {
  std::string s =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\nproperty double x\r\nproperty double y\r\n"
      "property double z\r\nelement face 1\r\nproperty list int uint vertex_index\r\nend_header\r\n";
  for (double v : {0.1, 0.2, 0.3, 1.0, 0.0, 0.0, 0.0, 1.0, 1e-300}) put_le(s, v);
  put_le<std::int32_t>(s, 3);
  for (std::uint32_t v : {2u, 1u, 0u}) put_le(s, v);
  const MeshFile f = parse(s, MeshFormat::Ply);
  EXPECT_EQ(f.mesh.positions[0], Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(f.mesh.positions[2].z(), 1e-300);
  EXPECT_EQ(f.mesh.triangles, (std::vector<Triangle>{{2, 1, 0}}));
}

// A binary vertex element with a list property has records of varying size; its positions were dropped (found
// by fuzz/fuzz_read_mesh.cpp): the file read as zero vertices.
TEST(PlyReader, BinaryVertexElementWithAListProperty) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty list uchar float "
      "uv\n"
      "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[3][3] = {{0, 0, 0}, {1, 0, 0.5f}, {0, 2, 0}};
  for (int i = 0; i < 3; ++i) {
    put_le(s, xyz[i][0]);
    s += static_cast<char>(i);  // lists of 0, 1 and 2 entries
    for (int k = 0; k < i; ++k) put_le(s, 9.0f);
    put_le(s, xyz[i][1]);
    put_le(s, xyz[i][2]);
    s += std::string{static_cast<char>(10 * i), 0, 7};
  }
  s += '\3';
  for (std::int32_t v : {0, 1, 2}) put_le(s, v);
  const MeshFile f = read_mesh_from_memory(s, "mem", {.format = MeshFormat::Ply, .attributes = true});
  EXPECT_EQ(f.mesh.positions, (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0.5}, {0, 2, 0}}));
  EXPECT_EQ(f.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
  EXPECT_EQ(f.attributes.vertex_colors, (std::vector<Rgb>{{0, 0, 7}, {10, 0, 7}, {20, 0, 7}}));
  std::string bad = s;
  bad.replace(bad.find("end_header\n") + 11 + 4 + 1, 4, "\0\0\xc0\x7f", 4);  // vertex 0's y: NaN
  EXPECT_EQ(error_of(bad, MeshFormat::Ply), "mem: byte " + std::to_string(bad.find("end_header\n") + 11) +
                                                ": vertex 0 has a non-finite coordinate");
}

// Where a PLY file gives a number that must become an integer, NaN and fractions are errors or clamped, never
// converted as they are (undefined; found by fuzz/fuzz_read_mesh.cpp under UBSan).
TEST(PlyReader, NotANumberWhereAnIntegerGoes) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
      "property double label\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0 nan 300 -4 nan\n1 0 0 1 2 3 7\n0 1 0 1 2 3 -inf\n";
  EXPECT_EQ(error_of(head + vertices + "3 0 nan 2\n", MeshFormat::Ply),
            "mem: line 17: face 0 has vertex index nan, out of range");
  EXPECT_EQ(error_of(head + vertices + "3 0 1.5 2\n", MeshFormat::Ply),
            "mem: line 17: face 0 has vertex index 1.5, not an integer");
  const MeshFile f = read_mesh_from_memory(head + vertices + "3 0 1 2\n", "mem",
                                           {.format = MeshFormat::Ply, .attributes = true});
  EXPECT_EQ(f.attributes.vertex_colors, (std::vector<Rgb>{{0, 255, 0}, {1, 2, 3}, {1, 2, 3}}));
  ASSERT_EQ(f.attributes.vertex_scalars.size(), 1u);  // a double property stays a scalar, NaN and all
  EXPECT_TRUE(std::isnan(f.attributes.vertex_scalars[0].values[0]));
}

// Faces stored as triangle strips (igea.ply and other scans) are read, in ASCII and binary; elements that may hold
// faces in another form are refused, never dropped.
TEST(PlyReader, TriangleStripsAreReadAndOtherFaceElementsRefused) {
  const std::string vertices_head = "element vertex 6\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string grid = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 2 0\n1 2 0\n";
  // Strip 0 1 2 3 4 5 (four triangles, every second reversed), then -1 and a strip joined by a repeated index.
  const std::string ascii = "ply\nformat ascii 1.0\n" + vertices_head +
                            "element tristrips 1\nproperty list int int vertex_indices\nend_header\n" + grid +
                            "11 0 1 2 3 4 5 -1 4 4 5 3\n";
  const MeshFile f = parse(ascii, MeshFormat::Ply);
  EXPECT_EQ(f.mesh.triangles,
            (std::vector<Triangle>{{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {4, 3, 5}, {5, 4, 3}}));
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + vertices_head +
                       "element tristrips 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (float v : {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0, 1, 2, 0}) put_le(binary, v);
  binary += '\4';
  for (std::int32_t v : {0, 1, 2, 3}) put_le(binary, v);
  binary += '\4';
  for (std::int32_t v : {2, 3, 4, 5}) put_le(binary, v);
  EXPECT_EQ(parse(binary, MeshFormat::Ply).mesh.triangles,
            (std::vector<Triangle>{{0, 1, 2}, {2, 1, 3}, {2, 3, 4}, {4, 3, 5}}));
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\n" + vertices_head +
                         "element tristrips 1\nproperty list int int vertex_indices\nend_header\n" + grid +
                         "4 0 1 2 9\n",
                     MeshFormat::Ply),
            "mem: line 16: face uses vertex 9 but there are 6 vertices");
  // The face element's only integer list is its index list, whatever its name.
  EXPECT_EQ(parse("ply\nformat ascii 1.0\n" + vertices_head +
                      "element face 1\nproperty list uchar int corners\nend_header\n" + grid + "3 0 1 2\n",
                  MeshFormat::Ply)
                .mesh.num_faces(),
            1u);
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\n" + vertices_head +
                         "element polygon 1\nproperty list uchar int vertex_indices\nend_header\n" + grid + "3 0 1 2\n",
                     MeshFormat::Ply),
            "mem: line 7: element 'polygon' holds integer lists ('vertex_indices') but rugosa reads faces only from "
            "'face' and 'tristrips' elements: rename it 'face' if it lists each face's vertices");
}

TEST(PlyReader, AsciiAndErrors) {
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const MeshFile f = parse(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::Ply);
  EXPECT_EQ(f.precision, Precision::Float32);
  EXPECT_EQ(f.mesh.num_faces(), 1u);
  EXPECT_EQ(error_of(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MeshFormat::Ply),
            "mem: line 13: face uses vertex 3 but there are 3 vertices");
  EXPECT_EQ(error_of(head + "0 0 0\n1 0 0\n", MeshFormat::Ply),
            "mem: line 3: header declares 3 vertex records but only 12 bytes follow");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float w\nend_header\n1\n", MeshFormat::Ply),
            "mem: line 3: vertex element without x, y, z");
  EXPECT_EQ(error_of("ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                     "property float z\nend_header\n0123456789ab",
                     MeshFormat::Ply),
            "mem: line 3: header declares 2 vertex records but only 12 bytes follow");
}

TEST(StlReader, WeldsCornersOfACube) {
  // An ASCII STL of a cube: 12 triangles, 36 corners, 8 distinct points.
  const Vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int tri[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  TriangleMesh cube;
  cube.positions.assign(c, c + 8);
  for (const auto& t : tri) cube.triangles.push_back({Index(t[0]), Index(t[1]), Index(t[2])});
  cube.positions[0] = Vec3(-0.0, 0, 0);  // -0 welds with +0
  WriteOptions ascii;
  ascii.binary = false;
  for (const std::string& bytes : {encode_mesh(cube, MeshFormat::Stl, {}, ascii), encode_mesh(cube, MeshFormat::Stl)}) {
    const MeshFile f = parse(bytes, MeshFormat::Stl);
    EXPECT_EQ(f.mesh.num_vertices(), 8u);
    EXPECT_EQ(f.mesh.num_faces(), 12u);
  }
  std::string cut = encode_mesh(cube, MeshFormat::Stl);
  cut.resize(cut.size() - 10);
  EXPECT_EQ(error_of(cut, MeshFormat::Stl),
            "mem: byte 80: binary STL declares 12 triangles (684 bytes) but the file has 674 bytes");
}

TEST(Labels, WriteAndReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / "rugosa_labels_test";
  std::filesystem::create_directories(dir);
  const std::vector<std::int32_t> labels = {0, 3, -1, 2147483647, -2147483647 - 1, 10, 9};
  write_labels(dir / "a.seg", labels);
  EXPECT_EQ(read_labels(dir / "a.seg"), labels);
  // Past the writer's 1 MiB buffer, with one- and many-digit labels across its refills.
  std::vector<std::int32_t> many(700000);
  for (std::size_t i = 0; i < many.size(); ++i) many[i] = i % 7 == 0 ? static_cast<std::int32_t>(i) * -3 : static_cast<std::int32_t>(i % 10);
  write_labels(dir / "b.seg", many);
  EXPECT_EQ(read_labels(dir / "b.seg"), many);
  EXPECT_EQ(std::filesystem::file_size(dir / "b.seg"), [&] {
    std::size_t bytes = 0;
    for (std::int32_t l : many) bytes += std::to_string(l).size() + 1;
    return bytes;
  }());
  std::filesystem::remove_all(dir);
}

TEST(Labels, FilesGetTheUmasksModeAndTwoThreadsCanWriteAtOnce) {
  const auto dir = std::filesystem::temp_directory_path() / "rugosa_labels_mode_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const mode_t old = ::umask(027);
  write_labels(dir / "m.seg", {1, 2});
  ::umask(old);
  EXPECT_EQ(std::filesystem::status(dir / "m.seg").permissions(),
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write | std::filesystem::perms::group_read);
  // Two threads writing files into one folder (as `rugosa segment` does): every file whole, no temporary left.
  auto write_some = [&](int t) {
    for (int i = 0; i < 40; ++i) write_labels(dir / fmt::format("t{}-{}.seg", t, i), {t, i});
  };
  std::thread other(write_some, 1);
  write_some(0);
  other.join();
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  }
  EXPECT_EQ(files, 81u);
  for (int t = 0; t < 2; ++t)
    for (int i = 0; i < 40; ++i) EXPECT_EQ(read_labels(dir / fmt::format("t{}-{}.seg", t, i)), (std::vector<std::int32_t>{t, i}));
  std::filesystem::remove_all(dir);
}

TEST(OffReader, LargeFilesParsedInTwoHalvesMatchAndReportTheRightLine) {
  // 81,920 faces and 40,962 vertices: above the threshold for the two-thread parse of faces.
  const TriangleMesh m = make_example(ExampleShape::Sphere, {.levels = 6}).mesh;
  ASSERT_GE(m.num_faces(), 1u << 16);
  std::string off = encode_mesh(m, MeshFormat::Off);
  expect_same(m, parse(off, MeshFormat::Off).mesh);
  // Break the last face: line = 2 header lines + #V vertex lines + #F face lines.
  const std::size_t last_line_start = off.rfind('\n', off.size() - 2) + 1;
  off.replace(last_line_start, off.size() - last_line_start, "3 0 1 99999999\n");
  EXPECT_EQ(error_of(off, MeshFormat::Off),
            "mem: line " + std::to_string(2 + m.num_vertices() + m.num_faces()) + ": face " +
                std::to_string(m.num_faces() - 1) + " uses vertex 99999999 but there are " +
                std::to_string(m.num_vertices()) + " vertices");
}

#include <rugosa/render.hpp>

TEST(Render, PngOfATetrahedron) {
  const TriangleMesh m = test::tetrahedron();
  const std::vector<Rgb> colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}};
  const Image im = render(m, colors, {}, {.width = 64, .height = 48});
  ASSERT_EQ(im.rgb.size(), 64u * 48u * 3u);
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < im.rgb.size(); i += 3) drawn += !(im.rgb[i] == 255 && im.rgb[i + 1] == 255 && im.rgb[i + 2] == 255);
  EXPECT_GT(drawn, 64u * 48u / 8);   // the mesh covers part of the picture
  EXPECT_LT(drawn, 64u * 48u);       // and not all of it
  EXPECT_EQ(im.rgb[0], 255);         // corner: background
  const auto path = std::filesystem::temp_directory_path() / "rugosa_render_test.png";
  write_png(path, im);
  std::ifstream in(path, std::ios::binary);
  std::string head(24, '\0');
  in.read(head.data(), 24);
  EXPECT_EQ(head.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(head.substr(12, 4), "IHDR");
  EXPECT_EQ(static_cast<unsigned char>(head[19]), 64u);  // width, big endian
  EXPECT_EQ(static_cast<unsigned char>(head[23]), 48u);
  std::filesystem::remove(path);
  EXPECT_THROW(render(m, std::vector<Rgb>(3), {}), InvalidArgument);
}

// Files broken at random: flipped bytes, cut ends, pasted pieces, numbers that overflow, huge counts. Every
// one reads or fails with an InputError whose message names the file; none crashes, hangs or throws anything
// else (the suite also runs under AddressSanitizer). The mutations are drawn from a fixed seed: the same
// files on every run.
TEST(Readers, BrokenFilesReadOrFailWithTheirName) {
  const TriangleMesh m = make_example(ExampleShape::Sphere, {.levels = 1}).mesh;
  const std::pair<std::string, std::string> seeds[] = {
      {encode_mesh(m, MeshFormat::Off), "x.off"},
      {encode_mesh(m, MeshFormat::Obj), "x.obj"},
      {encode_mesh(m, MeshFormat::Ply), "x.ply"},
      {encode_mesh(m, MeshFormat::Ply, {}, {.binary = false}), "x.ply"},
      {encode_mesh(m, MeshFormat::Ply, {}, {.precision = Precision::Float32}), "x.ply"},
      {encode_mesh(m, MeshFormat::Stl), "x.stl"},
      {encode_mesh(m, MeshFormat::Stl, {}, {.binary = false}), "x.stl"}};
  const std::string tokens[] = {"4294967295",
                                "-1",
                                "1e308",
                                "1e999",
                                "nan",
                                "inf",
                                "99999999999999999999",
                                "0",
                                "2147483648",
                                "\n",
                                " ",
                                "#",
                                "element vertex 1000000000\n",
                                "property list uchar int vertex_indices\n",
                                "end_header\n",
                                "f 1 2 3\n",
                                "v 1 2 3\n",
                                "3 0 0 0\n",
                                "solid",
                                "facet normal 0 0 0\n",
                                "vertex 0 0 0\n",
                                "format binary_big_endian 1.0\n",
                                "property double x\n",
                                std::string(1, '\0')};
  std::mt19937_64 rng(20261221);
  std::size_t read = 0, refused = 0;
  for (int it = 0; it < 20000; ++it) {
    const auto& [seed, name] = seeds[rng() % std::size(seeds)];
    std::string b = seed;
    for (int k = 0, edits = 1 + static_cast<int>(rng() % 4); k < edits; ++k) {
      const std::size_t pos = b.empty() ? 0 : rng() % b.size();
      switch (rng() % 6) {
        case 0:
          if (!b.empty()) b[pos] = static_cast<char>(rng());
          break;
        case 1:
          if (!b.empty()) b[pos] = static_cast<char>(b[pos] ^ (1 << (rng() % 8)));
          break;
        case 2:
          b.erase(pos, rng() % 16);
          break;
        case 3:
          b.insert(pos, tokens[rng() % std::size(tokens)]);
          break;
        case 4:
          b.resize(pos);
          break;
        default:
          b.insert(pos, b.substr(b.empty() ? 0 : rng() % b.size(), rng() % 64));
          break;
      }
    }
    const ReadOptions options{.triangulate = rng() % 2 == 0, .attributes = rng() % 2 == 0};
    try {
      const MeshFile f = read_mesh_from_memory(b, name, options);
      for (const Triangle& t : f.mesh.triangles)
        for (Index v : t) ASSERT_LT(v, f.mesh.num_vertices()) << "mutation " << it;
      ++read;
    } catch (const InputError& e) {
      ASSERT_EQ(std::string(e.what()).rfind(name + ":", 0), 0u) << e.what();
      ASSERT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      ++refused;
    }
  }
  // Most mutations break the file; some leave it readable (a changed digit, say).
  EXPECT_GT(read, 100u);
  EXPECT_GT(refused, 10000u);
}
