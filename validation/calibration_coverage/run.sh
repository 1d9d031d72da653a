#!/usr/bin/env bash
# Coverage of the calibration's 95 % intervals (fit +- 1.96 block-bootstrap standard errors) on
# synthetic crossing events of DEM-like difficulty and size, from known laws: 100 independent
# data sets at each of two conditions,
#   earth: params/earth.toml, 0.089 grains in flight per d (the DEM's Earth, validation/dem_model),
#   venus: params/venus.toml, 0.052 grains per d (validation/dem_calibration's Venus run),
# each 10,000 impacts on a 500 d bed (the DEM calibration runs hold 3,600-11,200), ejecta up to
# 1 sqrt(d/g) after their impact, transport in bursts (log amplitude 0.45, correlation time 8
# sqrt(d/g), the DEM's Fano factor), 40 % angle scatter; 100 bootstrap resamples; the declustered
# estimator with a 40 d window, and the paper's rule (most energetic impactor, 20 d) for comparison.
# The truth is what such events hold: the laws fitted alike (same bins and range) to the
# generator's own record of each impact's ejecta and lags, from one long run at the same settings
# (1,000,000 impacts, seed 1000; cache/truth-<planet>.json), within its errors of the input laws.
# Accepted: every parameter's intervals contain the truth in 90-99 % of the data sets.
# Outputs (committed): runs.csv (one row per data set and estimator), coverage.txt. Finished data
# sets are kept in cache/ and skipped: a killed run resumes. PLOT_ONLY=1 tabulates cache/.
# SETS=N measures N data sets per condition instead of 100 (20 or more: the acceptance counts).
# Rerun: bash validation/calibration_coverage/run.sh     (about 6 min on one core)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
cache=$here/cache
mkdir -p "$cache"
declare -A density=([earth]=0.089 [venus]=0.052)
declare -A estimator=([declustered]="--attribution declustered --window-dx 40" [most-energetic]="--attribution most-energetic --window-dx 20")
common() { echo --length 500 --flight-density "${density[$1]}" --ejection-delay 1 --burst-amplitude 0.45 --burst-time 8 --angle-scatter 0.4; }
[[ -n ${PLOT_ONLY:-} ]] || for planet in earth venus; do
  truth=$cache/truth-$planet.json
  if [[ ! -s $truth ]]; then
    # shellcheck disable=SC2046
    "$bin" calibrate --synthetic "$root/params/$planet.toml" --impacts 1000000 $(common "$planet") --bootstrap 0 --seed 1000 \
      --attribution most-recent --summary > "$truth.tmp"
    mv "$truth.tmp" "$truth"
  fi
  for est in declustered most-energetic; do
    for seed in $(seq 1 "${SETS:-100}"); do
      file=$cache/$planet-$est-$seed.json
      [[ -s $file ]] && continue
      # shellcheck disable=SC2086
      # shellcheck disable=SC2046
      "$bin" calibrate --synthetic "$root/params/$planet.toml" --impacts 10000 $(common "$planet") --bootstrap 100 --seed "$seed" \
        ${estimator[$est]} --summary > "$file.tmp"
      mv "$file.tmp" "$file"
    done
    echo "coverage: $planet $est done" >&2
  done
done
"$py" - "$here" "$root" "$bin" <<'PY' | tee "$here/coverage.txt"
import json, os, subprocess, sys, tomllib
here, root, binary = sys.argv[1:4]
version = subprocess.run([binary, "--version"], capture_output=True, text=True).stdout.strip()
keys = ["mu", "alpha", "gamma_n", "gamma_eps", "eps_1d", "gamma_theta", "cot_theta_1d"]
rows = []
for name in sorted(os.listdir(os.path.join(here, "cache"))):
    if not name.endswith(".json") or name.startswith("truth-"):
        continue
    planet, rest = name[:-5].split("-", 1)
    est, seed = rest.rsplit("-", 1)
    rows.append((planet, est, int(seed), json.load(open(os.path.join(here, "cache", name)))))
rows.sort(key=lambda r: (r[0], r[1], r[2]))
inputs = {p: tomllib.load(open(os.path.join(root, "params", p + ".toml"), "rb"))["transport"] for p in ("earth", "venus")}
long_runs = {p: json.load(open(os.path.join(here, "cache", f"truth-{p}.json"))) for p in ("earth", "venus")}
truth = {p: {k: long_runs[p]["true_" + k] for k in keys} for p in ("earth", "venus")}
with open(os.path.join(here, "runs.csv.tmp"), "w") as f:
    f.write(f"# {version} calibrate --synthetic (validation/calibration_coverage/run.sh); z = (fit - truth) / stderr\n")
    f.write("planet,estimator,seed,block_time,blocks," + ",".join(f"{k},{k}_stderr,{k}_z" for k in keys) + "\n")
    for p, e, s, j in rows:
        f.write(f"{p},{e},{s},{j['bootstrap_block_time']:.4g},{j['bootstrap_blocks']}," +
                ",".join(f"{j[k]:.6g},{j[k + '_stderr']:.4g},{(j[k] - truth[p][k]) / j[k + '_stderr']:+.3f}" for k in keys) + "\n")
os.replace(os.path.join(here, "runs.csv.tmp"), os.path.join(here, "runs.csv"))
print(f"{version}: fraction of data sets whose 95 % interval (fit +- 1.96 stderr) holds the truth; mean z = (fit - truth)/stderr")
for p in ("earth", "venus"):
    print(f"truth {p} (input): " + ", ".join(f"{k} {truth[p][k]:.4g} ({inputs[p][k]:g})" for k in keys))
print(f"{'planet':6} {'estimator':15} {'sets':>4}  " + " ".join(f"{k:>14}" for k in keys))
fails = 0
for p in ("earth", "venus"):
    for e in ("declustered", "most-energetic"):
        r = [j for q, f, _, j in rows if q == p and f == e]
        if not r:
            continue
        cells = []
        for k in keys:
            z = [(j[k] - truth[p][k]) / j[k + "_stderr"] for j in r]
            cover = sum(abs(x) <= 1.96 for x in z) / len(z)
            ok = 0.90 <= cover <= 0.99 + 1e-9
            if e == "declustered":
                fails += not ok
            cells.append(f"{100 * cover:5.0f}% z{sum(z) / len(z):+5.1f}{'' if ok else '!'}")
        print(f"{p:6} {e:15} {len(r):4d}  " + " ".join(f"{c:>14}" for c in cells))
print("accepted (declustered): 90-99 % for every parameter ('!' marks the others); the paper's rule is shown for comparison")
print(f"declustered: {fails} parameter(s) outside 90-99 %")
PY
