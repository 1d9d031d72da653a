#!/usr/bin/env bash
# Issue 3, item 5: ripples emerging from a flat bed. Earth's emergent wavelength within 30 % of
# the analytic lambda_max (exponential lag); Venus' pattern moves upwind.
# Outputs (committed): emergence.txt, {earth,venus}/spacetime.png, spectrum.csv, summary.json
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
"$py" - "$here" <<'PY' | tee "$here/emergence.txt"
import json, os, sys
here = sys.argv[1]
e = json.load(open(os.path.join(here, "earth", "summary.json")))
v = json.load(open(os.path.join(here, "venus", "summary.json")))
checks = [
    ("Earth: lambda_emergent within 30% of lambda_max", f"{e['lambda_emergent']:.0f} d vs {e['lambda_max_theory']:.0f} d",
     abs(e["lambda_emergent"] / e["lambda_max_theory"] - 1) <= 0.3),
    ("Venus: the emergent pattern moves upwind", f"c_emergent = {v['c_emergent']:+.4f} phi0 (theory at lambda_max {v['c_at_lambda_max_theory']:+.4f})",
     v["c_emergent"] < 0),
    ("Venus: lambda_emergent (for information)", f"{v['lambda_emergent']:.0f} d vs {v['lambda_max_theory']:.0f} d", True),
    ("Earth: c_emergent (for information)", f"{e['c_emergent']:+.4f} phi0 vs {e['c_at_lambda_max_theory']:+.4f}", True),
]
for text, value, ok in checks:
    print(f"{'PASS' if ok else 'FAIL'}  {text:50} {value}")
print(f"{sum(c[2] for c in checks)} passed, {sum(not c[2] for c in checks)} failed")
PY
