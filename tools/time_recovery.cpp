// Times recover_hierarchy in one process: reads a mesh file, recovers its hierarchy 8 times and prints the
// best time (the first call pays for fresh pages). For comparing two builds of the library, alternated,
// beside bench_hierarchy. Not built by CMake; from the repository root:
//   g++ -O3 -std=c++20 -DNDEBUG -Iinclude -I/usr/include/eigen3 tools/time_recovery.cpp \
//       build-bench/src/librugosa.a -lfmt -lz -pthread -o /tmp/time_recovery
//   /usr/bin/time /tmp/time_recovery shuf8.off
// It tunes the allocator as the CLI and the benchmarks do (rugosa::tune_memory).

#include <rugosa/hierarchy.hpp>
#include <rugosa/io.hpp>
#include <rugosa/platform.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>

int main(int argc, char** argv) {
  rugosa::tune_memory(argv);
  if (argc != 2) {
    std::fprintf(stderr, "usage: time_recovery MESH\n");
    return 2;
  }
  const rugosa::TriangleMesh mesh = rugosa::read_mesh(argv[1]).mesh;
  double best = 1e300;
  for (int i = 0; i < 8; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const rugosa::SubdivisionHierarchy h = rugosa::recover_hierarchy(mesh);
    best = std::min(
        best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    if (i == 0) std::printf("%d levels, %zu base faces\n", h.depth(), h.levels[0].triangles.size());
  }
  std::printf("best of 8: %.1f ms\n", best);
}
