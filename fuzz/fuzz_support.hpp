#pragma once
// What the fuzz targets share: a failed invariant aborts, so that libFuzzer keeps the input that broke it.

#include <cstdio>
#include <cstdlib>

namespace rugosa::fuzz {

inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant broken: %s\n", what);
    std::abort();
  }
}

}  // namespace rugosa::fuzz
