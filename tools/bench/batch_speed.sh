#!/usr/bin/env bash
# Batch throughput of `riemesh image`: six 512 x 512 images (three copies each of camera.png and
# ridged_512.png) at --density 2 with --jobs 1 and --jobs 2, whole process, timed by hyperfine.
# Prints the load before and after: on a shared machine the ratio moves with the other load.
# Usage: tools/bench/batch_speed.sh [BUILD_DIR] [RUNS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
runs=${2:-5}
cmake --build "$build" --target riemesh -j1 >/dev/null
riemesh="$build/tools/cli/riemesh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for i in 1 2 3; do
  cp "$root/samples/camera.png" "$work/camera$i.png"
  cp "$root/samples/ridged_512.png" "$work/ridged$i.png"
done
mkdir "$work/out1" "$work/out2"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
# With the kernel's autogroup scheduling on, each session gets an equal share of a busy machine,
# however many threads it runs: --jobs 2 then cannot gain while other sessions keep the cores busy.
echo "autogroup scheduling: $(cat /proc/sys/kernel/sched_autogroup_enabled 2>/dev/null || echo unknown)"
hyperfine --warmup 1 --runs "$runs" --export-json "$work/times.json" \
  -n "jobs 1" "$riemesh image $work/*.png --density 2 --outdir $work/out1 --jobs 1" \
  -n "jobs 2" "$riemesh image $work/*.png --density 2 --outdir $work/out2 --jobs 2"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$work/times.json" <<'PY'
import json, statistics, sys
r = {x["command"]: x for x in json.load(open(sys.argv[1]))["results"]}
one, two = statistics.median(r["jobs 1"]["times"]), statistics.median(r["jobs 2"]["times"])
print(f"median wall time: jobs 1 {one:.2f} s, jobs 2 {two:.2f} s, speed-up {one / two:.2f}x")
# CPU time (user + system): what the work costs whatever the load. On 2 idle cores a run's wall
# time is about its CPU time over its jobs, so 2 * cpu1 / cpu2 estimates the speed-up there.
cpu = {k: v["user"] + v["system"] for k, v in r.items()}  # hyperfine's means
print(f"mean CPU time: jobs 1 {cpu['jobs 1']:.2f} s, jobs 2 {cpu['jobs 2']:.2f} s; "
      f"estimated speed-up on 2 idle cores: {2 * cpu['jobs 1'] / cpu['jobs 2']:.2f}x")
PY
for f in "$work"/out1/*; do cmp -s "$f" "$work/out2/$(basename "$f")" || case "$f" in
  *.report.json) ;;  # times and memory differ
  *) echo "differs: $(basename "$f")"; exit 1 ;;
esac; done
echo "outputs of jobs 1 and jobs 2: identical (SVG and PNG, bit for bit)"
