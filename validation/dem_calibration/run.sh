#!/usr/bin/env bash
# Flat-bed DEM runs at Table M1 conditions,
# every grain integrated (no resting rule), calibrated into params/{earth,venus,titan}-dem.toml:
# Earth (rho_p/rho_f = 2000, Ga = 10, Theta = 0.017; 500 d, 1500 sqrt(d/g)), Venus (300 d,
# 1500 sqrt(d/g)) and Titan (300 d, 3000 sqrt(d/g), wind started at the full u*). For each: the
# figure like Fig. 3 / Fig. 1e, the fits against Table M1, the dispersion relation from the
# calibrated tables (tabulated path) and from the fits, side by side with Table M1's.
# Outputs (committed): params/{earth,venus,titan}-dem.toml, <planet>/{summary.json,stress.csv,wind.csv,
# progress.log}, <planet>_calibration.json, fig3_<planet>.png, dispersion_<planet>.png,
# dispersion_<planet>_*.csv, comparison.txt
# <planet>/events.csv.gz (the crossing events, so that calibrate can be rerun without the DEM);
# surface.nc and checkpoint.bin are left out of git (the commands remake them).
# Rerun: bash validation/dem_calibration/run.sh   (Venus 0.3 h, Titan 1 h, Earth 1.5 h on one core;
# resumable: rerun after a kill). PLANETS="earth" runs some DEM runs only (two shells, two cores);
# the calibration then uses whatever events exist.
# Until 2026-12-12 these runs used the resting rule (--sleep) and Venus/Titan came from
# validation/dem_transport; validation/dem_resting found Earth's short hops flatter with the rule
# (cot theta at 1 d -18 %), so they are now made with every grain integrated.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
# The model of the committed runs: the x-z plane with the local mixing-length closure (`ripples dem`'s
# defaults are the paper's slab with van Driest's closure: validation/dem_model).
model=(--geometry plane --mixing-length local)
py=${RIPPLES_PYTHON:-/usr/bin/python3}
run() {  # name length time [extra dem options]
  local name=$1 length=$2 time=$3
  shift 3
  mkdir -p "$here/$name"
  [[ -s $here/$name/summary.json ]] && return 0
  "$bin" dem --params "$root/params/$name.toml" "${model[@]}" --length "$length" --time "$time" --seed 1 --threads 1 \
    --out "$here/$name" "$@" \
    --summary > "$here/$name/summary.json.tmp" 2> "$here/$name/progress.log"
  gzip -9 -c "$here/$name/events.csv" > "$here/$name/events.csv.gz.tmp"
  mv "$here/$name/events.csv.gz.tmp" "$here/$name/events.csv.gz"
  mv "$here/$name/summary.json.tmp" "$here/$name/summary.json"
}
declare -A setup=([venus]="300 1500" [earth]="500 1500" [titan]="300 3000 --wind-start 1")
for planet in ${PLANETS:-venus earth titan}; do
  # shellcheck disable=SC2086
  run "$planet" ${setup[$planet]}
done
[[ -n ${PLANETS:-} ]] && exit 0
cd "$root"
for planet in earth venus titan; do
  run=validation/dem_calibration/$planet
  [[ -s $run/events.csv || ! -s $run/events.csv.gz ]] || gunzip -k "$run/events.csv.gz"
  [[ -s $run/events.csv ]] || { echo "dem_calibration: $run/events.csv missing" >&2; continue; }
  "$bin" calibrate --events "$run/events.csv" --out "params/$planet-dem.toml" --min-hop 0.1 --seed 1 --summary > "$here/${planet}_calibration.json"
  # The same events linked by the paper's rule (most energetic impactor in the window), which Table
  # M1's exponents come from (biased where linking windows overlap: validation/calibration_coverage).
  "$bin" calibrate --events "$run/events.csv" --min-hop 0.1 --seed 1 --attribution most-energetic --summary \
    > "$here/${planet}_calibration_most_energetic.json"
  PYTHONPATH=python "$py" -m ripples_plot calibration "params/$planet-dem.toml" "$here/fig3_$planet.png" --reference "params/$planet.toml" --label "DEM, $planet"
  for laws in table power-law; do
    "$bin" dispersion --params "params/$planet-dem.toml" --laws "$laws" --lambda-min 30 --lambda-max 5000 --points 120 \
      --out "$here/dispersion_${planet}_$laws.csv" --summary > "$here/dispersion_${planet}_$laws.json"
  done
  "$bin" dispersion --params "params/$planet.toml" --lambda-min 30 --lambda-max 5000 --points 120 \
    --out "$here/dispersion_${planet}_table-m1.csv" --summary > "$here/dispersion_${planet}_table-m1.json"
done
"$py" "$here/compare.py" "$here" | tee "$here/comparison.txt"
