#!/usr/bin/env bash
# Issue 6, item 6 (and issue 5's Earth transport run): an Earth-condition flat-bed DEM run
# (rho_p/rho_f = 2000, Ga = 10, Theta = 0.017), calibrated into params/earth-dem.toml; Venus and
# Titan calibrated from the transport runs of validation/dem_transport (run that first). For
# each: the figure like Fig. 3 / Fig. 1e, the fits against Table M1, the dispersion relation from
# the calibrated tables (tabulated path) and from the fits, side by side with Table M1's.
# Outputs (committed): params/{earth,venus,titan}-dem.toml, earth/{summary,calibration}.json,
# earth/stress.csv, earth/wind.csv, <planet>_calibration.json, fig3_<planet>.png,
# dispersion_<planet>.png, dispersion_<planet>_*.csv, comparison.txt
# (events.csv, surface.nc, checkpoint.bin are left out of git; the commands remake them).
# Rerun: bash validation/dem_calibration/run.sh      (about 40 min on one core; resumable)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
# --sleep: these runs were made with the resting rule (the default until validation/dem_resting
# found Earth's short hops flatter with it: cot theta at 1 d -18 %); without it every grain is integrated.
mkdir -p "$here/earth"
if [[ ! -s $here/earth/summary.json ]]; then
  "$bin" dem --params "$root/params/earth.toml" --length 500 --time 2000 --seed 1 --sleep --out "$here/earth" --summary \
    > "$here/earth/summary.json.tmp" 2> "$here/earth/progress.log"
  mv "$here/earth/summary.json.tmp" "$here/earth/summary.json"
fi
cd "$root"
for planet in earth venus titan; do
  if [[ $planet == earth ]]; then run=validation/dem_calibration/earth; else run=validation/dem_transport/$planet; fi
  [[ -s $run/events.csv ]] || { echo "dem_calibration: $run/events.csv missing (run validation/dem_transport/run.sh)" >&2; continue; }
  "$bin" calibrate --events "$run/events.csv" --out "params/$planet-dem.toml" --min-hop 0.1 --seed 1 --summary > "$here/${planet}_calibration.json"
  # The same events linked by the most-recent rule with a wider window (unbiased on synthetic events).
  "$bin" calibrate --events "$run/events.csv" --min-hop 0.1 --seed 1 --attribution most-recent --window-dx 80 --summary \
    > "$here/${planet}_calibration_most_recent.json"
  "$py" scripts/plot_calibration.py "params/$planet-dem.toml" "$here/fig3_$planet.png" --reference "params/$planet.toml" --label "DEM, $planet"
  for laws in table power-law; do
    "$bin" dispersion --params "params/$planet-dem.toml" --laws "$laws" --lambda-min 30 --lambda-max 5000 --points 120 \
      --out "$here/dispersion_${planet}_$laws.csv" --summary > "$here/dispersion_${planet}_$laws.json"
  done
  "$bin" dispersion --params "params/$planet.toml" --lambda-min 30 --lambda-max 5000 --points 120 \
    --out "$here/dispersion_${planet}_table-m1.csv" --summary > "$here/dispersion_${planet}_table-m1.json"
done
"$py" scripts/compare_calibration.py "$here" | tee "$here/comparison.txt"
