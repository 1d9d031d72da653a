#!/usr/bin/env bash
# Ripples emerging from a flat bed (automaton defaults, seed 1): the emergent wavelengths of Earth
# and Venus within 30 % of the analytic lambda_max (exponential lag), Venus' pattern moving upwind,
# Earth's drift with the sign of the theory's c at the emergent wavelength.
# Outputs (committed): emergence.txt, {earth,venus}/spacetime.png, spectrum.csv, summary.json,
# theory_at_emergent.csv
# (the NetCDF files are left out of git for size; the command recreates them).
# Rerun: bash validation/splash_emergence/run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
for planet in earth venus; do
  mkdir -p "$here/$planet"
  "$bin" splash --params "$root/params/$planet.toml" --flat --seed 1 --out "$here/$planet" --summary > "$here/$planet/summary.json.tmp" 2>/dev/null
  mv "$here/$planet/summary.json.tmp" "$here/$planet/summary.json"
done
for planet in earth venus; do
  lam=$("$py" -c "import json,sys; print(json.load(open(sys.argv[1]))['lambda_emergent'])" "$here/$planet/summary.json")
  "$bin" dispersion --params "$root/params/$planet.toml" --lag exponential --lambda "$lam" --out "$here/$planet/theory_at_emergent.csv"
done
"$py" - "$here" "$root" <<'PY' | tee "$here/emergence.txt"
import json, os, sys
here, root = sys.argv[1:3]
sys.path.insert(0, os.path.join(root, "python"))
from ripples_plot import tables
e = json.load(open(os.path.join(here, "earth", "summary.json")))
v = json.load(open(os.path.join(here, "venus", "summary.json")))
ce = float(tables.read_csv(os.path.join(here, "earth", "theory_at_emergent.csv"))["c"])
cv = float(tables.read_csv(os.path.join(here, "venus", "theory_at_emergent.csv"))["c"])
# Checks (PASS/FAIL), then figures without an error estimate (info): one flat-bed run has no
# standard error of its emergent speed, so only its sign is checked against the theory.
checks = [
    ("Earth: lambda_emergent within 30% of lambda_max", f"{e['lambda_emergent']:.0f} d vs {e['lambda_max_theory']:.0f} d",
     abs(e["lambda_emergent"] / e["lambda_max_theory"] - 1) <= 0.3),
    ("Venus: lambda_emergent within 30% of lambda_max", f"{v['lambda_emergent']:.0f} d vs {v['lambda_max_theory']:.0f} d",
     abs(v["lambda_emergent"] / v["lambda_max_theory"] - 1) <= 0.3),
    ("Venus: the emergent pattern moves upwind", f"c_emergent = {v['c_emergent']:+.4f} phi0", v["c_emergent"] < 0),
    ("Earth: c_emergent has the sign of c(lambda_emergent)", f"{e['c_emergent']:+.4f} phi0 vs theory {ce:+.4f}",
     e["c_emergent"] * ce > 0),
]
info = [
    ("Earth: c_emergent against c(lambda_emergent)", f"{e['c_emergent']:+.4f} vs {ce:+.4f} phi0 (c(lambda_max) = {e['c_at_lambda_max_theory']:+.4f})"),
    ("Venus: c_emergent against c(lambda_emergent)", f"{v['c_emergent']:+.4f} vs {cv:+.4f} phi0 (c(lambda_max) = {v['c_at_lambda_max_theory']:+.4f})"),
]
for text, value, ok in checks:
    print(f"{'PASS' if ok else 'FAIL'}  {text:52} {value}")
for text, value in info:
    print(f"info  {text:52} {value}")
fails = sum(not c[2] for c in checks)
print(f"{len(checks) - fails} passed, {fails} failed")
sys.exit(1 if fails else 0)
PY
