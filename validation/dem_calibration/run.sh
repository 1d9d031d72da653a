#!/usr/bin/env bash
# Issue 6, item 6 (and issue 5's Earth transport run): an Earth-condition flat-bed DEM run
# (rho_p/rho_f = 2000, Ga = 10, Theta = 0.017), calibrated into params/earth-dem.toml; the
# figure like Fig. 3 / Fig. 1e; the fits against Table M1; the dispersion relation from the
# calibrated tables (tabulated path) and from the fits, side by side with Table M1's.
# Outputs (committed): params/earth-dem.toml, earth/{summary,calibration}.json, earth/stress.csv,
# earth/wind.csv, fig3_earth.png, dispersion.png, dispersion_*.csv, comparison.txt
# (events.csv, surface.nc, checkpoint.bin are left out of git; the command remakes them).
# Rerun: bash validation/dem_calibration/run.sh      (about 50 min on one core; resumable)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
mkdir -p "$here/earth"
if [[ ! -s $here/earth/summary.json ]]; then
  "$bin" dem --params "$root/params/earth.toml" --length 500 --time 3000 --seed 1 --out "$here/earth" --summary \
    > "$here/earth/summary.json.tmp" 2> "$here/earth/progress.log"
  mv "$here/earth/summary.json.tmp" "$here/earth/summary.json"
fi
( cd "$root" && "$bin" calibrate --events validation/dem_calibration/earth/events.csv --out params/earth-dem.toml --seed 1 --summary ) \
  > "$here/earth/calibration.json"
"$py" "$root/scripts/plot_calibration.py" "$root/params/earth-dem.toml" "$here/fig3_earth.png" --reference "$root/params/earth.toml" \
  --label "DEM, Earth"
for laws in table power-law; do
  "$bin" dispersion --params "$root/params/earth-dem.toml" --laws "$laws" --lambda-min 30 --lambda-max 5000 --points 120 \
    --out "$here/dispersion_$laws.csv" --summary > "$here/dispersion_$laws.json"
done
"$bin" dispersion --params "$root/params/earth.toml" --lambda-min 30 --lambda-max 5000 --points 120 \
  --out "$here/dispersion_table-m1.csv" --summary > "$here/dispersion_table-m1.json"
"$py" "$root/scripts/compare_calibration.py" "$here" "$root/params/earth-dem.toml" | tee "$here/comparison.txt"
