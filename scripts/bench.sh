#!/usr/bin/env bash
# Builds the benchmarks (Release, with the OpenMesh and CGAL peers from Debian) and runs them.
# Usage: scripts/bench.sh [BENCH_NAME ...]   (default: every bench_* program)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --build-dir build-bench --bench --no-tests > /dev/null
data=$(scripts/fetch-cgal-data.sh)  # CGAL's demo meshes, for bench_remesh
# The scan-like mesh of 1.16M faces for bench_remesh (CGAL's isotropic remeshing of armadillo.off), made once.
export RUGOSA_SCAN_MESH=${RUGOSA_SCAN_MESH:-$HOME/.cache/rugosa/armadillo-scan-like.off}
[ -s "$RUGOSA_SCAN_MESH" ] || build-bench/bench/make_scan_like "$data/meshes/armadillo.off" "$RUGOSA_SCAN_MESH" > /dev/null
names=("$@")
[ ${#names[@]} -eq 0 ] && names=($(cd build-bench/bench && ls bench_* | grep -v '\.'))
for b in "${names[@]}"; do
  echo "== $b"
  build-bench/bench/"$b"
done
