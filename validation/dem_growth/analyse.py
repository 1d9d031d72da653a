#!/usr/bin/env python3
"""The DEM growth campaign against its predictions (validation/dem_growth): for every finished
sinusoidal run, sigma and c from `ripples growth` in the run's own phi0 (impact flux in bed
height, summary.json impact_flux); next to it the dispersion relation from the flat run's
calibrated tables and fits (params/venus-dem.toml, from validation/dem_calibration), the automaton
with the fitted laws, and Table M1's laws. Writes
growth.csv, transport.csv (each run's phi0 against the flat bed's, in standard errors), the
least-squares factor sigma_DEM / sigma_pred per prediction, and growth.png. Missing runs are
left out and named.
usage: analyse.py CAMPAIGN_DIR RIPPLES_BINARY"""
import json
import math
import os
import subprocess
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

here, binary = sys.argv[1:3]
root = os.path.normpath(os.path.join(here, "..", ".."))
planet = "venus"
runs_dir = os.path.join(here, planet)
version = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout.strip()


def ripples(*args):
    out = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"ripples {' '.join(map(str, args))}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def finished(name):
    path = os.path.join(runs_dir, name, "summary.json")
    return json.load(open(path)) if os.path.exists(path) else None


def dispersion_at(params, laws, lambdas, band=False):
    """sigma (phi0/d) and c (phi0) at each wavelength, from the CSV of `ripples dispersion`; with band,
    also the 68 % interval (p16, p84) of each over a calibration's bootstrap replicates."""
    out = subprocess.run([binary, "dispersion", "--params", params, "--laws", laws, "--lambda",
                          ",".join(f"{l:g}" for l in lambdas)], capture_output=True, text=True, check=True).stdout
    rows = [l.split(",") for l in out.splitlines() if l and l[0].isdigit()]
    header = next(l for l in out.splitlines() if l and not l.startswith("#") and not l[0].isdigit()).split(",")
    col = {h: i for i, h in enumerate(header)}
    keys = ["sigma", "c"] + (["sigma_p16", "sigma_p84", "c_p16", "c_p84"] if band and "sigma_p16" in col else [])
    return {float(r[col["lambda"]]): tuple(float(r[col[k]]) for k in keys) for r in rows}


def block_errors(run, lam, t_begin, t_end, phi0, blocks=4):
    """Standard errors of sigma and c (phi0 units) from the scatter of separate fits over `blocks`
    equal time blocks of the fit window: the bed's noise is correlated in time, so the single fit's
    regression errors understate them."""
    rows = [l.split(",") for l in open(os.path.join(run, "mode.csv")) if l[0].isdigit()]
    t = np.array([float(r[0]) for r in rows])
    z = np.array([complex(float(r[1]), float(r[2])) for r in rows])
    keep = (t >= t_begin) & (t <= t_end)
    t, z = t[keep], z[keep]
    phase = np.unwrap(np.angle(z))
    k = 2 * math.pi / lam
    sig, c = [], []
    for part in np.array_split(np.arange(len(t)), blocks):
        sig.append(np.polyfit(t[part], np.log(np.abs(z[part])), 1)[0] / phi0)
        c.append(-np.polyfit(t[part], phase[part], 1)[0] / k / phi0)
    return np.std(sig, ddof=1) / math.sqrt(blocks), np.std(c, ddof=1) / math.sqrt(blocks)


nan = float("nan")
flat = finished("flat")
missing, dead, noise = [], [], []
# The predictions' laws: the DEM calibration of validation/dem_calibration (Venus, the same conditions
# and DEM, a flat bed of 300 d over 1500 sqrt(d/g)); the flat run here gives the reference phi0.
laws = os.path.join(root, "params", f"{planet}-dem.toml")
if flat is None:
    missing.append("flat")

measured = []
for name in sorted(os.listdir(runs_dir)) if os.path.isdir(runs_dir) else []:
    if not name.startswith("lambda-"):
        continue
    summary = finished(name)
    if summary is None:
        missing.append(name)
        continue
    lam = float(name.split("-")[1])
    run = os.path.join(runs_dir, name)
    phi0 = summary["impact_flux"]
    if flat is not None and phi0 < 0.5 * flat["impact_flux"]:  # the model has no fluid lift-off: a dead bed stays dead
        print(f"{name}: transport died (impact flux {phi0:.3g} against the flat bed's {flat['impact_flux']:.3g}); "
              "no measurement", file=sys.stderr)
        dead.append(name)
        continue
    # the linear regime up to k|Z^| = 0.2 (the runs start at k A <= 0.084), and for a decaying mode
    # down to k|Z^| = 0.01 (|Z^| = 0.48 d at 300 d, two to five times the noise of a flat bed of 300 d,
    # 0.1-0.3 d); the default skip (10 % of the run). A mode that starts in the noise (A = 0.75 d at
    # 300 d) has no window: no measurement.
    try:
        fit = ripples("growth", "--mode", os.path.join(run, "mode.csv"), "--wavelength", lam, "--phi0", phi0, "--max-slope", 0.2,
                      "--min-slope", 0.01, "--summary")
    except RuntimeError as e:
        print(f"{name}: no linear window above the bed's noise ({e}); no measurement", file=sys.stderr)
        noise.append(name)
        continue
    # the honest error: the larger of the single fit's and the time blocks'
    fit["sigma_err_blocks"], fit["c_err_blocks"] = block_errors(run, lam, fit["t_begin"], fit["t_end"], phi0)
    fit["sigma_phi0_err_fit"], fit["c_phi0_err_fit"] = fit["sigma_phi0_err"], fit["c_phi0_err"]
    fit["sigma_phi0_err"] = max(fit["sigma_phi0_err"], fit["sigma_err_blocks"])
    fit["c_phi0_err"] = max(fit["c_phi0_err"], fit["c_err_blocks"])
    measured.append(dict(name=name, lam=lam, phi0=phi0, phi0_err=summary["impact_flux_err"], fit=fit))
measured.sort(key=lambda m: m["lam"])

lambdas = sorted({m["lam"] for m in measured})
pred = {}
if lambdas:
    pred["table_m1"] = dispersion_at(os.path.join(root, "params", f"{planet}.toml"), "power-law", lambdas)
    if os.path.exists(laws):
        pred["tables"] = dispersion_at(laws, "table", lambdas)
        pred["fits"] = dispersion_at(laws, "power-law", lambdas)
        cache = os.path.join(here, "automaton_cache.json")
        auto = json.load(open(cache)) if os.path.exists(cache) else {}
        unstable = (ripples("dispersion", "--params", laws, "--summary").get("sigma_max") or 0) > 0
        for lam in lambdas:
            key = f"{lam:g}"
            if key not in auto and not unstable:  # the automaton's duration is 1/sigma_max of these laws
                auto[key] = [nan, nan, nan, nan]
            if key not in auto:  # one round of 8 antithetic members at a coarser quantum: a prediction, not a test
                try:
                    s = ripples("splash", "--params", laws, "--lambda", lam, "--members", 8, "--target-error", 0, "--quantum", 0.0025,
                                "--seed", 1, "--summary")
                    auto[key] = [s["sigma"], s["sigma_err"], s["c"], s["c_err"]]
                except RuntimeError as e:  # e.g. a mode that leaves the linear regime at once: no prediction
                    print(f"automaton at {lam:g} d: {e}", file=sys.stderr)
                    auto[key] = [nan, nan, nan, nan]
            json.dump(auto, open(cache + ".tmp", "w"))
            os.replace(cache + ".tmp", cache)
        pred["automaton"] = {lam: (auto[f"{lam:g}"][0], auto[f"{lam:g}"][2]) for lam in lambdas}

columns = ["planet", "run", "lambda", "sigma", "sigma_err", "c", "c_err", "sigma_pred_tables", "c_pred_tables", "sigma_pred_fits",
           "c_pred_fits", "sigma_pred_automaton", "c_pred_automaton", "sigma_pred_table_m1", "c_pred_table_m1", "phi0", "t_begin", "t_end",
           "sigma_err_fit", "sigma_err_blocks", "c_err_fit", "c_err_blocks"]
with open(os.path.join(here, "growth.csv.tmp"), "w") as f:
    f.write(f"# ripples {version}: DEM growth campaign (validation/dem_growth/run.sh) against its predictions\n")
    f.write("# units: lambda in d; sigma in phi0/d, c in phi0, phi0 = each run's impact flux in bed height (d/sqrt(d/g)), "
            "t_begin/t_end (fit window) in sqrt(d/g)\n")
    f.write("# errors: sigma_err, c_err = the larger of the single fit's regression error (*_err_fit) and the scatter of "
            "fits over 4 time blocks of the window (*_err_blocks)\n")
    f.write("# predictions: dispersion relation (first-order lag) from the flat run's calibrated tables and power-law fits "
            f"(params/{planet}-dem.toml), the automaton with those fits (8 antithetic members, q = 0.0025 d), Table M1's laws\n")
    f.write(",".join(columns) + "\n")
    for m in measured:
        lam, fit = m["lam"], m["fit"]
        row = [planet, m["name"], f"{lam:g}", fit["sigma_phi0"], fit["sigma_phi0_err"], fit["c_phi0"], fit["c_phi0_err"]]
        for key in ("tables", "fits", "automaton", "table_m1"):
            row += list(pred[key][lam][:2]) if key in pred else [nan, nan]
        row += [m["phi0"], fit.get("t_begin", nan), fit.get("t_end", nan), fit["sigma_phi0_err_fit"], fit["sigma_err_blocks"],
                fit["c_phi0_err_fit"], fit["c_err_blocks"]]
        f.write(",".join(x if isinstance(x, str) else f"{x:.6g}" for x in row) + "\n")
os.replace(os.path.join(here, "growth.csv.tmp"), os.path.join(here, "growth.csv"))

print(f"ripples {version}: {planet} DEM growth, {len(measured)} wavelengths measured" +
      (f"; not yet run: {', '.join(missing)}" if missing else "") +
      (f"; transport died in: {', '.join(dead)}" if dead else "") +
      (f"; mode within the bed's noise: {', '.join(noise)}" if noise else ""))
print(f"{'run':>16} {'sigma (phi0/d)':>22} {'c (phi0)':>18} {'tables':>18} {'fits':>18} {'automaton':>18} {'Table M1':>18}")
for m in measured:
    lam, fit = m["lam"], m["fit"]
    cells = [f"{fit['sigma_phi0']:+.2e} +- {fit['sigma_phi0_err']:.1e}", f"{fit['c_phi0']:+.3f} +- {fit['c_phi0_err']:.3f}"]
    for key in ("tables", "fits", "automaton", "table_m1"):
        cells.append(f"{pred[key][lam][0]:+.2e} {pred[key][lam][1]:+.3f}" if key in pred else "-")
    print(f"{m['name']:>16} {cells[0]:>22} {cells[1]:>18} " + " ".join(f"{c:>18}" for c in cells[2:]))

# sigma_DEM / sigma_pred by weighted least squares over the measured wavelengths (Table M1's factor),
# the runs with the default wind frame (the level-frame run is a test of the model, not a measurement)
standard = [m for m in measured if "level" not in m["name"]]
for key in ("tables", "fits", "automaton", "table_m1"):
    if key not in pred or not standard:
        continue
    s = np.array([m["fit"]["sigma_phi0"] for m in standard])
    e = np.array([m["fit"]["sigma_phi0_err"] for m in standard])
    p = np.array([pred[key][m["lam"]][0] for m in standard])
    w = 1 / e**2
    factor = np.sum(w * p * s) / np.sum(w * p * p)
    print(f"sigma_DEM / sigma_pred ({key}): {factor:.3f} +- {1 / math.sqrt(np.sum(w * p * p)):.3f}")

# transport on the modulated beds against the flat bed
if flat is not None:
    with open(os.path.join(here, "transport.csv.tmp"), "w") as f:
        f.write(f"# ripples {version}: impact flux phi0 (d/sqrt(d/g), errors from 10 time blocks) of each run against the flat bed's\n")
        f.write("run,phi0,phi0_err,z_against_flat\n")
        f.write(f"flat,{flat['impact_flux']:.6g},{flat['impact_flux_err']:.3g},0\n")
        for m in measured:
            z = (m["phi0"] - flat["impact_flux"]) / math.hypot(m["phi0_err"], flat["impact_flux_err"])
            f.write(f"{m['name']},{m['phi0']:.6g},{m['phi0_err']:.3g},{z:.2f}\n")
            print(f"transport {m['name']}: phi0 {m['phi0']:.4g} +- {m['phi0_err']:.2g} against flat {flat['impact_flux']:.4g} "
                  f"+- {flat['impact_flux_err']:.2g} ({z:+.1f} standard errors)")
    os.replace(os.path.join(here, "transport.csv.tmp"), os.path.join(here, "transport.csv"))

if measured:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    grid = np.geomspace(40, 1500, 80)
    styles = {"tables": ("C0", "calibrated tables"), "fits": ("C1", "calibrated fits"), "table_m1": ("C2", "Table M1")}
    for key, (color, label) in styles.items():
        if key == "table_m1":
            curve = dispersion_at(os.path.join(root, "params", f"{planet}.toml"), "power-law", grid)
        elif os.path.exists(laws):
            curve = dispersion_at(laws, "table" if key == "tables" else "power-law", grid, band=key == "fits")
        else:
            continue
        lam = sorted(curve)
        a1.plot(lam, [curve[l][0] for l in lam], color=color, label=label)
        a2.plot(lam, [curve[l][1] for l in lam], color=color, label=label)
        if len(curve[lam[0]]) == 6:  # the fits' 68 % band over the calibration's bootstrap replicates
            a1.fill_between(lam, [curve[l][2] for l in lam], [curve[l][3] for l in lam], color=color, alpha=0.25, lw=0)
            a2.fill_between(lam, [curve[l][4] for l in lam], [curve[l][5] for l in lam], color=color, alpha=0.25, lw=0)
    if "automaton" in pred:
        a1.plot(lambdas, [pred["automaton"][l][0] for l in lambdas], "s", color="C3", mfc="none", label="automaton (fits)")
        a2.plot(lambdas, [pred["automaton"][l][1] for l in lambdas], "s", color="C3", mfc="none", label="automaton (fits)")
    def variant(m):  # the marker and label of a run: the campaign's modes, smaller amplitude, the level wind frame
        if "level" in m["name"]:
            return "kx", "DEM, wind above the mean level"
        if m["name"].count("-") > 1:
            return "ks", f"DEM, {m['name']}"
        return "ko", "DEM"
    for ax, key, err in ((a1, "sigma_phi0", "sigma_phi0_err"), (a2, "c_phi0", "c_phi0_err")):
        seen = set()
        for m in measured:
            fmt, label = variant(m)
            ax.errorbar([m["lam"] * (1.04 if fmt != "ko" else 1)], [m["fit"][key]], yerr=[m["fit"][err]], fmt=fmt, mfc="none",
                        label=None if label in seen else label)
            seen.add(label)
        ax.set_xscale("log")
        ax.axhline(0, color="0.7", lw=0.5)
        ax.set_xlabel("wavelength (d)")
    a1.set_ylabel("growth rate sigma (phi0/d)")
    a2.set_ylabel("speed c (phi0)")
    a1.legend(fontsize=7)
    fig.suptitle(f"{planet}: DEM growth (plane; L = 600 d, the 300 d variants on L = 300 d) against predictions; ripples {version}",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "growth.png.tmp.png"), dpi=120)
    os.replace(os.path.join(here, "growth.png.tmp.png"), os.path.join(here, "growth.png"))
