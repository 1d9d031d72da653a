"""The automaton's sigma and c against the theory as the initial slope k A falls (knobs/<point>/slope-*.json):
the finite-amplitude bias left by the antithetic pairs goes as (k A)^2.
usage: python3 slope_convergence.py POINT [POINT ...]   (e.g. venus-500 venus-200; writes slope.png, slope.txt)"""
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
lines = ["initial slope k A against the theory (exponential lag); errors: one standard error of 8 antithetic members"]
for point in sys.argv[1:]:
    rows = []
    for path in glob.glob(os.path.join(here, "knobs", point, "slope-*.json")):
        j = json.load(open(path))
        rows.append((j["slope"], j))
    rows.sort(key=lambda r: r[0])
    if not rows:
        continue
    x = [s * s for s, _ in rows]
    ds = [100 * (j["sigma"] / j["sigma_theory"] - 1) for _, j in rows]
    es = [100 * j["sigma_err"] / abs(j["sigma_theory"]) for _, j in rows]
    dc = [100 * (j["c"] / j["c_theory"] - 1) for _, j in rows]
    ec = [100 * j["c_err"] / abs(j["c_theory"]) for _, j in rows]
    axes[0].errorbar(x, ds, yerr=es, marker="o", capsize=3, label=point)
    axes[1].errorbar(x, dc, yerr=ec, marker="o", capsize=3, label=point)
    for (s, j), a, b, c, d in zip(rows, ds, es, dc, ec):
        lines.append(f"{point:10} k A = {s:<6g} sigma {a:+6.1f} +- {b:4.1f} %   c {c:+6.2f} +- {d:4.2f} %")
for ax, name in zip(axes, ("sigma", "c")):
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("(k A)^2")
    ax.set_ylabel(f"{name} / theory - 1 (%)")
    ax.legend()
fig.suptitle("automaton against the linear theory: the bias of the initial amplitude")
fig.tight_layout()
fig.savefig(os.path.join(here, "slope.png"), dpi=120)
open(os.path.join(here, "slope.txt"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
