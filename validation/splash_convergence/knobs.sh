#!/usr/bin/env bash
# One knob of the automaton at a time, from its defaults, at one point of validation/splash_agreement:
#   bash knobs.sh PLANET LAMBDA        (e.g. mars 150, the point furthest from the theory)
# Knobs: initial slope k A (0.005 to 0.04; a finite-amplitude bias grows as (k A)^2), lattice spacing
# (0.25 and 1 d), flight density (64 and 1 grains per d), grain quantum (0.0025 and 0.0005 d), bed refresh
# (1: strictly sequential landings), no angle-of-repose relaxation, a domain of twice the length, the
# surface that landings see averaged over 4 cells (the bed's grain-scale roughness smoothed away). Each point: 8 antithetic members (seed 7, one round) against
# `ripples dispersion --lag exponential`.
# Outputs (committed): knobs/<planet>-<lambda>/<knob>.json (the --summary of each) and
# knobs/<planet>-<lambda>.txt. Finished points are skipped: a killed run resumes. PLOT_ONLY=1
# tabulates what is there (a knob that failed shows its message; remove its .err to retry).
# THREADS (default 2) sets the automaton's threads; KNOBS="defaults dx-0.25" runs a subset in that order.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
planet=${1:?usage: knobs.sh PLANET LAMBDA}
lambda=${2:?usage: knobs.sh PLANET LAMBDA}
[[ -f $root/params/$planet.toml ]] || { echo "knobs.sh: no params/$planet.toml" >&2; exit 2; }
out=$here/knobs/$planet-$lambda
mkdir -p "$out"
declare -A knobs=([defaults]="" [slope-0.005]="--slope 0.005" [slope-0.01]="--slope 0.01" [slope-0.02]="--slope 0.02" [slope-0.04]="--slope 0.04" [dx-0.25]="--dx 0.25"
                  [density-64]="--flight-density 64" [density-1]="--flight-density 1" [dx-1]="--dx 1" [quantum-0.001]="--quantum 0.001" [refresh-1]="--bed-refresh 1"
                  [quantum-0.0025]="--quantum 0.0025" [quantum-0.0005]="--quantum 0.0005" [repose-0]="--repose-slope 0"
                  [length-2x]="--length $((2 * ((1000 + lambda - 1) / lambda) * lambda))"
                  [smoothed-4]="--surface smoothed --window 4")
order=${KNOBS:-"defaults slope-0.005 slope-0.01 slope-0.02 quantum-0.0005 quantum-0.0025 smoothed-4 dx-1 density-64 length-2x repose-0 dx-0.25 slope-0.04 refresh-1 density-1"}
[[ -n ${PLOT_ONLY:-} ]] || for name in $order; do
  [[ -s $out/$name.json || -s $out/$name.err ]] && continue
  # shellcheck disable=SC2086
  if "$bin" splash --params "$root/params/$planet.toml" --lambda "$lambda" --members 8 --target-error 0 --seed 7 --threads "${THREADS:-2}" \
    --summary ${knobs[$name]} 2> "$out/$name.err" > "$out/$name.json.tmp"; then
    mv "$out/$name.json.tmp" "$out/$name.json"
    rm -f "$out/$name.err"
    echo "knobs.sh: $planet $lambda d, $name done" >&2
  else
    rm -f "$out/$name.json.tmp"
    echo "knobs.sh: $planet $lambda d, $name failed: $(tail -1 "$out/$name.err")" >&2
  fi
done
"$py" - "$out" "$order" "$planet" "$lambda" <<'PY' | tee "$out.txt"
import json, os, sys
out, order, planet, lam = sys.argv[1], sys.argv[2].split(), sys.argv[3], sys.argv[4]
print(f"{planet}, lambda = {lam} d, 8 antithetic members (seed 7), one knob changed from the defaults; z = (splash - theory) / standard error")
print(f"{'knob':16} {'sigma/theory-1':>14} {'z_sigma':>8} {'c':>8} {'+-':>7} {'c/theory-1':>10} {'z_c':>6}")
j = None
for n in order:
    p = os.path.join(out, n + ".json")
    if not os.path.exists(p):
        if os.path.exists(os.path.join(out, n + ".json.tmp")):
            print(f"{n:16} running")
        elif os.path.exists(os.path.join(out, n + ".err")):
            lines = open(os.path.join(out, n + ".err")).read().strip().splitlines()
            print(f"{n:16} failed: " + (lines[-1] if lines else "(no message)"))
        continue
    j = json.load(open(p))
    print(f"{n:16} {100 * (j['sigma'] / j['sigma_theory'] - 1):+13.1f}% {(j['sigma'] - j['sigma_theory']) / j['sigma_err']:+8.1f} "
          f"{j['c']:+8.4f} {j['c_err']:7.4f} {100 * (j['c'] / j['c_theory'] - 1):+9.2f}% {(j['c'] - j['c_theory']) / j['c_err']:+6.1f}")
if j:
    print(f"theory (exponential lag): sigma = {j['sigma_theory']:.4e} phi0/d, c = {j['c_theory']:+.4f} phi0")
PY
