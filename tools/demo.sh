#!/usr/bin/env bash
# Quick start, part 1: set up on a fresh Debian machine, build (Release) and run the main job
# on a bundled sample. Results go to out/demo/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/tools/setup.sh"
riemesh_install_packages
riemesh_build build Release
rm -rf "$root/out/demo" && mkdir -p "$root/out/demo"
rm="$root/build/tools/cli/riemesh"
cd "$root/out/demo"
"$rm" -v check "$root/samples/key.poly" --svg key.svg
echo "riemesh demo: results in $root/out/demo/"
ls -l "$root/out/demo"
