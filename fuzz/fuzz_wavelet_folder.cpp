// Fuzz target for reading an analysis folder back (load_decomposition(), what `rugosa synthesize DIR` runs),
// with libFuzzer. At start, a valid folder is written for the built-in patch at two levels; each input
// replaces one of its files (the first byte picks which) with the rest of the input, then the folder is read
// and synthesised. InputError is an answer; anything else (a crash, a sanitizer report, another exception, a
// hang, an allocation past -rss_limit_mb) is a bug. A folder that reads gives a mesh with one position per
// vertex of the hierarchy's finest level and the stored faces, every index in range.

#include "fuzz_support.hpp"

#include <rugosa/errors.hpp>
#include <rugosa/examples.hpp>
#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/lifting.hpp>
#include <rugosa/wavelet_io.hpp>

#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace rugosa;

const std::array<const char*, 5> kFiles = {"lifting.json", "base.ply", "coefficients-0.ply",
                                           "coefficients-1.ply", "input-order.ply"};
fs::path folder;
std::array<std::string, kFiles.size()> valid;

using fuzz::check;

void put(const fs::path& p, std::string_view bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  check(static_cast<bool>(out), "cannot write the scratch folder");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const TriangleMesh mesh = make_example(ExampleShape::Patch, {.levels = 2}).mesh;
  const SubdivisionHierarchy h = recover_hierarchy(mesh);
  folder = fs::temp_directory_path() / ("rugosa-fuzz-wavelets-" + std::to_string(getpid()));
  fs::remove_all(folder);
  save_decomposition(folder, h, mesh, analyze(h, mesh, {.predict = Prediction::Butterfly}),
                     {.predict = Prediction::Butterfly});
  for (std::size_t i = 0; i < kFiles.size(); ++i) {
    std::ifstream in(folder / kFiles[i], std::ios::binary);
    valid[i].assign(std::istreambuf_iterator<char>(in), {});
    check(!valid[i].empty(), "the valid folder lacks a file");
  }
  std::atexit([] { fs::remove_all(folder); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t which = data[0] % kFiles.size();
  put(folder / kFiles[which], {reinterpret_cast<const char*>(data + 1), size - 1});
  try {
    const StoredDecomposition s = load_decomposition(folder);
    const TriangleMesh m = synthesize_mesh(s);
    check(m.positions.size() == s.hierarchy.levels.back().num_vertices, "not one position per vertex");
    check(m.triangles == s.input_triangles, "the faces changed");
    for (const Triangle& t : m.triangles)
      for (Index v : t) check(v < m.num_vertices(), "a vertex index is out of range");
  } catch (const InputError&) {
  }
  put(folder / kFiles[which], valid[which]);
  return 0;
}
