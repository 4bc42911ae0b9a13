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
test -f "$work/prefix/include/partitioner/partitioner.h"
echo "install test: find_package(hgpartitioner) works"
