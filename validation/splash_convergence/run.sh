#!/usr/bin/env bash
# Issue 3, item 2: convergence of the automaton to the linear theory as the resolution is
# refined. Earth, lambda = 1000 d (and 250 d): sigma and c against the grain quantum q, for the
# linear surface (default), a smoothed surface (5 cells) and the cell surface.
# Outputs (committed): convergence.csv, convergence.png.  Rerun: bash validation/splash_convergence/run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
out=$here/convergence.csv
{
  echo "# ripples $("$bin" --version) splash convergence study; params/earth.toml; 8 members, seed 1, duration 1/sigma_max"
  echo "# units: lambda, quantum in d; sigma in phi0/d; c in phi0"
  echo "lambda,surface,window,quantum,sigma,sigma_err,c,c_err,sigma_theory,c_theory"
} > "$out.tmp"
for lambda in 1000 250; do
  for spec in "linear 1" "smoothed 5" "cell 1"; do
    set -- $spec
    [[ $lambda == 250 && $1 != linear ]] && continue
    for q in 0.1 0.05 0.02 0.01 0.005; do
      [[ $1 != linear && ( $q == 0.005 || $q == 0.1 ) ]] && continue
      j=$("$bin" splash --params "$root/params/earth.toml" --lambda $lambda --members 8 --quantum $q --surface $1 \
            --window $2 --seed 1 --summary 2>/dev/null)
      "$py" -c "import json,sys; j=json.loads(sys.argv[1]); print(','.join(str(x) for x in [$lambda,'$1',$2,$q,j['sigma'],j['sigma_err'],j['c'],j['c_err'],j['sigma_theory'],j['c_theory']]))" "$j" >> "$out.tmp"
      tail -1 "$out.tmp"
    done
  done
done
mv "$out.tmp" "$out"
"$py" - "$here" <<'PY'
import os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
here = sys.argv[1]
rows = [l.strip().split(",") for l in open(os.path.join(here, "convergence.csv")) if not l.startswith("#")][1:]
fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
for col, lam in enumerate(("1000", "250")):
    for surf, mark in (("linear", "o-"), ("smoothed", "s--"), ("cell", "^:")):
        r = [x for x in rows if x[0] == lam and x[1] == surf]
        if not r:
            continue
        q = np.array([float(x[3]) for x in r])
        s, se, st = (np.array([float(x[i]) for x in r]) for i in (4, 5, 8))
        c, ce, ct = (np.array([float(x[i]) for x in r]) for i in (6, 7, 9))
        axes[0, col].errorbar(q, s / st, yerr=se / abs(st), fmt=mark, label=surf, capsize=2)
        axes[1, col].errorbar(q, c - ct, yerr=ce, fmt=mark, label=surf, capsize=2)
    axes[0, col].axhline(1, color="k", lw=0.8)
    axes[1, col].axhline(0, color="k", lw=0.8)
    axes[0, col].set_title(f"Earth, lambda = {lam} d")
    axes[0, col].set_ylabel(r"$\sigma_{splash}/\sigma_{theory}$")
    axes[1, col].set_ylabel(r"$c_{splash}-c_{theory}$ ($\varphi_0$)")
    axes[1, col].set_xlabel("grain quantum q (d)")
    for ax in axes[:, col]:
        ax.set_xscale("log"); ax.grid(alpha=0.3); ax.legend(fontsize=8)
fig.suptitle("splash automaton: convergence to the linear theory (exponential lag) as q -> 0", fontsize=10)
fig.tight_layout(); fig.savefig(os.path.join(here, "convergence.png"), dpi=130)
PY
echo "wrote $out and convergence.png"
