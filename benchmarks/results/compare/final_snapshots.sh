#!/bin/sh
# The two methods' final states side by side (compare_snapshots.png) for every paper case: one
# run per method at the scene's dp (3D cases at 2 dp, as in the suite's middle resolution),
# writing a VTK snapshot only at the end (output interval longer than the run), then
# `landslide compare` of the two. From the repository root, with the release binary:
#   cargo build --release -p landslide-cli
#   sh benchmarks/results/compare/final_snapshots.sh [PATH/TO/landslide]
set -u
BIN=${1:-target/release/landslide}
HERE=$(dirname "$0")
TMP=${TMPDIR:-/tmp}/final-snapshots
mkdir -p "$TMP"
for case in aso-bridge-2d aso-lab-2d mediterranean-2d aso-bridge-3d aso-lab-3d; do
  dp=$(jq '.dp' "benchmarks/cases/$case.json")
  case $case in *-3d) dp=$(echo "$dp * 2" | bc -l | sed 's/\.0*$//') ;; esac
  jq '.output.interval = 1.0e6' "benchmarks/cases/$case.json" > "$TMP/$case.json"
  for m in sph mpm; do
    out="$HERE/$case/final/$m"
    rm -rf "$out"
    "$BIN" run "$TMP/$case.json" --method "$m" --dp "$dp" --threads 1 --out "$out" > /dev/null 2>&1
  done
  "$BIN" compare "$HERE/$case/final/sph" "$HERE/$case/final/mpm" --out "$HERE/$case/final" > /dev/null
done
