#!/usr/bin/env bash
# The remeshing over every mesh of CGAL's demo data (scripts/fetch-cgal-data.sh), with the defaults a user gets:
# one Markdown row per mesh (input and output faces, levels, edge-length p95/p5, tangential share, Hausdorff
# max and RMS, flipped faces, seconds, peak memory), or why it was refused. Polygons are triangulated.
# Usage: [REMESH_OPTIONS="--predict zorin"] bench/remesh_corpus.sh RUGOSA_BINARY [MESH ...]
#   (default: every demo mesh; REMESH_OPTIONS go to every `rugosa remesh`)
set -uo pipefail
rugosa=$1
shift
data=$(cd "$(dirname "$0")/.." && scripts/fetch-cgal-data.sh)
meshes=("$@")
[ ${#meshes[@]} -eq 0 ] && meshes=("$data"/meshes/*.off)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| mesh | input faces | output faces | levels | edge p95/p5 | tangential % | Hausdorff max % | RMS % | flipped | s | MiB | missed targets |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for m in "${meshes[@]}"; do
  name=$(basename "$m")
  /usr/bin/time -f "%e %M" -o "$tmp/time" timeout 300 "$rugosa" remesh "$m" -o "$tmp/out.ply" --json --triangulate ${REMESH_OPTIONS:-} \
    > "$tmp/out.json" 2> "$tmp/err"
  code=$?
  read -r seconds kib < <(tail -1 "$tmp/time")
  if [ $code -ne 0 ]; then
    why=$(grep -v '^rugosa: remeshing' "$tmp/err" | grep -v "misses a target" | tail -1 | sed "s|$m: ||; s|rugosa: error: ||; s/|/\\\\|/g")
    [ $code -eq 124 ] && why="over 300 s"
    echo "| $name | | | | | | | | | $seconds | $((kib / 1024)) | refused (exit $code): $why |"
    continue
  fi
  /usr/bin/python3 - "$name" "$tmp/out.json" "$seconds" "$kib" <<'PY'
import json, sys
name, path, seconds, kib = sys.argv[1:]
j = json.load(open(path))
h = j["hausdorff_percent_of_diagonal"]
missed = "; ".join(j["missed_targets"]) or "none"
print(f"| {name} | {j['input']['faces']} | {j['output']['faces']} | {j['levels']} | {j['edge_length_ratio']:.2f} | "
      f"{j['tangential_percent']:.2f} | {h['max']:.3f} | {h['rms']:.4f} | {j['flipped_faces']} | {seconds} | "
      f"{int(kib) // 1024} | {missed} |")
PY
done
