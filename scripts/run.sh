#!/usr/bin/env bash
# Sets up (dependencies + build) and runs the main job on the embedded default scene (a generated,
# non-convex tetrahedral mesh with a scalar field; no external files):
#   1. pvr renders four views of it on 2 MPI ranks (static row blocks; per-frame hypergraph
#      remapping is the next step) and writes out/default_scene.<frame>.png, one JSON line each;
#   2. hgpart partitions a generated one-phase remapping hypergraph (screen cells, cluster nets,
#      K zero-weight processor vertices fixed to their parts), the step pvr will run per frame.
# Extra arguments go to pvr, e.g. scripts/run.sh --integrator exact --size 400x400
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh" "$build"
mkdir -p "$root/out"
mpiexec -n 2 "$build/apps/pvr" --view "0,20;90,20;180,20;270,20" --out "$root/out/default_scene.png" --json "$@"
"$build/apps/hgpart" --demo
