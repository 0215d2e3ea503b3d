#!/usr/bin/env bash
# Roughness against a known truth: each mesh is retriangulated unevenly with normal noise on one side
# (`rugosa roughen`, its amplitude in the input's mean edge lengths), then remeshed (`rugosa remesh`, the
# remeshing `segment --remesh` makes) and segmented with the defaults, and again with --paper. One Markdown row
# per mesh: the faces after roughen, the correlation of log local edge length with each measure on the noise-free remeshing's finest level
# (`rugosa roughness`: log_norm with the local and the paper's coefficient scale, normal_roughness), the rough area
# of the noise-free copy, and the share of the original's faces whose region's class (rough or smooth) is the
# truth's, at the finest analysis level, for two amplitudes.
# Usage: bench/roughness_truth.sh RUGOSA_BINARY [MESH ...]   (default: the built-in sphere, torus and patch at 3
#   levels, then elephant, bunny00, cow, fandisk, camel and homer of CGAL's demo data)
set -uo pipefail
rugosa=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
meshes=("$@")
if [ ${#meshes[@]} -eq 0 ]; then
  for shape in sphere torus patch; do
    "$rugosa" example "$shape" --levels 3 --roughness 0 -o "$tmp/$shape.off" > /dev/null
    meshes+=("$tmp/$shape.off")
  done
  data=$(cd "$(dirname "$0")/.." && scripts/fetch-cgal-data.sh)
  for name in elephant bunny00 cow fandisk camel homer; do meshes+=("$data/meshes/$name.off"); done
fi

# segment DIR MESH REMESHED [flags]: MESH segmented on its remeshing REMESHED, the finest level coloured onto it.
segment() {
  local out=$1 mesh=$2 remeshed=$3
  shift 3
  "$rugosa" segment "$mesh" --remeshed "$remeshed" -o "$out" --overwrite "$@" > /dev/null 2>&1 || return 1
  local finest
  finest=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['levels'][-1]['level'])" "$out/summary.json")
  "$rugosa" segment "$mesh" --remeshed "$remeshed" -o "$out" --overwrite --color-level "$finest" "$@" > /dev/null 2>&1
}
# accuracy DIR TRUTH: the share of faces whose region's class is the truth's.
accuracy() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
out, truth = sys.argv[1:]
s = json.load(open(out + "/summary.json"))
level = next(l for l in s["levels"] if l["level"] == s["parameters"]["color_level"])
rough = {r["label"]: int(r["roughness_class"] == "rough") for r in level["region_list"]}
labels = [int(x) for x in open(out + "/labels-on-original.seg").read().split()]
t = [int(x) for x in open(truth).read().split()]
print(f"{sum(rough[a] == b for a, b in zip(labels, t)) / len(t):.3f}")
PY
}

echo "| mesh | faces | log_norm corr. (local / paper) | normal_roughness corr. | smooth: rough area % | accuracy, noise 0.25 | accuracy, noise 0.5 | --paper, noise 0.5 |"
echo "|---|---|---|---|---|---|---|---|"
for m in "${meshes[@]}"; do
  name=$(basename "$m")
  row="| $name"
  for a in 0 0.25 0.5; do
    "$rugosa" roughen "$m" --amplitude $a -o "$tmp/r$a.off" > /dev/null 2>&1 || { row="$row | roughen failed"; continue; }
    if ! "$rugosa" remesh "$tmp/r$a.off" -o "$tmp/m$a.ply" > /dev/null 2>&1 || ! segment "$tmp/s$a" "$tmp/r$a.off" "$tmp/m$a.ply"; then
      row="$row | segment failed"
      continue
    fi
    if [ $a = 0 ]; then
      faces=$(head -2 "$tmp/r0.off" | tail -1 | cut -d' ' -f2)
      "$rugosa" roughness "$tmp/m0.ply" -o "$tmp/l" --overwrite --measures log_norm,normal_roughness > /dev/null 2>&1
      "$rugosa" roughness "$tmp/m0.ply" -o "$tmp/p" --overwrite --measures log_norm --coefficient-scale paper > /dev/null 2>&1
      row="$row | $faces | $(/usr/bin/python3 - "$tmp" <<'PY'
import json, sys
tmp = sys.argv[1]
l = json.load(open(tmp + "/l/summary.json"))["levels"][-1]["measures"]
p = json.load(open(tmp + "/p/summary.json"))["levels"][-1]["measures"]
s = json.load(open(tmp + "/s0/summary.json"))["levels"][-1]
print(f"{l['log_norm']['edge_length_correlation']:.2f} / {p['log_norm']['edge_length_correlation']:.2f} | "
      f"{l['normal_roughness']['edge_length_correlation']:.2f} | {100 * s['rough_area_fraction']:.1f}")
PY
)"
    else
      row="$row | $(accuracy "$tmp/s$a" "$tmp/r$a.truth.seg")"
    fi
  done
  segment "$tmp/paper" "$tmp/r0.5.off" "$tmp/m0.5.ply" --paper && row="$row | $(accuracy "$tmp/paper" "$tmp/r0.5.truth.seg")"
  echo "$row |"
done
