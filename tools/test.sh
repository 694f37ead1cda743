#!/usr/bin/env bash
# Quick start, part 2: set up on a fresh Debian machine, build and run the whole test suite.
# Exits non-zero on any failure. Options:
#   --sanitize   build in build-asan/ with AddressSanitizer + UndefinedBehaviorSanitizer
#                (C++ tests only: the Python module is left out)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/tools/setup.sh"
dir=build
args=()
if [ "${1:-}" = "--sanitize" ]; then
  dir=build-asan
  args=(-DRIEMESH_SANITIZE=ON -DRIEMESH_BENCH=OFF -DRIEMESH_PYTHON=OFF)  # an ASan Python module needs LD_PRELOAD
fi
riemesh_install_packages
riemesh_build "$dir" Release "${args[@]}"
cd "$root/$dir"
ctest --output-on-failure -j"$(nproc)" --timeout 600
