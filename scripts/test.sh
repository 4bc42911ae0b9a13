#!/usr/bin/env bash
# Sets up (dependencies + build) and runs the whole test suite with CTest, then the same unit tests
# under AddressSanitizer + UndefinedBehaviorSanitizer and a short run of every fuzz harness
# (scripts/sanitize.sh; PVR_SANITIZE_STAGE=0 skips it, e.g. while iterating on one test).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh" "$build"
cd "$build"
ctest --output-on-failure -j"$(nproc)" --timeout 600 "$@"
if [ "${PVR_SANITIZE_STAGE:-1}" != 0 ]; then bash "$root/scripts/sanitize.sh"; fi
