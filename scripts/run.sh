#!/usr/bin/env bash
# Sets up (dependencies + build) and runs the main job on the embedded default scene.
# Until the parallel renderer lands, the main job is the remap step it will run every frame:
# partitioning a generated one-phase remapping hypergraph (screen cells + cluster nets + K
# zero-weight processor vertices fixed to their parts) with our partitioner.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh" "$build"
exec "$build/apps/hgpart" --demo "$@"
