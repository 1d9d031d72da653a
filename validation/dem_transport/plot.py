#!/usr/bin/env python3
"""Summarise DEM transport runs (validation/dem_transport): a CSV and text table of the steady
state, the transport threshold from a linear fit of the mass flux against the Shields number,
and figures: flux against Theta, wind profiles against the clear-fluid law of the wall."""
import glob
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from ripples_plot.tables import header_field, read_csv  # noqa: E402

here = sys.argv[1]
# the Earth run of Table M1's conditions: the calibration run of the same model
extra = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "dem_calibration", "earth")
def stress_deviation(folder):
    """max |tau_f + tau_g - rho u*^2| / rho u*^2 over every plane; outputs older than 2026-12-12
    (no tau_contact column) have only the kinetic part of tau_g, short within ~1 d of the surface
    where contacts carry part of the load, so for them only the planes >= 2 d count."""
    d = read_csv(os.path.join(folder, "stress.csv"))
    keep = d["height"] >= (0 if "tau_contact" in d.dtype.names else 2)
    return float(np.max(np.abs(d["sum_over_top"][keep] - 1))) if keep.any() else float("nan")


rows = []
folders = [(os.path.basename(os.path.dirname(p)), os.path.dirname(p)) for p in sorted(glob.glob(os.path.join(here, "*", "summary.json")))]
if os.path.exists(os.path.join(extra, "summary.json")):
    folders.append(("earth (calibration run)", extra))
for name, folder in folders:
    j = json.load(open(os.path.join(folder, "summary.json")))
    j["stress_balance_max_deviation"] = stress_deviation(folder)
    j["folder"] = folder
    rows.append((name, j))

cols = ["shields", "grains", "time", "moving_grains_per_area", "mass_flux", "impacts", "stress_balance_max_deviation",
        "max_overlap", "mean_awake", "particle_steps_per_second", "loop_seconds"]
with open(os.path.join(here, "transport.csv"), "w") as f:
    f.write("# ripples DEM transport runs: one row per run (validation/dem_transport/run.sh)\n")
    f.write("# units: moving grains per d^2 of bed (width 1 d), mass flux in rho_p d sqrt(g d), time in sqrt(d/g), overlap in d\n")
    f.write("run," + ",".join(cols) + "\n")
    for name, j in rows:
        f.write(name + "," + ",".join(str(j.get(c, "")) for c in cols) + "\n")

print("|stress-1|: max over the planes 1, 2, 5, 10, 20, 50 d above the surface (2 d and up for the calibration run's older stress.csv)\n"
      "of |tau_f + tau_g - rho_f u*^2| / rho_f u*^2; near threshold transport comes in bursts and is not steady")
print(f"{'run':28s} {'Theta':>6s} {'moving/d^2':>11s} {'flux':>9s} {'impacts':>8s} {'|stress-1|':>10s} {'overlap':>8s} {'awake':>6s} {'Mp-steps/s':>10s}")
for name, j in rows:
    print(f"{name:28s} {j['shields']:6.3f} {j['moving_grains_per_area']:11.4f} {j['mass_flux']:9.4f} {j['impacts']:8.0f} "
          f"{j['stress_balance_max_deviation']:10.3f} {j['max_overlap']:8.4f} {j['mean_awake']:6.0f} {j['particle_steps_per_second'] / 1e6:10.1f}")

sweep = sorted((j["shields"], j["mass_flux"], j["moving_grains_per_area"]) for n, j in rows if n.startswith("earth-shields-"))
if len(sweep) >= 3:
    th = np.array([s[0] for s in sweep])
    q = np.array([s[1] for s in sweep])
    above = q > 0.05 * q.max()
    sustained = [t for t, qq in zip(th, q) if qq > 0.05 * q.max()]
    died = [t for t, qq in zip(th, q) if qq <= 0.05 * q.max()]
    if sustained and died and max(died) < min(sustained):
        print(f"\ntransport sustained at Theta >= {min(sustained):.3f}, dies (or nearly) at Theta <= {max(died):.3f}: "
              f"threshold bracket [{max(died):.3f}, {min(sustained):.3f}]")
    elif sustained and died:
        print(f"\non the 200 d bed survival is a matter of chance near threshold: transport sustained at Theta = "
              f"{', '.join(f'{t:.3f}' for t in sustained)}, died at {', '.join(f'{t:.3f}' for t in died)}")
    # survival on each longer bed (L from the wind.csv header's bed line), with the same 5 % rule
    by_length = {}
    for n, j in rows:
        if n.startswith("earth-") and not n.startswith("earth-shields-"):
            bed = header_field(os.path.join(j["folder"], "wind.csv"), "bed")
            by_length.setdefault(float(bed.split("L = ")[1].split(" d")[0]), []).append((j["shields"], j["mass_flux"]))
    for length, runs in sorted(by_length.items()):
        kept = sorted(t for t, qq in runs if qq > 0.05 * q.max())
        lost = sorted(t for t, qq in runs if qq <= 0.05 * q.max())
        print(f"on the {length:.0f} d bed: transport sustained at Theta = {', '.join(f'{t:.3f}' for t in kept) or 'none'}"
              + (f", died at {', '.join(f'{t:.3f}' for t in lost)}" if lost else ""))
    if above.sum() >= 3:
        a, b = np.polyfit(th[above], q[above], 1)
        threshold = -b / a
        print(f"Earth density ratio: flux ~ {a:.3g} (Theta - {threshold:.4f}) over Theta >= {th[above].min():.3f}; "
              f"threshold Theta_t = {threshold:.4f}")
        below = th[~above]
        if below.size:
            print(f"below threshold (Theta = {', '.join(f'{t:.3f}' for t in below)}): flux {', '.join(f'{x:.2g}' for x in q[~above])}")
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    ax[0].plot(th, q, "o", color="tab:blue")
    if above.sum() >= 3:
        t = np.linspace(threshold, th.max(), 10)
        ax[0].plot(t, a * (t - threshold), "k--", lw=1, label=f"fit, $\\Theta_t$ = {threshold:.4f}")
        ax[0].legend(frameon=False)
    ax[0].set_xlabel("Shields number $\\Theta$")
    ax[0].set_ylabel("mass flux $Q$ ($\\rho_p d \\sqrt{gd}$)")
    ax[1].plot(th, [s[2] for s in sweep], "s", color="tab:orange", label="200 d bed")
    # Longer beds (800 d and up) sustain transport closer to threshold (not part of the fit).
    longer = sorted((j["shields"], j["mass_flux"], j["moving_grains_per_area"], j["grains"]) for n, j in rows
                    if n.startswith("earth-") and "long" in n)
    if longer:
        ax[0].plot([r[0] for r in longer], [r[1] for r in longer], "o", mfc="none", color="tab:blue")
        ax[1].plot([r[0] for r in longer], [r[2] for r in longer], "s", mfc="none", color="tab:orange", label="beds of 800 d and up")
        ax[1].legend(frameon=False, fontsize=8)
    ax[1].axhline(1 / 50, color="grey", lw=0.8, ls=":")
    ax[1].text(th.min(), 1 / 50, " 1/50 d$^2$ (paper)", va="bottom", color="grey")
    ax[1].set_xlabel("Shields number $\\Theta$")
    ax[1].set_ylabel("moving grains per $d^2$")
    fig.suptitle("ripples dem: steady transport at $\\rho_p/\\rho_f$ = 2000, Ga = 10")
    fig.tight_layout()
    fig.savefig(os.path.join(here, "flux_vs_shields.png"), dpi=120)

fig, ax = plt.subplots(figsize=(5.5, 4.2))
ratios = {"earth": 2000, "venus": 50, "titan": 200}
for name, j in rows:
    w = os.path.join(j["folder"], "wind.csv")
    if not os.path.exists(w):
        continue
    d = read_csv(w)
    if d.size == 0 or j["shields"] <= 0:
        continue
    r = ratios[name.split("-")[0].split(" ")[0]]
    us = np.sqrt(j["shields"] * (r - 1))
    z0 = d["z"][np.argmax(d["u"] > 0.01 * d["u"].max())]  # where the wind starts above the bed
    keep = d["z"] > z0
    ax.semilogy(d["u"][keep] / us, d["z"][keep] - z0 + 0.25, label=name, lw=1)
zz = np.geomspace(20, 90, 10)
ax.semilogy(np.log(zz / 20) / 0.4 + 8, zz, "k:", lw=1.5, label="slope 1/$\\kappa$ (log layer)")
ax.set_xlabel("$u/u_*$")
ax.set_ylabel("height above the bed (d)")
ax.legend(fontsize=7, frameon=False)
ax.set_title("time-averaged wind profiles (ripples dem)")
fig.tight_layout()
fig.savefig(os.path.join(here, "wind_profiles.png"), dpi=120)
