#!/usr/bin/env bash
# Installs every build and run dependency from Debian packages, then configures and builds the
# project. Safe to run any number of times: packages already present are not touched, and the
# build is incremental. Usage: scripts/setup.sh [BUILD_DIR] (default: build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}

# Debian packages the project needs; each one is a dependency named in the README.
packages=(g++ cmake make mpich libmpich-dev libmetis-dev libglm-dev libstb-dev doctest-dev zlib1g-dev liblz4-dev liblzma-dev nlohmann-json3-dev pybind11-dev python3-numpy help2man pkg-config time
          libcivetweb-dev chromium chromium-driver python3-selenium python3-matplotlib)
# The sanitizer and fuzz build (scripts/sanitize.sh, scripts/fuzz.sh) compiles with clang and
# links its ASan, UBSan and libFuzzer runtimes.
if [[ "${CMAKE_ARGS:-}" == *clang* ]]; then packages+=(clang libclang-rt-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# One build at a time on this machine: builds of several shells wait for each other.
exec 9>"/tmp/pvr-build.lock"
flock 9
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" ${CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)" 2>&1 | grep -v -E '^\[ *[0-9]+%\]|^(Consolidate|Scanning|Built target)' || true
# grep above only filters noise; a failed build must still fail this script.
cmake --build "$build" -j"$(nproc)" >/dev/null
