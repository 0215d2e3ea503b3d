#!/usr/bin/env bash
# Brings CGAL's public demo meshes (elephant, armadillo, bunny00, refined_elephant, geosphere, ...) from the
# Debian package libcgal-demo into a cache folder: DIR/meshes/*.off. Prints DIR.
# Usage: scripts/fetch-cgal-data.sh [DIR]   (default: $RUGOSA_CGAL_DATA or ~/.cache/rugosa/cgal-data)
set -euo pipefail
dir=${1:-${RUGOSA_CGAL_DATA:-$HOME/.cache/rugosa/cgal-data}}
if [ -f "$dir/meshes/armadillo.off" ] && [ -f "$dir/meshes/refined_elephant.off" ]; then
  echo "$dir"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
if ! apt-get download libcgal-demo >/dev/null 2>&1; then
  apt-get update -qq >/dev/null 2>&1 || true
  apt-get download libcgal-demo >/dev/null
fi
dpkg -x libcgal-demo_*.deb pkg
mkdir unpacked
tar xzf pkg/usr/share/doc/libcgal-dev/data.tar.gz -C unpacked
[ -f unpacked/data/meshes/armadillo.off ] || { echo "fetch-cgal-data: unexpected package layout" >&2; exit 1; }
mkdir -p "$(dirname "$dir")"
rm -rf "$dir.new"
mv unpacked/data "$dir.new"
rm -rf "$dir"
mv "$dir.new" "$dir"
echo "$dir"
