#!/usr/bin/env bash
# Builds the project with clang under AddressSanitizer + UndefinedBehaviorSanitizer (with the
# libFuzzer harnesses), runs the unit tests, the reader regressions and hgpart's CLI tests there,
# then every fuzz harness for a short smoke time over its seed corpus. Any sanitizer report or
# fuzz finding fails. Usage: scripts/sanitize.sh (PVR_FUZZ_SMOKE_SECONDS, default 6).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SANITIZE_BUILD_DIR:-$root/build-sanitize}
CMAKE_ARGS="-DCMAKE_CXX_COMPILER=clang++ -DPVR_SANITIZE=ON -DPVR_FUZZ=ON" "$root/scripts/setup.sh" "$build"
cd "$build"
# The MPI tests and those that start pvr (which starts MPI) run in the main build only: under
# ASan they take minutes, and MPICH leaves allocations that LeakSanitizer reports.
ctest --output-on-failure -j"$(nproc)" --timeout 900 -E "^(mpi_|pvr_cli|serve_|plot_error_report|bench_scripts|install|reader_regressions)"
# pvr's readers under the sanitizers, leaks not checked (MPICH's own allocations at exit).
ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure --timeout 900 -R "^reader_regressions$"
FUZZ_BUILD_DIR=$build bash "$root/scripts/fuzz.sh" "${PVR_FUZZ_SMOKE_SECONDS:-6}"
