#!/usr/bin/env bash
# Runs every libFuzzer harness of fuzz/ (or the ones named) for SECONDS each (default 60) over a
# corpus that persists in the build directory between runs (grown from fuzz/make_seeds.py's seeds),
# and prints executions, coverage and findings per harness. Exits non-zero on any finding; the
# input that triggered it is kept as BUILD/fuzz-findings/HARNESS-*. Each run is appended to
# BUILD/fuzz-log.tsv, so the total time fuzzed per harness can be told.
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]   (FUZZ_BUILD_DIR, default build-sanitize)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-sanitize}
seconds=${1:-60}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(fuzz_hgr fuzz_part_files fuzz_vtk_legacy fuzz_vtu fuzz_plot3d fuzz_transfer_function fuzz_paraview_colormap fuzz_camera fuzz_viewer_message fuzz_cli)

if [ ! -x "$build/fuzz/${harnesses[0]}" ]; then
  CC=clang CXX=clang++ CMAKE_ARGS="-DCMAKE_CXX_COMPILER=clang++ -DPVR_SANITIZE=ON -DPVR_FUZZ=ON ${CMAKE_ARGS:-}" \
    "$root/scripts/setup.sh" "$build"
fi
seeds=$build/fuzz-seeds
rm -rf "$seeds"
python3 "$root/fuzz/make_seeds.py" "$seeds"
mkdir -p "$build/fuzz-findings"
failed=0
printf '%-24s %8s %12s %8s %8s  %s\n' harness seconds executions cov ft findings
for h in "${harnesses[@]}"; do
  corpus=$build/fuzz-corpus/$h
  mkdir -p "$corpus"
  log=$build/fuzz-findings/$h.log
  set +e
  "$build/fuzz/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1 \
    -dict="$root/fuzz/dict/$h.dict" -artifact_prefix="$build/fuzz-findings/$h-" "$corpus" "$seeds/$h" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*' || echo 0)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 | grep -o '[0-9]*' || echo 0)
  findings=none
  if [ "$rc" -ne 0 ]; then
    findings="FOUND (exit $rc): $(grep -m 1 -E 'ERROR|SUMMARY|runtime error|deadly signal|timeout|out-of-memory' "$log" || tail -n 1 "$log")"
    failed=1
  fi
  printf '%-24s %8s %12s %8s %8s  %s\n' "$h" "$seconds" "${execs:-0}" "${cov:-0}" "${ft:-0}" "$findings"
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$h" "$seconds" "${execs:-0}" "${cov:-0}" "$rc" >>"$build/fuzz-log.tsv"
done
# Everything fuzzed so far with this build directory, per harness.
awk -F'\t' '{t[$2] += $3; e[$2] += $4} END {for (h in t) printf "total so far: %-24s %7d s %12d executions\n", h, t[h], e[h]}' \
  "$build/fuzz-log.tsv" | sort
if [ "$failed" -ne 0 ]; then
  echo "fuzz: findings above; inputs in $build/fuzz-findings, logs beside them" >&2
  exit 1
fi
