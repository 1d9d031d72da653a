#!/usr/bin/env python3
"""The DEM growth campaign against its predictions (validation/dem_growth): for every finished
sinusoidal run of each planet (venus/, titan/), sigma and c from `ripples growth` in the run's own
phi0 (impact flux in bed height, summary.json impact_flux); next to it the dispersion relation from
the flat calibration's tables and fits (params/<planet>-dem.toml, from validation/dem_calibration),
the automaton with the fitted laws, and Table M1's laws. Writes growth.csv (all planets),
transport.csv (each run's phi0 against the flat bed's, in standard errors), the least-squares factor
sigma_DEM / sigma_pred per prediction (the fits' one also into params/<planet>-dem.toml's [fit] as
sigma_dem_over_pred), and growth.png (a row per planet). Missing runs are left out and named.
usage: analyse.py CAMPAIGN_DIR RIPPLES_BINARY"""
import hashlib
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
version = subprocess.run([binary, "--version"], capture_output=True, text=True, check=True).stdout.strip()


def ripples(*args):
    out = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"ripples {' '.join(map(str, args))}: {out.stderr.strip()}")
    return json.loads(out.stdout)


def finished(run):
    path = os.path.join(run, "summary.json")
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
PLANETS = ("venus", "titan")
# The flat bed of each planet's conditions: Venus' in this campaign, Titan's the calibration run
# (validation/dem_calibration/titan: the same conditions and DEM on 300 d over 3000 sqrt(d/g)).
FLAT = {"venus": os.path.join(here, "venus", "flat"), "titan": os.path.join(root, "validation", "dem_calibration", "titan")}


def measure(planet):
    """Every finished sinusoidal run of the planet: its fit, or why it has none."""
    runs_dir = os.path.join(here, planet)
    flat = finished(FLAT[planet])
    out = dict(flat=flat, measured=[], missing=[] if flat else ["flat"], dead=[], noise=[])
    for name in sorted(os.listdir(runs_dir)) if os.path.isdir(runs_dir) else []:
        if not name.startswith("lambda-"):
            continue
        run = os.path.join(runs_dir, name)
        summary = finished(run)
        if summary is None:
            out["missing"].append(name)
            continue
        lam = float(name.split("-")[1])
        phi0 = summary["impact_flux"]
        if flat is not None and phi0 < 0.5 * flat["impact_flux"]:  # the model has no fluid lift-off: a dead bed stays dead
            print(f"{planet}/{name}: transport died (impact flux {phi0:.3g} against the flat bed's {flat['impact_flux']:.3g}); "
                  "no measurement", file=sys.stderr)
            out["dead"].append(name)
            continue
        # the linear regime up to k|Z^| = 0.2 (the runs start at k A <= 0.084), and for a decaying mode
        # down to k|Z^| = 0.01 (|Z^| = 0.48 d at 300 d, two to five times the noise of a flat bed of 300 d,
        # 0.1-0.3 d); the default skip (10 % of the run). A mode that starts in the noise (A = 0.75 d at
        # 300 d) has no window: no measurement.
        try:
            fit = ripples("growth", "--mode", os.path.join(run, "mode.csv"), "--wavelength", lam, "--phi0", phi0, "--max-slope", 0.2,
                          "--min-slope", 0.01, "--summary")
        except RuntimeError as e:
            print(f"{planet}/{name}: no linear window above the bed's noise ({e}); no measurement", file=sys.stderr)
            out["noise"].append(name)
            continue
        # the honest error: the larger of the single fit's and the time blocks'
        fit["sigma_err_blocks"], fit["c_err_blocks"] = block_errors(run, lam, fit["t_begin"], fit["t_end"], phi0)
        fit["sigma_phi0_err_fit"], fit["c_phi0_err_fit"] = fit["sigma_phi0_err"], fit["c_phi0_err"]
        fit["sigma_phi0_err"] = max(fit["sigma_phi0_err"], fit["sigma_err_blocks"])
        fit["c_phi0_err"] = max(fit["c_phi0_err"], fit["c_err_blocks"])
        out["measured"].append(dict(name=name, lam=lam, phi0=phi0, phi0_err=summary["impact_flux_err"], fit=fit))
    out["measured"].sort(key=lambda m: m["lam"])
    return out


def automaton(planet, laws, lambdas):
    """One round of 8 antithetic members at a coarser quantum per wavelength (a prediction, not a test),
    cached under the laws file's content (without the sigma_dem_over_pred line this script writes): a
    recalibration reruns them."""
    cache = os.path.join(here, "automaton_cache.json")
    auto = json.load(open(cache)) if os.path.exists(cache) else {}
    content = "".join(l for l in open(laws) if not l.startswith("sigma_dem_over_pred"))
    digest = hashlib.sha1(content.encode()).hexdigest()[:12]
    unstable = (ripples("dispersion", "--params", laws, "--summary").get("sigma_max") or 0) > 0
    for lam in lambdas:
        key = f"{planet}/{lam:g}/{digest}"
        if key in auto:
            continue
        auto[key] = [nan, nan, nan, nan]
        if unstable:  # the automaton's duration is 1/sigma_max of these laws
            try:
                s = ripples("splash", "--params", laws, "--lambda", lam, "--members", 8, "--target-error", 0, "--quantum", 0.0025,
                            "--seed", 1, "--summary")
                auto[key] = [s["sigma"], s["sigma_err"], s["c"], s["c_err"]]
            except RuntimeError as e:  # e.g. a mode that leaves the linear regime at once: no prediction
                print(f"automaton {planet} at {lam:g} d: {e}", file=sys.stderr)
        json.dump(auto, open(cache + ".tmp", "w"), indent=0)
        os.replace(cache + ".tmp", cache)
    return {lam: (auto[f"{planet}/{lam:g}/{digest}"][0], auto[f"{planet}/{lam:g}/{digest}"][2]) for lam in lambdas}


def predict(planet, lambdas):
    laws = os.path.join(root, "params", f"{planet}-dem.toml")
    pred = {"table_m1": dispersion_at(os.path.join(root, "params", f"{planet}.toml"), "power-law", lambdas)}
    if os.path.exists(laws):
        pred["tables"] = dispersion_at(laws, "table", lambdas)
        pred["fits"] = dispersion_at(laws, "power-law", lambdas)
        pred["automaton"] = automaton(planet, laws, lambdas)
    return pred


def dem_factor(measured, pred):
    """sigma_DEM / sigma_pred by weighted least squares over the measured wavelengths (Table M1's factor),
    the runs with the default wind frame (the level-frame run is a test of the model, not a measurement)."""
    standard = [m for m in measured if "level" not in m["name"]]
    if not standard:
        return None
    s = np.array([m["fit"]["sigma_phi0"] for m in standard])
    w = 1 / np.array([m["fit"]["sigma_phi0_err"] for m in standard]) ** 2
    p = np.array([pred[m["lam"]][0] for m in standard])
    return np.sum(w * p * s) / np.sum(w * p * p), 1 / math.sqrt(np.sum(w * p * p))


def record_factor(planet, factor):
    """The fits' factor into params/<planet>-dem.toml's [fit] (sigma_dem_over_pred, used by dispersion --dem-factor)."""
    path = os.path.join(root, "params", f"{planet}-dem.toml")
    lines = [l for l in open(path) if not l.startswith("sigma_dem_over_pred")]
    at = lines.index("[fit]\n") + 1
    lines.insert(at, f"sigma_dem_over_pred = {factor[0]:.4g}  # +- {factor[1]:.2g}: validation/dem_growth, sigma_DEM / sigma of the fits\n")
    open(path + ".tmp", "w").writelines(lines)
    os.replace(path + ".tmp", path)


COLUMNS = ["planet", "run", "lambda", "sigma", "sigma_err", "c", "c_err", "sigma_pred_tables", "c_pred_tables", "sigma_pred_fits",
           "c_pred_fits", "sigma_pred_automaton", "c_pred_automaton", "sigma_pred_table_m1", "c_pred_table_m1", "phi0", "t_begin", "t_end",
           "sigma_err_fit", "sigma_err_blocks", "c_err_fit", "c_err_blocks"]
KEYS = ("tables", "fits", "automaton", "table_m1")
campaign = {}
for planet in PLANETS:
    got = measure(planet)
    got["pred"] = predict(planet, sorted({m["lam"] for m in got["measured"]})) if got["measured"] else {}
    campaign[planet] = got

with open(os.path.join(here, "growth.csv.tmp"), "w") as f:
    f.write(f"# ripples {version}: DEM growth campaign (validation/dem_growth/run.sh) against its predictions\n")
    f.write("# units: lambda in d; sigma in phi0/d, c in phi0, phi0 = each run's impact flux in bed height (d/sqrt(d/g)), "
            "t_begin/t_end (fit window) in sqrt(d/g)\n")
    f.write("# errors: sigma_err, c_err = the larger of the single fit's regression error (*_err_fit) and the scatter of "
            "fits over 4 time blocks of the window (*_err_blocks)\n")
    f.write("# predictions: dispersion relation (first-order lag) from the flat run's calibrated tables and power-law fits "
            "(params/<planet>-dem.toml), the automaton with those fits (8 antithetic members, q = 0.0025 d), Table M1's laws\n")
    f.write(",".join(COLUMNS) + "\n")
    for planet, got in campaign.items():
        for m in got["measured"]:
            lam, fit = m["lam"], m["fit"]
            row = [planet, m["name"], f"{lam:g}", fit["sigma_phi0"], fit["sigma_phi0_err"], fit["c_phi0"], fit["c_phi0_err"]]
            for key in KEYS:
                row += list(got["pred"][key][lam][:2]) if key in got["pred"] else [nan, nan]
            row += [m["phi0"], fit.get("t_begin", nan), fit.get("t_end", nan), fit["sigma_phi0_err_fit"], fit["sigma_err_blocks"],
                    fit["c_phi0_err_fit"], fit["c_err_blocks"]]
            f.write(",".join(x if isinstance(x, str) else f"{x:.6g}" for x in row) + "\n")
os.replace(os.path.join(here, "growth.csv.tmp"), os.path.join(here, "growth.csv"))

transport = [f"# ripples {version}: impact flux phi0 (d/sqrt(d/g), errors from 10 time blocks) of each run against the flat bed's\n",
             "planet,run,phi0,phi0_err,z_against_flat\n"]
for planet, got in campaign.items():
    measured, pred, flat = got["measured"], got["pred"], got["flat"]
    print(f"ripples {version}: {planet} DEM growth, {len(measured)} runs measured" +
          (f"; not yet run: {', '.join(got['missing'])}" if got["missing"] else "") +
          (f"; transport died in: {', '.join(got['dead'])}" if got["dead"] else "") +
          (f"; mode within the bed's noise: {', '.join(got['noise'])}" if got["noise"] else ""))
    if not measured:
        continue
    print(f"{'run':>24} {'sigma (phi0/d)':>22} {'c (phi0)':>18} {'tables':>18} {'fits':>18} {'automaton':>18} {'Table M1':>18}")
    for m in measured:
        lam, fit = m["lam"], m["fit"]
        cells = [f"{fit['sigma_phi0']:+.2e} +- {fit['sigma_phi0_err']:.1e}", f"{fit['c_phi0']:+.3f} +- {fit['c_phi0_err']:.3f}"]
        cells += [f"{pred[key][lam][0]:+.2e} {pred[key][lam][1]:+.3f}" if key in pred else "-" for key in KEYS]
        print(f"{m['name']:>24} {cells[0]:>22} {cells[1]:>18} " + " ".join(f"{c:>18}" for c in cells[2:]))
    for key in KEYS:
        factor = dem_factor(measured, pred[key]) if key in pred else None
        if factor:
            print(f"sigma_DEM / sigma_pred ({key}): {factor[0]:.3f} +- {factor[1]:.3f}")
            if key == "fits":
                record_factor(planet, factor)
    if flat is None:
        continue
    transport.append(f"{planet},flat,{flat['impact_flux']:.6g},{flat['impact_flux_err']:.3g},0\n")
    for m in measured:
        z = (m["phi0"] - flat["impact_flux"]) / math.hypot(m["phi0_err"], flat["impact_flux_err"])
        transport.append(f"{planet},{m['name']},{m['phi0']:.6g},{m['phi0_err']:.3g},{z:.2f}\n")
        print(f"transport {m['name']}: phi0 {m['phi0']:.4g} +- {m['phi0_err']:.2g} against flat {flat['impact_flux']:.4g} "
              f"+- {flat['impact_flux_err']:.2g} ({z:+.1f} standard errors)")
open(os.path.join(here, "transport.csv.tmp"), "w").writelines(transport)
os.replace(os.path.join(here, "transport.csv.tmp"), os.path.join(here, "transport.csv"))


def variant(m):
    """The marker and label of a run: the campaign's modes, smaller amplitude or other seeds, the level wind frame."""
    if "level" in m["name"]:
        return "kx", "DEM, wind above the mean level"
    if m["name"].count("-") > 1:
        return "ks", "DEM, variants (amplitude, bed, seed)"
    return "ko", "DEM"


shown = [p for p in PLANETS if campaign[p]["measured"]]
if shown:
    fig, axes = plt.subplots(len(shown), 2, figsize=(10, 4 * len(shown)), squeeze=False)
    grid = np.geomspace(40, 1500, 80)
    styles = {"tables": ("C0", "calibrated tables"), "fits": ("C1", "calibrated fits"), "table_m1": ("C2", "Table M1")}
    for (a1, a2), planet in zip(axes, shown):
        measured, pred = campaign[planet]["measured"], campaign[planet]["pred"]
        laws = os.path.join(root, "params", f"{planet}-dem.toml")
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
            lambdas = sorted(pred["automaton"])
            for ax, i in ((a1, 0), (a2, 1)):
                ax.plot(lambdas, [pred["automaton"][l][i] for l in lambdas], "s", color="C3", mfc="none", label="automaton (fits)")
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
        a1.set_ylabel(f"{planet}: growth rate sigma (phi0/d)")
        a2.set_ylabel(f"{planet}: speed c (phi0)")
        a1.legend(fontsize=7)
    fig.suptitle(f"DEM growth (plane; beds of 300-600 d) against predictions; ripples {version}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "growth.png.tmp.png"), dpi=120)
    os.replace(os.path.join(here, "growth.png.tmp.png"), os.path.join(here, "growth.png"))
