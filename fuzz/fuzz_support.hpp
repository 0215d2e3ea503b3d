#pragma once
// What the fuzz targets share: a failed invariant aborts (so that libFuzzer keeps the input that broke it),
// and geometry from raw bytes.

#include <rugosa/mesh.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace rugosa::fuzz {

inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant broken: %s\n", what);
    std::abort();
  }
}

// Sets every coordinate of `mesh` from `bytes` read as raw doubles, cycling when they run out; non-finite
// ones become 0. False (mesh unchanged) when there is not one double.
inline bool positions_from_bytes(TriangleMesh& mesh, std::string_view bytes) {
  if (bytes.size() < 8) return false;
  const std::size_t values = bytes.size() / 8;
  for (std::size_t i = 0; i < 3 * mesh.positions.size(); ++i) {
    double v;
    std::memcpy(&v, bytes.data() + 8 * (i % values), 8);
    mesh.positions[i / 3][static_cast<int>(i % 3)] = std::isfinite(v) ? v : 0.0;
  }
  return true;
}

}  // namespace rugosa::fuzz
