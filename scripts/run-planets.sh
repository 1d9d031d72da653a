#!/usr/bin/env bash
# The main job: dispersion relations of Mars, Earth, Titan and Venus (Table M1 inputs),
# printed as a table, written as CSV and plotted like the paper's Fig. 4.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
out=${1:-$root/results/dispersion}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
mkdir -p "$out"
printf '%-7s %9s %11s %14s %14s %16s %10s\n' planet "<l> (d)" "lambda_max" "sigma_max" "c(lambda_max)" "lambda_marginal" "eps_theta"
printf '%-7s %9s %11s %14s %14s %16s %10s\n' "" "" "(d)" "(phi0/d)" "(phi0)" "(d)" "(d)"
for p in mars earth titan venus; do
  json=$("$bin" dispersion --params "$root/params/$p.toml" --lambda-min 10 --lambda-max 1e4 --points 400 \
         --out "$out/$p.csv" --summary)
  echo "$json" > "$out/$p.summary.json"
  "$py" - "$p" "$json" <<'PY'
import json, sys
j = json.loads(sys.argv[2])
f = lambda v, fmt: (fmt % v) if v is not None else "none"
print("%-7s %9.1f %11s %14s %14s %16s %10.2f" % (sys.argv[1], j["mean_hop"], f(j["lambda_max"], "%.0f"),
      f(j["sigma_max"], "%.3e"), f(j["c_at_lambda_max"], "%+.4f"), f(j["lambda_marginal"], "%.0f"), j["eps_theta"]))
PY
done
PYTHONPATH="$root/python" "$py" -m ripples_plot dispersion "$out/planets.png" "$out"/{mars,earth,titan,venus}.csv
echo "wrote $out/{mars,earth,titan,venus}.csv, *.summary.json and planets.png"
