#!/usr/bin/env bash
# Shared set-up for demo.sh and test.sh: installs the Debian packages riemesh needs (only the
# missing ones, non-interactively, as root or through sudo), then configures and builds.
# Usage: source tools/setup.sh
#        riemesh_install_packages "${RIEMESH_PACKAGES_BUILD[@]}" [more packages...]
#        riemesh_configure BUILD_DIR BUILD_TYPE [extra cmake args...]
#        riemesh_make BUILD_DIR [cmake --build args, e.g. --target riemesh]
set -euo pipefail

# What the library, the codecs plugin and the riemesh binary need.
RIEMESH_PACKAGES_BUILD=(
  cmake make g++ ccache
  libeigen3-dev libboost-dev libcgal-dev libgmp-dev libmpfr-dev
  libopencv-dev libpng-dev libcli11-dev nlohmann-json3-dev zlib1g-dev
)
# What the tests, the benchmarks and the Python module need on top.
RIEMESH_PACKAGES_TEST=(
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-numpy python3-dev clang-format
)

riemesh_install_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "riemesh: installing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

riemesh_root() { cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd; }

riemesh_configure() {
  local dir=$1 type=$2
  shift 2
  local root
  root=$(riemesh_root)
  cmake -S "$root" -B "$root/$dir" -DCMAKE_BUILD_TYPE="$type" "$@" >/dev/null
}

riemesh_make() {
  local dir=$1
  shift
  cmake --build "$(riemesh_root)/$dir" -j"$(nproc)" "$@"
}
