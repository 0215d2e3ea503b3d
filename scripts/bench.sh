#!/usr/bin/env bash
# Builds the benchmarks (Release, with the OpenMesh and CGAL peers from Debian) and runs them.
# Usage: scripts/bench.sh [BENCH_NAME ...]   (default: every bench_* program)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --build-dir build-bench --bench --no-tests > /dev/null
scripts/fetch-cgal-data.sh > /dev/null  # CGAL's demo meshes, for bench_remesh
names=("$@")
[ ${#names[@]} -eq 0 ] && names=($(cd build-bench/bench && ls bench_* | grep -v '\.'))
for b in "${names[@]}"; do
  echo "== $b"
  build-bench/bench/"$b"
done
