#!/usr/bin/env bash
# README command 1: set up, build (Release) and run rugosa's main job on a built-in example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --no-tests > /dev/null
rugosa=build/cli/rugosa
out=out/demo
mkdir -p "$out"
$rugosa example sphere --levels 5 --seed 1 -o "$out/sphere.ply"
$rugosa info "$out/sphere.ply" | tee "$out/info.txt"
$rugosa info --json "$out/sphere.ply" > "$out/info.json"
echo
echo "results in $(pwd)/$out: sphere.ply (the example), sphere.truth.seg (its rough faces), info.txt, info.json"
