#!/usr/bin/env bash
# Sets up (dependencies + build) and runs the main job on the embedded default scene (a generated,
# non-convex tetrahedral mesh with a scalar field; no external files):
#   1. mpiexec -n 2 pvr: a 12-frame rotation (30 degrees a frame) with the per-frame remap
#      (work load, one-phase hypergraph partitioning, cluster migration, rendering of each rank's
#      screen region): out/default_scene_NN.png, the region maps out/regions_NN.png (a colour per
#      rank) and the per-frame table on stdout;
#   2. hgpart partitions a generated one-phase remapping hypergraph, the step pvr runs per frame.
# Extra arguments go to pvr, e.g. scripts/run.sh --integrator exact --size 400x400 --json
#
# scripts/run.sh --serve [PORT] [pvr flags]: instead, the interactive viewer on the same scene,
# mpiexec -n 2 pvr --serve PORT (default 8080) at 400x400; open http://127.0.0.1:PORT/ and end it
# with Ctrl-C.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$root/scripts/setup.sh" "$build"
mkdir -p "$root/out"
# MPICH's launcher by name where it is installed (another MPI may own the mpiexec alternative).
mpiexec=mpiexec
command -v mpiexec.mpich >/dev/null && mpiexec=mpiexec.mpich
if [ "${1:-}" = "--serve" ]; then
  shift
  port=8080
  if [[ "${1:-}" =~ ^[0-9]+$ ]]; then port=$1; shift; fi
  exec "$mpiexec" -n 2 "$build/apps/pvr" --serve "$port" --size 400x400 "$@"
fi
"$mpiexec" -n 2 "$build/apps/pvr" --view 0,20 --frames 12 --rotate 30 --out "$root/out/default_scene_%02d.png" \
  --regions "$root/out/regions_%02d.png" "$@"
"$build/apps/hgpart" --demo
