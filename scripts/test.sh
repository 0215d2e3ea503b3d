#!/usr/bin/env bash
# README command 2: set up and run the whole test suite, in Release and under AddressSanitizer and
# UndefinedBehaviorSanitizer, then the fuzzers of fuzz/ for a fixed number of inputs (scripts/fuzz.sh). CGAL's
# demo meshes are fetched from Debian's libcgal-demo by the suite itself.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
echo "== Release build and tests"
scripts/setup.sh --build-dir build
(cd build && ctest --output-on-failure -j"$jobs")
echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
scripts/setup.sh --build-dir build-asan --sanitize
(cd build-asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j"$jobs")
echo "== Fuzzers (Clang, ASan + UBSan): a fixed number of inputs each, from fuzz/seeds"
scripts/fuzz.sh --build-dir build-fuzz --runs 50000 read_mesh pipeline wavelet_folder
scripts/fuzz.sh --build-dir build-fuzz --runs 200 remesh  # a remeshing takes 0.05 s to minutes under the fuzzer
