#!/usr/bin/env bash
# Issue 5, item 6: does letting grains rest bias the transport? Earth at Table M1 conditions
# (rho_p/rho_f = 2000, Ga = 10, Theta = 0.017), L = 300 d, 400 sqrt(d/g) of transport, three bed
# seeds, each run twice: every grain integrated every step (--no-sleep) and with the default
# resting rule (simulation.hpp: calm grains fall asleep; touches wake them only within
# --wake-depth of the surface). The wind starts at the full u* (as in dem_transport). Compared per seed and over the seeds: moving grains per d^2,
# mass flux, impacts, and the splash statistics of `ripples calibrate` (<n_up>, mean hop, mean
# lag, mean impact angle), plus the loop's particle-steps per second.
# Outputs (committed): */summary.json, */calibration.json, comparison.csv, comparison.txt
# (events.csv, surface.nc, checkpoint.bin are left out of git; the commands remake them).
# Rerun: bash validation/dem_resting/run.sh        (about 40 min on one core; resumable;
#        RIPPLES_JOBS=2 runs two at once, but then the speed figures are not one core's)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
jobs=${RIPPLES_JOBS:-1}
run() {  # name seed [extra...]; a run with a summary is not repeated
  local name=$1 seed=$2; shift 2
  local out=$here/$name
  if [[ ! -s $out/summary.json ]]; then
    mkdir -p "$out"
    "$bin" dem --params "$root/params/earth.toml" --length 300 --time 400 --seed "$seed" --wind-start 1 --out "$out" "$@" \
      --summary > "$out/summary.json.tmp" 2> "$out/progress.log"
    mv "$out/summary.json.tmp" "$out/summary.json"
  fi
  "$bin" calibrate --events "$out/events.csv" --min-hop 0.1 --seed 1 --bootstrap 20 --summary > "$out/calibration.json.tmp"
  mv "$out/calibration.json.tmp" "$out/calibration.json"
}
for seed in 1 2 3; do
  run "integrated-$seed" "$seed" --no-sleep &
  (( jobs > 1 )) || wait
  run "resting-$seed" "$seed" &
  wait
done
"$py" "$root/scripts/compare_resting.py" "$here" | tee "$here/comparison.txt"
