#!/usr/bin/env bash
# Flat-bed DEM runs at Table M1 conditions, every grain integrated, calibrated into params files:
# Earth (rho_p/rho_f = 2000, Ga = 10, Theta = 0.017; 500 d, 1500 sqrt(d/g)), Venus (300 d,
# 1500 sqrt(d/g)) and Titan (300 d, 3000 sqrt(d/g), wind started at the full u*). For each: the
# figure like Fig. 3 / Fig. 1e, the fits against Table M1, the dispersion relation from the
# calibrated tables (tabulated path) and from the fits, side by side with Table M1's.
# Two models, each with its own outputs:
#   MODEL=slab (the default: `ripples dem`'s defaults, the paper's quasi-3-D slab with the closure of
#     Duran et al. 2012): slab/ and params/<planet>-dem-slab.toml;
#   MODEL=plane (the x-z plane with the local closure): this folder and params/<planet>-dem.toml,
#     the laws validation/dem_growth's plane runs are compared with.
# Outputs (committed), in the model's folder: <planet>/{summary.json,stress.csv,wind.csv,progress.log,
# events.csv.gz} (the crossing events, so that calibrate can be rerun without the DEM),
# <planet>_calibration.json, <planet>_calibration_most_energetic.json, fig3_<planet>.png,
# dispersion_<planet>.png, dispersion_<planet>_*.csv, comparison.txt; and the params files.
# surface.nc and checkpoint.bin are left out of git (the commands remake them).
# Rerun: bash validation/dem_calibration/run.sh   (plane: Venus 0.3 h, Titan 1 h, Earth 1.5 h on one
# core; the slab about 3x that; resumable: rerun after a kill). PLANETS="earth" runs some DEM runs
# only (two shells, two cores); the calibration then uses whatever events exist. THREADS=2 runs each
# on two threads (the same bits). A run stops after WALL_LIMIT seconds (default 6000) with a
# checkpoint and the script with status 3; rerunning it continues that run with the same bits.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
case ${MODEL:-slab} in
  slab) model=(); out=$here/slab; suffix=-slab ;;
  plane) model=(--geometry plane --mixing-length local); out=$here; suffix= ;;
  *) echo "MODEL=$MODEL: allowed are slab (the defaults) and plane" >&2; exit 2 ;;
esac
threads=${THREADS:-1}
wall_limit=${WALL_LIMIT:-6000}  # s per run and invocation: a longer run goes on at the next invocation
mkdir -p "$out"
run() {  # name length time [extra dem options]
  local name=$1 length=$2 time=$3
  shift 3
  mkdir -p "$out/$name"
  [[ -s $out/$name/summary.json ]] && return 0
  local rc=0
  "$bin" dem --params "$root/params/$name.toml" "${model[@]}" --length "$length" --time "$time" --seed 1 \
    --threads "$threads" --wall-limit "$wall_limit" --out "$out/$name" "$@" --summary \
    > "$out/$name/summary.json.tmp" 2>> "$out/$name/progress.log" || rc=$?
  if (( rc == 3 )); then
    echo "dem_calibration: $name stopped at the wall-clock limit (WALL_LIMIT=$wall_limit s); rerun to continue" >&2
  fi
  (( rc == 0 )) || exit "$rc"
  gzip -9 -c "$out/$name/events.csv" > "$out/$name/events.csv.gz.tmp"
  mv "$out/$name/events.csv.gz.tmp" "$out/$name/events.csv.gz"
  mv "$out/$name/summary.json.tmp" "$out/$name/summary.json"
}
declare -A setup=([venus]="300 1500" [earth]="500 1500" [titan]="300 3000 --wind-start 1")
for planet in ${PLANETS:-venus earth titan}; do
  # shellcheck disable=SC2086
  run "$planet" ${setup[$planet]}
done
[[ -n ${PLANETS:-} ]] && exit 0
cd "$root"
for planet in earth venus titan; do
  run=${out#"$root"/}/$planet laws=params/$planet-dem$suffix.toml
  [[ -s $run/events.csv || ! -s $run/events.csv.gz ]] || gunzip -k "$run/events.csv.gz"
  [[ -s $run/events.csv ]] || { echo "dem_calibration: $run/events.csv missing" >&2; continue; }
  "$bin" calibrate --events "$run/events.csv" --out "$laws" --min-hop 0.1 --seed 1 --summary > "$out/${planet}_calibration.json"
  # The same events linked by the paper's rule (most energetic impactor in the window), which Table
  # M1's exponents come from (biased where linking windows overlap: validation/calibration_coverage).
  "$bin" calibrate --events "$run/events.csv" --min-hop 0.1 --seed 1 --attribution most-energetic --summary \
    > "$out/${planet}_calibration_most_energetic.json"
  PYTHONPATH=python "$py" -m ripples_plot calibration "$laws" "$out/fig3_$planet.png" --reference "params/$planet.toml" --label "DEM, $planet"
  for tabulated in table power-law; do
    "$bin" dispersion --params "$laws" --laws "$tabulated" --lambda-min 30 --lambda-max 5000 --points 120 \
      --out "$out/dispersion_${planet}_$tabulated.csv" --summary > "$out/dispersion_${planet}_$tabulated.json"
  done
  "$bin" dispersion --params "params/$planet.toml" --lambda-min 30 --lambda-max 5000 --points 120 \
    --out "$out/dispersion_${planet}_table-m1.csv" --summary > "$out/dispersion_${planet}_table-m1.json"
done
"$py" "$here/compare.py" "$out" | tee "$out/comparison.txt"
