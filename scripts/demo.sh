#!/usr/bin/env bash
# README command 1: set up, build (Release) and run rugosa's main job (the segmentation pipeline) on a built-in
# example, with the intermediate results next to it (--overwrite: a folder of an older rugosa is replaced too).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --build-dir build-demo --no-tests > /dev/null
rugosa=build-demo/cli/rugosa
out=out/demo
mkdir -p "$out"
$rugosa example sphere --levels 5 --seed 1 -o "$out/sphere.ply"
$rugosa info "$out/sphere.ply" | tee "$out/info.txt"
$rugosa info --json "$out/sphere.ply" > "$out/info.json"
$rugosa analyze "$out/sphere.ply" -o "$out/wavelets" --overwrite
$rugosa roughness "$out/sphere.ply" -o "$out/roughness" --overwrite
$rugosa segment "$out/sphere.ply" -o "$out/segmentation" --report --snapshots --overwrite
echo
echo "results in $(pwd)/$out:"
echo "  sphere.ply, sphere.truth.seg   the example and its rough faces (1) / smooth faces (0)"
echo "  info.txt, info.json            counts, topology and subdivision levels"
echo "  wavelets/                      the lifting-scheme analysis (summary.json: coefficient norms per level)"
echo "  roughness/level<j>/            roughness.ply (open in MeshLab: per-vertex scalars and colours),"
echo "                                 distributions.svg (histograms of every measure)"
echo "  segmentation/report.html       the main result to look at: open it in a browser (works offline)"
echo "  segmentation/                  level<j>/mesh.ply (regions coloured, 'label' per face, measures and"
echo "                                 'class' per vertex), labels.seg, labels-on-input.seg, snapshot*.png;"
echo "                                 input-segmented.ply; summary.json"
