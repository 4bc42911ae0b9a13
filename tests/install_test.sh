#!/usr/bin/env bash
# Installs the partitioner from BUILD_DIR into a temporary prefix, then configures, builds and
# runs tests/install_consumer against it with find_package(hgpartitioner).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/install_consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
# The public headers are installed, each compiles on its own against the prefix alone, and the
# internals stay in the source tree.
inc="$work/prefix/include/partitioner"
for h in partitioner.h refinement.h hypergraph.h metrics.h hmetis_io.h; do
  test -f "$inc/$h" || { echo "install test: $h not installed"; exit 1; }
done
for h in "$inc"/*.h; do
  echo "#include \"partitioner/$(basename "$h")\"" | ${CXX:-c++} -std=c++20 -fsyntax-only -I"$work/prefix/include" -x c++ - ||
    { echo "install test: $(basename "$h") does not compile on its own"; exit 1; }
done
for internal in fm_refiner.h kway_refiner.h partitioned_hypergraph.h random.h coarsening.h; do
  test ! -f "$inc/$internal" || { echo "install test: internal header $internal installed"; exit 1; }
done
echo "install test: find_package(hgpartitioner) works, $(ls "$inc" | wc -l) public headers"
