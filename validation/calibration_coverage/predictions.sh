#!/usr/bin/env bash
# Coverage of the prediction intervals of `ripples dispersion --summary` (percentiles over a
# calibration's [replicates], its block-bootstrap refits): on the data sets of run.sh (same
# settings, declustered estimator, 100 bootstrap resamples), the 68 % and 95 % intervals of
# lambda_max, sigma_max, c_at_lambda_max and lambda_marginal against the prediction of the truth
# (the laws run.sh's long run holds, cache/truth-<planet>.json, over the calibrated range l >= 0.1 d:
# Venus' Table M1 law from l = 0 has 10 % of its hops below, and c(lambda_max) -0.326 phi0 instead of
# -0.349 over l >= 0.1 d). Accepted: the 95 % intervals
# contain the truth in 90-99 % of the sets, the 68 % ones in 58-78 %.
# Outputs (committed): predictions.csv (one row per data set), predictions.txt. Calibrated files
# are kept in cache/params/ (not in git: 3 MB, remade in about 2 min) and skipped: a killed run
# resumes. SETS=N for N sets per planet.
# Rerun: bash validation/calibration_coverage/predictions.sh   (after run.sh; about 3 min on one core)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
cache=$here/cache/params
mkdir -p "$cache"
declare -A density=([earth]=0.089 [venus]=0.052)
common() { echo --length 500 --flight-density "${density[$1]}" --ejection-delay 1 --burst-amplitude 0.45 --burst-time 8 --angle-scatter 0.4; }
for planet in earth venus; do
  [[ -s $here/cache/truth-$planet.json ]] || { echo "predictions: run run.sh first (cache/truth-$planet.json)" >&2; exit 2; }
  for seed in $(seq 1 "${SETS:-100}"); do
    file=$cache/$planet-$seed.toml
    [[ -s $file ]] && continue
    # shellcheck disable=SC2046
    "$bin" calibrate --synthetic "$root/params/$planet.toml" --impacts 10000 $(common "$planet") --bootstrap 100 --seed "$seed" \
      --attribution declustered --window-dx 40 --out "$file" > /dev/null
  done
done
"$py" - "$here" "$root" "$bin" <<'PY' | tee "$here/predictions.txt"
import json, os, re, subprocess, sys
here, root, binary = sys.argv[1:4]
version = subprocess.run([binary, "--version"], capture_output=True, text=True).stdout.strip()
keys = ["lambda_max", "sigma_max", "c_at_lambda_max", "lambda_marginal"]
def summary(path):
    return json.loads(subprocess.run([binary, "dispersion", "--params", path, "--summary"], capture_output=True, text=True, check=True).stdout)
rows, table = [], {}
for planet in ("earth", "venus"):
    truth = json.load(open(os.path.join(here, "cache", f"truth-{planet}.json")))
    text = open(os.path.join(root, "params", f"{planet}.toml")).read()
    for k, v in truth.items():  # the truth's laws in the planet's file
        if k.startswith("true_") and k != "true_mean_replacement":
            text = re.sub(rf"^{k[5:]} = .*$", f"{k[5:]} = {v!r}", text, count=1, flags=re.M)
    # over the calibrated range: the calibration's laws start at its shortest hop (>= --min-hop 0.1 d)
    text = re.sub(r"^l_min = .*$", "l_min = 0.1", text, count=1, flags=re.M)
    path = os.path.join(here, "cache", f"truth-{planet}.toml")
    open(path, "w").write(text)
    true = summary(path)
    sets = sorted(f for f in os.listdir(os.path.join(here, "cache", "params")) if f.startswith(planet + "-"))
    hits = {k: [0, 0, 0] for k in keys}
    for name in sets:
        est = summary(os.path.join(here, "cache", "params", name))
        row = [planet, name.split("-")[1].split(".")[0]]
        for k in keys:
            iv = est["intervals"][k]
            if "p95" not in iv:
                row += ["nan"] * 5
                continue
            hits[k][0] += 1
            hits[k][1] += iv["p68"][0] <= true[k] <= iv["p68"][1]
            hits[k][2] += iv["p95"][0] <= true[k] <= iv["p95"][1]
            row += [f"{true[k]:.6g}", *(f"{x:.6g}" for x in iv["p68"] + iv["p95"])]
        rows.append(row)
    table[planet] = (len(sets), hits, true)
with open(os.path.join(here, "predictions.csv.tmp"), "w") as f:
    f.write(f"# ripples {version}: prediction intervals of dispersion --summary on synthetic calibrations (predictions.sh)\n")
    f.write("# units: lambda in d, sigma in phi0/d, c in phi0; per quantity: the truth's value, p68 lo, hi, p95 lo, hi\n")
    f.write("planet,seed," + ",".join(f"{k}_true,{k}_p68_lo,{k}_p68_hi,{k}_p95_lo,{k}_p95_hi" for k in keys) + "\n")
    for r in rows:
        f.write(",".join(r) + "\n")
os.replace(os.path.join(here, "predictions.csv.tmp"), os.path.join(here, "predictions.csv"))
print(f"ripples {version}: coverage of dispersion --summary's intervals (percentiles over [replicates])")
fails = 0
for planet, (n, hits, true) in table.items():
    print(f"{planet}: {n} data sets of 10,000 impacts; truth: " + ", ".join(f"{k} {true[k]:.4g}" for k in keys))
    for k in keys:
        m, h68, h95 = hits[k]
        ok = m >= 20 and 0.90 <= h95 / m <= 0.99 and 0.58 <= h68 / m <= 0.78
        fails += not ok
        print(f"  {k:16} 68 %: {h68 / max(m, 1):5.2f}   95 %: {h95 / max(m, 1):5.2f}   ({m} sets with a value)  {'PASS' if ok else 'FAIL'}")
print(f"{'all pass' if fails == 0 else f'{fails} fail'} (accepted: 95 % intervals cover 90-99 %, 68 % ones 58-78 %)")
PY
