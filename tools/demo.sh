#!/usr/bin/env bash
# Quick start, part 1: set up on a fresh Debian machine, build (Release) and run the main job,
# image triangulation of the bundled samples/camera.png, plus a domain mesh of samples/key.poly.
# Results go to out/demo/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/tools/setup.sh"
riemesh_install_packages
riemesh_build build Release
out="$root/out/demo"
rm -rf "$out" && mkdir -p "$out"
rm="$root/build/tools/cli/riemesh"
"$rm" -v image "$root/samples/camera.png" --density 2 --outdir "$out"
"$rm" domain "$root/samples/key.poly" --min-angle 28 --size 0.5 -o "$out/key.msh" --png "$out/key.png" \
  --report "$out/key.report.json"
echo "riemesh demo: results in $out/"
ls -l "$out"
