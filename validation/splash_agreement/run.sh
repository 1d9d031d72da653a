#!/usr/bin/env bash
# Issue 3, item 4: sigma and c from the automaton (default effort: antithetic pairs in rounds of 8 until
# sigma_err <= 5 % of the analytic sigma_max, at most 64) against
# `ripples dispersion --lag exponential`, Earth, Venus and Mars, 150 <= lambda <= 1000 d.
# PASS: |d sigma| <= 0.15 sigma_max, |d c| <= 0.05 phi0 and sigma_err <= 0.05 sigma_max.
# Outputs (committed): agreement.csv, agreement.txt, agreement.png.  Rerun: bash validation/splash_agreement/run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
out=$here/agreement.csv
{
  echo "# ripples $("$bin" --version) splash vs dispersion --lag exponential; default effort (--target-error 0.05), seed 1, default resolution, 2 threads"
  echo "# units: lambda in d; sigma in phi0/d; c in phi0"
  echo "planet,lambda,sigma,sigma_err,c,c_err,sigma_theory,c_theory,sigma_max_theory,seconds,members"
} > "$out.tmp"
for planet in earth venus mars; do
  smax=$("$bin" dispersion --params "$root/params/$planet.toml" --lag exponential --summary | "$py" -c "import json,sys; print(json.load(sys.stdin)['sigma_max'])")
  for lambda in 150 200 300 500 1000; do
    start=$(date +%s.%N)
    j=$("$bin" splash --params "$root/params/$planet.toml" --lambda $lambda --seed 1 --summary 2>/dev/null)
    secs=$(echo "$(date +%s.%N) - $start" | bc)
    "$py" -c "import json,sys; j=json.loads(sys.argv[1]); print(','.join(str(x) for x in ['$planet',$lambda,j['sigma'],j['sigma_err'],j['c'],j['c_err'],j['sigma_theory'],j['c_theory'],$smax,'%.1f'%$secs,j['members']]))" "$j" >> "$out.tmp"
    tail -1 "$out.tmp"
  done
done
mv "$out.tmp" "$out"
"$py" - "$here" <<'PY' | tee "$here/agreement.txt"
import os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
here = sys.argv[1]
rows = [l.strip().split(",") for l in open(os.path.join(here, "agreement.csv")) if not l.startswith("#")][1:]
print(f"{'planet':7} {'lambda':>6} {'sigma':>10} {'+-':>9} {'err/smax':>8} {'theory':>10} {'|ds|/smax':>9} {'c':>8} {'+-':>7} {'theory':>8} {'|dc|':>6} {'members':>7} {'s':>5}  result")
fails = 0
for r in rows:
    p, lam = r[0], float(r[1])
    s, se, c, ce, st, ct, smax, secs, members = map(float, r[2:])
    ok = abs(s - st) <= 0.15 * smax and abs(c - ct) <= 0.05 and se <= 0.05 * smax * (1 + 1e-9)
    fails += not ok
    print(f"{p:7} {lam:6.0f} {s:10.3e} {se:9.1e} {se/smax:8.3f} {st:10.3e} {abs(s-st)/smax:9.3f} {c:+8.4f} {ce:7.4f} {ct:+8.4f} {abs(c-ct):6.3f} {members:7.0f} {secs:5.0f}  {'PASS' if ok else 'FAIL'}")
print("PASS: |d sigma| <= 0.15 sigma_max, |d c| <= 0.05 phi0 and sigma_err <= 0.05 sigma_max")
print(f"{len(rows) - fails} passed, {fails} failed; seconds: median {sorted(float(r[9]) for r in rows)[len(rows)//2]:.0f}, max {max(float(r[9]) for r in rows):.0f}")
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
colours = {"earth": "tab:blue", "venus": "goldenrod", "mars": "tab:red"}
for p in colours:
    r = [x for x in rows if x[0] == p]
    lam = np.array([float(x[1]) for x in r])
    v = np.array([[float(y) for y in x[2:9]] for x in r])
    a.errorbar(lam, v[:, 0] / v[0, 6], yerr=v[:, 1] / v[0, 6], fmt="o", color=colours[p], label=f"{p} splash", capsize=2)
    a.plot(lam, v[:, 4] / v[0, 6], "-", color=colours[p], label=f"{p} theory")
    b.errorbar(lam, v[:, 2], yerr=v[:, 3], fmt="o", color=colours[p], capsize=2)
    b.plot(lam, v[:, 5], "-", color=colours[p])
a.set_ylabel(r"$\sigma/\sigma_{max}$"); b.set_ylabel(r"$c/\varphi_0$")
for ax in (a, b):
    ax.set_xscale("log"); ax.set_xlabel(r"$\lambda/d$"); ax.grid(alpha=0.3)
a.legend(fontsize=7)
fig.suptitle("splash automaton (points, default effort) vs dispersion --lag exponential (lines)", fontsize=10)
fig.tight_layout(); fig.savefig(os.path.join(here, "agreement.png"), dpi=130)
PY
