#!/usr/bin/env python3
"""Compare a DEM calibration with Table M1 (validation/dem_calibration): fitted exponents with
bootstrap errors, <l>, mean lag, <n_up>; the dispersion relation from the calibrated tables and
from the fits next to Table M1's (dispersion.png).
usage: compare_calibration.py VALIDATION_DIR CALIBRATED.toml"""
import json
import os
import sys
import tomllib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read_csv(path):
    """A ripples CSV: '#' header lines, then a row of column names."""
    import io
    lines = [line for line in open(path) if not line.startswith("#")]
    return np.genfromtxt(io.StringIO("".join(lines)), delimiter=",", names=True)

here, calibrated = sys.argv[1], sys.argv[2]
cal = json.load(open(os.path.join(here, "earth", "calibration.json")))
run = json.load(open(os.path.join(here, "earth", "summary.json")))
toml = tomllib.load(open(calibrated, "rb"))
m1 = {"mu": 750, "alpha": 0.0, "gamma_n": 0.4, "gamma_eps": 0.25, "eps_1d": 1.0, "gamma_theta": 0.24, "cot_theta_1d": 0.95}
print("Earth conditions (rho_p/rho_f = 2000, Ga = 10, Theta = 0.017): DEM calibration vs Table M1")
print(f"run: L = 500 d, {run['time']:.0f} sqrt(d/g) of transport, {run['grains']} grains, {run['loop_seconds'] / 60:.1f} min loop time "
      f"({run['particle_steps_per_second'] / 1e6:.1f} M particle-steps/s, {run['mean_awake']:.0f} grains awake on average), "
      f"max overlap {run['max_overlap']:.4f} d, {run['moving_grains_per_area']:.4f} moving grains per d^2")
print(f"events: {cal['impacts']} impacts ending complete hops, {cal['liftoffs']} lift-offs ({cal['unlinked_liftoffs']} unlinked, "
      f"{cal['rebounds']} rebounds); phi0 = {cal['phi0']:.3g} impacts per d per sqrt(d/g)\n")
print(f"{'quantity':16s} {'DEM calibration':>22s} {'Table M1':>10s}")
for k in ["mu", "alpha", "gamma_n", "gamma_eps", "eps_1d", "gamma_theta", "cot_theta_1d"]:
    print(f"{k:16s} {cal[k]:12.3f} +- {cal[k + '_stderr']:7.3f} {m1[k]:10.3g}")
print(f"{'<l> (d)':16s} {cal['mean_hop']:22.1f} {'~100':>10s}")
print(f"{'mean lag (d)':16s} {cal['mean_lag']:22.2f} {'~2':>10s}")
print(f"{'<n_up>':16s} {cal['mean_replacement']:22.3f} {'1':>10s}   (deviation {cal['mean_replacement'] - 1:+.3f})")

curves = {}
print(f"\n{'dispersion from':28s} {'lambda_max (d)':>15s} {'sigma_max (phi0/d)':>19s} {'c(lambda_max) (phi0)':>21s}")
for name, label in [("table", "calibrated tables"), ("power-law", "calibrated power-law fits"), ("table-m1", "Table M1 power laws")]:
    s = json.load(open(os.path.join(here, f"dispersion_{name}.json")))
    print(f"{label:28s} {s['lambda_max']:15.0f} {s['sigma_max']:19.3g} {s['c_at_lambda_max']:+21.4f}")
    curves[label] = read_csv(os.path.join(here, f"dispersion_{name}.csv"))

fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
for (label, d), style in zip(curves.items(), ["o", "-", "--"]):
    kw = dict(ms=3) if style == "o" else dict(lw=1.3)
    ax[0].semilogx(d["lambda"], d["sigma"], style, label=label, **kw)
    ax[1].semilogx(d["lambda"], d["c"], style, label=label, **kw)
ax[0].axhline(0, color="grey", lw=0.6)
ax[1].axhline(0, color="grey", lw=0.6)
ax[0].set_xlabel("$\\lambda$ (d)")
ax[0].set_ylabel("$\\sigma$ ($\\varphi_0/d$)")
ax[1].set_xlabel("$\\lambda$ (d)")
ax[1].set_ylabel("$c$ ($\\varphi_0$)")
ax[0].legend(fontsize=8, frameon=False)
fig.suptitle("Earth: dispersion relation from the DEM calibration (tabulated and fitted) and from Table M1", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(here, "dispersion.png"), dpi=120)
