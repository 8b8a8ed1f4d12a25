#!/bin/sh
# Sensitivity variants of benchmarks/cases/mediterranean-2d.json (FINDINGS.md, mediterranean-2d):
# each line edits the scene with a jq filter and runs it through one method. Needs jq and the
# release `landslide` binary:
#   cargo build --release -p landslide-cli
#   sh benchmarks/results/mediterranean-2d-probes/probes.sh [PATH/TO/landslide]   # from the repository root
# Writes results.txt beside this file (one line per run: runout, P_A travel, peak mean speed,
# potential energy released, stop reason); results.md is the table of the recorded run.
set -u
BIN=${1:-target/release/landslide}
HERE=$(dirname "$0")
CASE=benchmarks/cases/mediterranean-2d.json
TMP=${TMPDIR:-/tmp}/mediterranean-2d-probes
mkdir -p "$TMP"
: > "$HERE/results.txt"
run() { # label method dp jq-filter
  jq "$4" "$CASE" > "$TMP/$1.json"
  "$BIN" run "$TMP/$1.json" --method "$2" --dp "$3" --out "$TMP/out-$1" --no-vtk --threads 1 > "$TMP/log-$1.txt" 2>&1
  rc=$?
  pe=$(awk -F, 'NR==2{p0=$4} END{print p0-$4}' "$TMP/out-$1/energy.csv")
  echo "$1 method=$2 dp=$3 rc=$rc filter='$4' potential_energy_released_J=$pe $(jq -c '{runout_m,pa_dx_m:.probes.P_A.final_displacement_m[0],peak_speed_m_s,peak_speed_time_s,sliding_time_s,stop_reason}' "$TMP/out-$1/summary.json" 2>/dev/null)" >> "$HERE/results.txt"
}
for m in sph mpm; do
  for dp in 5 2.5; do
    run "$m-default-dp$dp" "$m" "$dp" '.'
    # strength held at the peak c = 15 kPa (sensitivity 1: no softening)
    run "$m-nosoftening-dp$dp" "$m" "$dp" '.materials.clay.rheology.softening.sensitivity=1.0'
    # fast softening: 95 % of the loss at a plastic strain of 1 instead of the assumed 10
    run "$m-xi95is1-dp$dp" "$m" "$dp" '.materials.clay.rheology.softening.strain_95=1.0'
    # without paper 002's local damping
    run "$m-nodamping-dp$dp" "$m" "$dp" ".numerics.$m.damping=0.0"
  done
done
# MPM grid friction contact band (numerics.mpm.contact_distance, default 1 cell) at three resolutions
for dp in 5 2.5 1.25; do
  run "mpm-contact0-dp$dp" mpm "$dp" '.numerics.mpm.contact_distance=0.0'
  run "mpm-contact0.5-dp$dp" mpm "$dp" '.numerics.mpm.contact_distance=0.5'
done
run mpm-default-dp1.25 mpm 1.25 '.'
