#!/usr/bin/env python3
"""Compare DEM calibrations with Table M1 (validation/dem_calibration): fitted exponents with
bootstrap errors, <l>, mean lag, <n_up>, the cost of the runs; the dispersion relation from the
calibrated tables and from the fits next to Table M1's (dispersion_<planet>.png).
usage: compare.py VALIDATION_DIR"""
import io
import json
import os
import sys
import tomllib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from ripples_plot.tables import read_csv  # noqa: E402


here = sys.argv[1]
root = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
runs = {planet: os.path.join(here, planet) for planet in ("earth", "venus", "titan")}
keys = ["mu", "alpha", "gamma_n", "gamma_eps", "eps_1d", "gamma_theta", "cot_theta_1d"]
for planet, run_dir in runs.items():
    cal_path = os.path.join(here, f"{planet}_calibration.json")
    if not os.path.exists(cal_path):
        continue
    cal = json.load(open(cal_path))
    run = json.load(open(os.path.join(run_dir, "summary.json")))
    params = tomllib.load(open(os.path.join(root, "params", f"{planet}.toml"), "rb"))
    m1, pl = params["transport"], params["planet"]
    print(f"== {planet}: rho_p/rho_f = {pl['density_ratio']}, Ga = {pl['galileo']}, Theta = {run['shields']}")
    print(f"run: {run['grains']} grains, {run['time']:.0f} sqrt(d/g) of transport, {run['loop_seconds'] / 60:.1f} min of loop time, wall clock summed over its pieces "
          f"({run['particle_steps_per_second'] / 1e6:.0f} M particle-steps/s, {run['mean_awake']:.0f} grains awake on average), "
          f"max overlap {run['max_overlap']:.3f} d, {run['moving_grains_per_area']:.3f} moving grains per d^2")
    print(f"events: {cal['impacts']} impacts ending complete hops, {cal['liftoffs']} lift-offs ({cal['unlinked_liftoffs']} unlinked, "
          f"{cal['rebounds']} rebounds); phi0 = {cal['phi0']:.3g} impacts per d per sqrt(d/g)")
    print(f"{'quantity':14s} {'DEM calibration':>20s} {'Table M1':>9s}")
    for k in keys:
        z = (cal[k] - m1[k]) / cal[k + "_stderr"]
        print(f"{k:14s} {cal[k]:10.3f} +- {cal[k + '_stderr']:6.3f} {m1[k]:9.3g}   (Table M1 at {z:+.1f} standard errors)")
    z = (cal["gamma_n"] - m1["gamma_n"]) / cal["gamma_n_stderr"]
    verdict = "consistent with" if abs(z) <= 3 else "not consistent with"
    print(f"gamma_n, linking by the fitted branching model (no rule): {cal['gamma_n']:.3f} +- {cal['gamma_n_stderr']:.3f}, "
          f"{verdict} Table M1's {m1['gamma_n']:g} ({abs(z):.1f} standard errors)")
    alt_path = os.path.join(here, f"{planet}_calibration_most_energetic.json")
    if os.path.exists(alt_path):
        alt = json.load(open(alt_path))
        print(f"  (the paper's rule, most energetic impactor: gamma_n = {alt['gamma_n']:.3f} +- {alt['gamma_n_stderr']:.3f}, "
              f"gamma_eps = {alt['gamma_eps']:.3f} +- {alt['gamma_eps_stderr']:.3f}, eps_1d = {alt['eps_1d']:.3f} +- {alt['eps_1d_stderr']:.3f}, "
              f"<n_up> = {alt['mean_replacement']:.3f})")
    print(f"{'<l> (d)':14s} {cal['mean_hop']:20.1f} {'~100' if planet == 'earth' else '':>9s}")
    print(f"{'mean lag (d)':14s} {cal['mean_lag']:20.2f} {'~2':>9s}")
    print(f"{'<n_up>':14s} {cal['mean_replacement']:20.3f} {'1':>9s}   (deviation {cal['mean_replacement'] - 1:+.3f})")
    curves = {}
    print(f"{'dispersion from':28s} {'lambda_max (d)':>15s} {'sigma_max (phi0/d)':>19s} {'c(lambda_max) (phi0)':>21s}")
    for name, label in [("table", "calibrated tables"), ("power-law", "calibrated power-law fits"), ("table-m1", "Table M1 power laws")]:
        s = json.load(open(os.path.join(here, f"dispersion_{planet}_{name}.json")))
        print(f"{label:28s} {s['lambda_max']:15.0f} {s['sigma_max']:19.3g} {s['c_at_lambda_max']:+21.4f}")
        for key, unit in (("lambda_max", "d"), ("sigma_max", "phi0/d"), ("c_at_lambda_max", "phi0")):
            if key in (s.get("intervals") or {}):
                q = s["intervals"][key]
                print(f"{'':28s}   {key} 68 %: [{q['p68'][0]:.4g}, {q['p68'][1]:.4g}], 95 %: [{q['p95'][0]:.4g}, {q['p95'][1]:.4g}] {unit}")
        curves[label] = read_csv(os.path.join(here, f"dispersion_{planet}_{name}.csv"))
    print()
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    for (label, d), style in zip(curves.items(), ["o", "-", "--"]):
        kw = dict(ms=3) if style == "o" else dict(lw=1.3)
        line = ax[0].semilogx(d["lambda"], d["sigma"], style, label=label, **kw)[0]
        ax[1].semilogx(d["lambda"], d["c"], style, label=label, color=line.get_color(), **kw)
        if "sigma_p2_5" in d.dtype.names:  # percentiles over the calibration's bootstrap replicates: 95 % light, 68 % darker
            for q, (lo, hi), alpha in ((0, ("p2_5", "p97_5"), 0.15), (1, ("p16", "p84"), 0.3)):
                for a, key in ((ax[0], "sigma"), (ax[1], "c")):
                    a.fill_between(d["lambda"], d[f"{key}_{lo}"], d[f"{key}_{hi}"], color=line.get_color(), alpha=alpha, lw=0,
                                   label=(f"{label}: 68 %, 95 % intervals" if key == "sigma" and q == 1 else None))
    for a in ax:
        a.axhline(0, color="grey", lw=0.6)
        a.set_xlabel("$\\lambda$ (d)")
    top = max(float(np.nanmax(d["sigma"])) for d in curves.values())
    ax[0].set_ylim(-3 * top, 1.5 * top)  # the unstable band, not the strongly damped short waves
    ax[0].set_ylabel("$\\sigma$ ($\\varphi_0/d$)")
    ax[1].set_ylabel("$c$ ($\\varphi_0$)")
    ax[0].legend(fontsize=8, frameon=False)
    fig.suptitle(f"{planet}: dispersion relation from the DEM calibration (tables, fits) and from Table M1", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(here, f"dispersion_{planet}.png"), dpi=120)
