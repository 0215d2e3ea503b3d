#!/usr/bin/env bash
# Installs what rugosa needs from Debian 12 (only what is missing) and from the npm registry (three.js and esbuild
# for the report viewer; playwright-core for its browser test), then builds it.
# Usage: scripts/setup.sh [--build-dir DIR] [--sanitize] [--bench] [--no-tests] [--fuzz]
#   --fuzz: the libFuzzer targets of fuzz/ alone, built with Clang, ASan and UBSan (scripts/fuzz.sh runs them)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
sanitize=OFF
bench=OFF
tests=ON
fuzz=OFF
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    --bench) bench=ON; shift ;;
    --no-tests) tests=OFF; shift ;;
    --fuzz) fuzz=ON; tests=OFF; shift ;;
    *) echo "setup.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

packages=(g++ cmake make libeigen3-dev libfmt-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libcgal-dev)
[ "$tests" = ON ] && packages+=(libgtest-dev libcgal-dev libopenmesh-dev chromium)
[ "$bench" = ON ] && packages+=(libbenchmark-dev libopenmesh-dev libcgal-dev)
[ "$fuzz" = ON ] && packages+=(clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
command -v node > /dev/null || missing+=(nodejs)
command -v npm > /dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The report's JavaScript dependencies, pinned by report/package-lock.json.
if [ ! -f report/node_modules/.package-lock.json ] || [ report/package-lock.json -nt report/node_modules/.package-lock.json ]; then
  echo "setup: installing the report viewer's npm packages (report/package-lock.json)"
  (cd report && npm ci --no-audit --no-fund --loglevel=error > /dev/null)
fi

build_type=Release
[ "$sanitize" = ON ] && build_type=RelWithDebInfo
compiler=()
[ "$fuzz" = ON ] && build_type=RelWithDebInfo && compiler=(-DCMAKE_CXX_COMPILER=clang++)
cmake -S . -B "$build_dir" "${compiler[@]}" -DCMAKE_BUILD_TYPE=$build_type -DRUGOSA_SANITIZE=$sanitize \
  -DRUGOSA_BUILD_TESTS=$tests -DRUGOSA_BUILD_BENCHMARKS=$bench -DRUGOSA_BUILD_FUZZERS=$fuzz \
  > "$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log" >&2; exit 1; }
if [ "$fuzz" = ON ]; then
  cmake --build "$build_dir" -j"$(nproc)" --target fuzz_read_mesh fuzz_pipeline fuzz_wavelet_folder fuzz_remesh
else
  cmake --build "$build_dir" -j"$(nproc)"
fi
