#!/usr/bin/env bash
# Installs from BUILD_DIR into a temporary prefix, then configures, builds and runs
# tests/install_consumer against it with find_package(pvr COMPONENTS partitioner renderer), builds
# the same program with pkg-config instead, and checks the binaries and man pages installed.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/install_consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer" "$work/scene.png"
head -c 8 "$work/scene.png" | od -An -tx1 | grep -q "89 50 4e 47" || { echo "install test: the consumer wrote no PNG"; exit 1; }
# The same program through pkg-config alone.
pc="$work/prefix/lib/pkgconfig"
test -f "$pc/pvr-renderer.pc" && test -f "$pc/hgpartitioner.pc" || { echo "install test: pkg-config files missing"; exit 1; }
# shellcheck disable=SC2046
${CXX:-c++} -std=c++20 -O1 "$src/tests/install_consumer/main.cpp" -o "$work/consumer_pc" \
  $(PKG_CONFIG_PATH="$pc" pkg-config --cflags --libs pvr-renderer hgpartitioner)
"$work/consumer_pc" >/dev/null || { echo "install test: the pkg-config build fails"; exit 1; }
# The Python module, where it was built.
if compgen -G "$work/prefix/lib/python3/dist-packages/pvr.*.so" >/dev/null; then
  PYTHONPATH="$work/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import pvr; assert pvr.partition(4, [[0, 1], [1, 2], [2, 3]], k=2).km1 == 1" ||
    { echo "install test: the installed Python module does not partition"; exit 1; }
fi
# The command-line tools and their man pages.
"$work/prefix/bin/hgpart" --version | grep -q "^hgpart " || { echo "install test: bin/hgpart"; exit 1; }
"$work/prefix/bin/pvr" --version | grep -q "^pvr " || { echo "install test: bin/pvr"; exit 1; }
if command -v help2man >/dev/null; then
  for tool in hgpart pvr; do
    page="$work/prefix/share/man/man1/$tool.1"
    grep -q "^\.TH ${tool^^} " "$page" && [ "$(wc -l <"$page")" -gt 20 ] || { echo "install test: man page $tool.1 missing or empty"; exit 1; }
  done
fi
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
# The renderer's installed headers compile on their own too.
for h in $(cd "$work/prefix/include" && find renderer -name '*.h'); do
  echo "#include \"$h\"" | ${CXX:-c++} -std=c++20 -fsyntax-only -I"$work/prefix/include" -x c++ - ||
    { echo "install test: $h does not compile on its own"; exit 1; }
done
echo "install test: find_package(pvr) and pkg-config work, $(ls "$inc" | wc -l) partitioner and" \
  "$(cd "$work/prefix/include" && find renderer -name '*.h' | wc -l) renderer headers, bin/ and man pages"
