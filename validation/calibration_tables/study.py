#!/usr/bin/env python3
"""Why the dispersion relation from a calibration's tables differs from that of its power-law fits
(validation/calibration_tables): (1) on the DEM calibrations, each table column replaced by its fit
on the same grid, one at a time, and cot theta's fit in ranges of l; (2) on synthetic calibrations
of DEM size from known power laws, the scatter and bias of the table path against the fits' and the
truth's, raw and with the table's columns smoothed (Gaussian in ln l, weighted by the bins' counts,
bandwidths h); (3) the DEM's tabulated cot theta, n_up and P0 against their fits.
usage: study.py OUT_DIR RIPPLES_BINARY"""
import json
import math
import os
import subprocess
import sys
import tomllib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

out_dir, binary = sys.argv[1:3]
root = os.path.normpath(os.path.join(out_dir, "..", ".."))
work = os.path.join(out_dir, "cache")
os.makedirs(work, exist_ok=True)
version = subprocess.run([binary, "--version"], capture_output=True, text=True).stdout.strip()
COLS = ("P0", "n_up", "eps", "cot_theta")


def fits_on(l, p):
    return {"P0": [x ** (p["alpha"] - 1) * math.exp(-x / p["mu"]) for x in l], "n_up": [x ** p["gamma_n"] for x in l],
            "eps": [p["eps_1d"] * x ** p["gamma_eps"] for x in l], "cot_theta": [p["cot_theta_1d"] * x ** p["gamma_theta"] for x in l]}


def write(path, transport, table):
    with open(path, "w") as f:
        f.write("[transport]\n" + "".join(f"{k} = {v!r}\n" for k, v in transport.items()))
        f.write("[table]\n" + "".join(f"{k} = [{', '.join(repr(float(x)) for x in v)}]\n" for k, v in table.items()))


def summary(path, laws="table"):
    r = subprocess.run([binary, "dispersion", "--params", path, "--laws", laws, "--summary"], capture_output=True, text=True)
    if r.returncode:
        return None
    j = json.loads(r.stdout)
    return j["lambda_max"], j["sigma_max"], j["c_at_lambda_max"]


def show(s):
    return "no maximum" if s is None or s[0] is None else f"{s[0]:7.0f} {s[1]:10.3g} {s[2]:+8.3f}"


def smooth(table, h):
    """Each column averaged over neighbouring bins with weights count * exp(-(ln l - ln l')^2 / 2 h^2)."""
    if h == 0:
        return table
    ll = np.log(table["l"])
    w = np.exp(-0.5 * ((ll[:, None] - ll[None, :]) / h) ** 2) * np.array(table["count"])[None, :]
    w /= w.sum(axis=1, keepdims=True)
    out = dict(table)
    for c in COLS:
        v = np.array(table[c])
        out[c] = list(np.exp(w @ np.log(v))) if c == "P0" else list(w @ v)  # P0 spans decades: smoothed in log
    return out


lines = [f"ripples {version}: tables against fits (validation/calibration_tables/run.sh)", ""]
# (1) the DEM calibrations
lines.append("(1) DEM calibrations: dispersion (first-order lag) from the tables with one column replaced by its fit")
lines.append(f"{'variant':34} {'lambda_max':>7} {'sigma_max':>10} {'c':>8}")
dem = {}
for planet in ("earth", "venus", "titan"):
    path = os.path.join(root, "params", f"{planet}-dem.toml")
    d = tomllib.load(open(path, "rb"))
    t, p = d["table"], d["transport"]
    base = {k: t[k] for k in ("l", *COLS, "count")}
    fit = fits_on(t["l"], p)
    dem[planet] = (t, p, fit)
    lines.append(f"== {planet} ({int(sum(t['count']))} hops)")
    variants = [("tables", base)]
    for c in COLS:
        variants.append((f"fit for {c}", {**base, c: fit[c]}))
    for c in COLS:
        variants.append((f"only {c} from the table", {**base, **{o: fit[o] for o in COLS if o != c}}))
    variants.append(("every column from the fits", {**base, **fit}))
    for lo, hi in ((0, 10), (10, 50), (50, 500), (500, 1e9)):
        cot = [f if lo <= x < hi else v for x, v, f in zip(t["l"], t["cot_theta"], fit["cot_theta"])]
        variants.append((f"cot theta's fit for {lo:g} <= l < {hi:g} d", {**base, "cot_theta": cot}))
    for name, table in variants:
        f = os.path.join(work, f"{planet}-{len(lines)}.toml")
        write(f, p, table)
        lines.append(f"{name:34} {show(summary(f))}")
    lines.append(f"{'power-law fits':34} {show(summary(path, 'power-law'))}")

# (2) synthetic calibrations of DEM size
sets = int(os.environ.get("SETS", "20"))
lines += ["", f"(2) {sets} synthetic calibrations of params/earth.toml at DEM size (11,204 impacts on 500 d, calibrate's DEM-like defaults)"]
truth = summary(os.path.join(root, "params", "earth.toml"), "power-law")
rows = {"fits": []}
bandwidths = (0, 0.3, 0.6, 1.0)
for h in bandwidths:
    rows[f"tables h={h:g}"] = []
for seed in range(1, sets + 1):
    f = os.path.join(work, f"synthetic-{seed}.toml")
    if not os.path.exists(f):
        subprocess.run([binary, "calibrate", "--synthetic", os.path.join(root, "params", "earth.toml"), "--impacts", "11204", "--length", "500",
                        "--bootstrap", "0", "--seed", str(seed), "--out", f], check=True, capture_output=True)
    rows["fits"].append(summary(f, "power-law"))
    d = tomllib.load(open(f, "rb"))
    for h in bandwidths:
        g = os.path.join(work, f"synthetic-{seed}-h{h:g}.toml")
        write(g, d["transport"], smooth({k: d["table"][k] for k in ("l", *COLS, "count")}, h))
        rows[f"tables h={h:g}"].append(summary(g))
lines.append(f"truth (the input laws): lambda_max {truth[0]:.0f} d, sigma_max {truth[1]:.3g}, c {truth[2]:+.3f}")
lines.append(f"{'path':14} {'lambda_max mean +- sd (bias)':>30} {'sigma_max mean +- sd (bias)':>34} {'c mean +- sd':>18}")
with open(os.path.join(out_dir, "synthetic.csv.tmp"), "w") as csv:
    csv.write(f"# ripples {version}: synthetic calibrations of params/earth.toml (11,204 impacts), table path vs fits\n")
    csv.write("# units: lambda_max in d, sigma_max in phi0/d, c in phi0; h: smoothing bandwidth in ln l (0 = raw bins)\n")
    csv.write("path,seed,lambda_max,sigma_max,c_at_lambda_max\n")
    for name, vals in rows.items():
        ok = [v for v in vals if v and v[0] is not None]
        for seed, v in enumerate(vals, 1):
            csv.write(f"{name},{seed}," + (",".join(f"{x:.6g}" for x in v) if v and v[0] is not None else "nan,nan,nan") + "\n")
        a = np.array(ok)
        lines.append(f"{name:14} {a[:, 0].mean():8.0f} +- {a[:, 0].std(ddof=1):4.0f} ({a[:, 0].mean() / truth[0] - 1:+6.1%})"
                     f" {a[:, 1].mean():12.3g} +- {a[:, 1].std(ddof=1):8.2g} ({a[:, 1].mean() / truth[1] - 1:+6.1%})"
                     f" {a[:, 2].mean():+8.3f} +- {a[:, 2].std(ddof=1):.3f}   ({len(ok)} of {len(vals)} with a maximum)")
os.replace(os.path.join(out_dir, "synthetic.csv.tmp"), os.path.join(out_dir, "synthetic.csv"))
text = "\n".join(lines) + "\n"
open(os.path.join(out_dir, "study.txt.tmp"), "w").write(text)
os.replace(os.path.join(out_dir, "study.txt.tmp"), os.path.join(out_dir, "study.txt"))
print(text, end="")

# (3) the DEM's measured functions against their fits
fig, ax = plt.subplots(1, 3, figsize=(12, 3.6))
for planet, (t, p, fit) in dem.items():
    l = np.array(t["l"])
    line = ax[0].loglog(l, t["cot_theta"], "o", ms=3, label=f"{planet} table")[0]
    ax[0].loglog(l, fit["cot_theta"], "-", color=line.get_color(), label=f"{planet} fit")
    ax[1].loglog(l, t["n_up"], "o", ms=3, color=line.get_color())
    ax[1].loglog(l, np.array(fit["n_up"]) * np.sum(np.array(t["n_up"]) * t["count"]) / np.sum(np.array(fit["n_up"]) * t["count"]), "-",
                 color=line.get_color())
    ax[2].loglog(l, t["count"], "o-", ms=3, color=line.get_color())
ax[0].set_ylabel("cot theta")
ax[1].set_ylabel("n_up (fit scaled to the table's mean)")
ax[2].set_ylabel("hops per bin")
for a in ax:
    a.set_xlabel("hop length l (d)")
ax[0].legend(fontsize=7)
fig.suptitle(f"DEM calibrations: tables (points) against power-law fits (lines); ripples {version}", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "tables.png.tmp.png"), dpi=120)
os.replace(os.path.join(out_dir, "tables.png.tmp.png"), os.path.join(out_dir, "tables.png"))
