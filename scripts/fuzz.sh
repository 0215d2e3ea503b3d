#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with Clang, ASan and UBSan (installing clang from Debian if missing),
# and runs each one from its seeds (fuzz/seeds/<target> and the bad files of tests/bad/) for a while.
# Usage: scripts/fuzz.sh [--seconds N] [--runs N] [--build-dir DIR] [TARGET ...]
#   --seconds N  fuzzing time per target (default 60)
#   --runs N     stop each target after N inputs instead (with a fixed seed: what scripts/test.sh runs)
# Targets: read_mesh, pipeline, wavelet_folder, remesh (default: all). An input that crashes is written to
# DIR/crashes/ and the script exits 1; the corpus each run grows is kept in DIR/corpus/<target> for the next run.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build-fuzz
seconds=60
runs=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --build-dir) build_dir=$2; shift 2 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=(read_mesh pipeline wavelet_folder remesh)

scripts/setup.sh --build-dir "$build_dir" --fuzz
mkdir -p "$build_dir/crashes"
status=0
for t in "${targets[@]}"; do
  corpus="$build_dir/corpus/$t"
  mkdir -p "$corpus"
  seeds=(fuzz/seeds/"$t")
  if [ "$t" = read_mesh ]; then
    # The suite's bad files, each behind a selector byte of 4: format from the content.
    mkdir -p "$build_dir/seeds-bad"
    for f in tests/bad/*.*; do { printf '\x04'; cat "$f"; } > "$build_dir/seeds-bad/$(basename "$f")"; done
    seeds+=("$build_dir/seeds-bad")
  fi
  timeout=20  # seconds an input may take before it counts as a hang
  [ "$t" = remesh ] && timeout=600  # its coverage hooks make the closest-point searches 50-100x slower
  limit=(-max_total_time="$seconds")
  what="$seconds s"
  if [ -n "$runs" ]; then
    limit=(-runs="$runs" -seed=1 -max_total_time=600)
    what="$runs inputs"
  fi
  echo "== fuzz_$t ($what)"
  if ! "$build_dir/fuzz/fuzz_$t" "$corpus" "${seeds[@]}" "${limit[@]}" -max_len=16384 -rss_limit_mb=2048 \
      -timeout="$timeout" -artifact_prefix="$build_dir/crashes/$t-" -print_final_stats=1 2> "$build_dir/fuzz_$t.log"; then
    grep -E "ERROR|runtime error|fuzz_$t:|SUMMARY|Test unit written" "$build_dir/fuzz_$t.log" >&2 || tail -20 "$build_dir/fuzz_$t.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$build_dir/fuzz_$t.log"
  fi
done
exit $status
