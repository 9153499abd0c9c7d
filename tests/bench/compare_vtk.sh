#!/usr/bin/env bash
# DepthCue's CPU ray caster against VTK's vtkFixedPointVolumeRayCastMapper in one run: the
# same scenes (`depthcue bench raycast --export`), the same threads, back to back. Prints one
# table per coverage and shading: VTK's RMSE and ms at each of its steps beside our fastest
# step whose RMSE is at most VTK's (against the same 1/8-voxel reference), and the ratios of
# wall-clock and of CPU time (all threads) per frame.
#
# Usage: tests/bench/compare_vtk.sh [DEPTHCUE] [options]
#   DEPTHCUE      the executable (default: build/depthcue)
#   --threads N   worker threads on both sides (default 2)
#   --steps LIST  our steps, comma-separated (default 1,1.5,2,2.5,3,3.5,4)
#   --vtk-steps L VTK's steps (default 1,2)
#   --size N      head phantom edge (default 256); --width N image edge (default 512)
#   --frames N    timed frames per setting on both sides (default 7)
#   --shading L   off, on or off,on (default off)
# Needs Debian's python3-vtk9 and xvfb-run. Both sides' wall-clock medians; the machine's
# load average is printed with the table (quote it: timings on a shared host vary).
set -euo pipefail
cd "$(dirname "$0")/../.."
exe=build/depthcue
if [[ $# -gt 0 && $1 != --* ]]; then exe=$1; shift; fi
threads=2 steps=1,1.5,2,2.5,3,3.5,4 vtk_steps=1,2 size=256 width=512 frames=7 shading=off
while [[ $# -gt 0 ]]; do
  case $1 in
    --threads) threads=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --vtk-steps) vtk_steps=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --width) width=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --shading) shading=$2; shift 2 ;;
    *) echo "compare_vtk.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -x $exe ]] || { echo "compare_vtk.sh: $exe is not an executable (build first)" >&2; exit 2; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
load0=$(cut -d' ' -f1-3 /proc/loadavg)
all_steps=$(tr , '\n' <<<"$steps,$vtk_steps" | sort -gu | paste -sd,)
"$exe" bench --quiet raycast --size "$size" --width "$width" --threads "$threads" \
  --steps "$all_steps" --frames "$frames" --ct none --shading "$shading" \
  --export "$dir" --json >"$dir/ours.json"
# A random first display number: several users of xvfb-run -a on one host collide at :99 on.
xvfb-run -a -n $((200 + RANDOM % 700)) /usr/bin/python3 tests/bench/vtk_raycast.py "$dir" --steps "$vtk_steps" \
  --frames "$frames" --json >"$dir/vtk.json"
load1=$(cut -d' ' -f1-3 /proc/loadavg)
/usr/bin/python3 - "$dir" "$threads" "$size" "$width" "$load0" "$load1" <<'EOF'
import json, sys
d, threads, size, width, load0, load1 = sys.argv[1:]
ours = [r for r in json.load(open(d + "/ours.json"))["rows"] if not r["reference"]]
vtk = json.load(open(d + "/vtk.json"))["rows"]
print(f"head{size}-u8 at {width}x{width}, {threads} threads, wall-clock medians; RMSE against "
      f"DepthCue's 1/8-voxel reference; load average {load0} before, {load1} after")
print(f"{'cover':<6}{'shade':<6}{'VTK step':<9}{'VTK RMSE':<10}{'VTK ms':<8}{'VTK CPU':<9}"
      f"{'our step':<9}{'our RMSE':<10}{'our ms':<8}{'our CPU':<9}{'x wall':<8}{'x CPU'}")
for v in vtk:
    same = [r for r in ours if r["coverage"] == v["coverage"] and r["shading"] == v["shading"]]
    fit = [r for r in same if r["rmse"] <= v["rmse"]]
    head = (f"{v['coverage']:<6}{'on' if v['shading'] else 'off':<6}{v['step']:<9g}"
            f"{v['rmse']:<10.5f}{v['median_ms']:<8.1f}{v['cpu_ms']:<9.1f}")
    if not fit:
        print(head + "no step of ours has RMSE <= VTK's")
        continue
    # Our fastest such step by wall clock, and (x CPU) by CPU time: on a loaded host the
    # CPU time of both sides is the steadier measure.
    best = min(fit, key=lambda r: r["median_ms"])
    cheap = min(fit, key=lambda r: r["cpu_ms"])
    print(head + f"{best['step']:<9g}{best['rmse']:<10.5f}{best['median_ms']:<8.1f}"
          f"{best['cpu_ms']:<9.1f}{v['median_ms'] / best['median_ms']:<8.2f}"
          f"{v['cpu_ms'] / cheap['cpu_ms']:.2f} (step {cheap['step']:g})")
EOF
