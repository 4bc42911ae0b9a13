#!/usr/bin/env bash
# Installs the peer partitioners bench/hypergraph_suite.py compares hgpart with, then builds their
# drivers into the project's build. A bench-only dependency: scripts/setup.sh and pvr do not need
# any of it. Safe to run again. Usage: bench/setup_peers.sh [BUILD_DIR] (default: build).
#
# Zoltan PHG: Debian's libtrilinos-zoltan-dev, built on Open MPI (the project uses MPICH). Its
# driver needs Open MPI's mpi.h, which only libopenmpi-dev ships; installing that package would
# make Open MPI the machine's default mpicc/mpiexec (Debian's alternatives rank it above MPICH), so
# its .deb is downloaded and unpacked into BUILD_DIR/peers instead.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
mkdir -p "$build"
build=$(cd "$build" && pwd)

sudo_cmd=""
[ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
if ! dpkg-query -W -f='${Status}' libtrilinos-zoltan-dev 2>/dev/null | grep -q 'install ok installed'; then
  echo "setup_peers: installing libtrilinos-zoltan-dev" >&2
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq libtrilinos-zoltan-dev >/dev/null
fi

peers=$build/peers
header=$peers/usr/lib/x86_64-linux-gnu/openmpi/include/mpi.h
if [ ! -f /usr/lib/x86_64-linux-gnu/openmpi/include/mpi.h ] && [ ! -f "$header" ]; then
  echo "setup_peers: unpacking Open MPI's headers (libopenmpi-dev) into $peers" >&2
  download=$(mktemp -d)
  trap 'rm -rf "$download"' EXIT
  chmod 777 "$download"  # apt-get download runs as _apt where it can
  # The same Open MPI version as the runtime library Zoltan pulled in.
  version=$(dpkg-query -W -f='${Version}' libopenmpi3)
  (cd "$download" && apt-get download -q "libopenmpi-dev=$version" >/dev/null 2>&1 ||
     { $sudo_cmd apt-get update -qq && apt-get download -q "libopenmpi-dev=$version" >/dev/null; })
  mkdir -p "$peers"
  dpkg-deb -x "$download"/libopenmpi-dev_*.deb "$peers"
fi

exec 9>"/tmp/pvr-build.lock"
flock 9
cmake -S "$root" -B "$build" -DPVR_BENCH_PEERS=ON -DPVR_PEERS_DIR="$peers" >/dev/null
cmake --build "$build" -j"$(nproc)" --target zoltan_phg
echo "setup_peers: built $build/bench/zoltan_phg" >&2
