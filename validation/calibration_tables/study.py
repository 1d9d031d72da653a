#!/usr/bin/env python3
"""Why the dispersion relation from a calibration's tables differs from that of its power-law fits,
and what `calibrate --bin-max-error` (a bin keeps a function's measured mean only where that mean
has a relative standard error <= the bound and the bin 20 hops; elsewhere the fitted law) does to
it (validation/calibration_tables):
(1) the DEM calibrations (validation/dem_calibration's events), raw (--bin-max-error 0) and with
    the rule: the dispersion relation from each table, with one column or one range of l replaced
    by its fit, to find what sets the difference;
(2) synthetic calibrations of DEM size from known power laws (Earth's and Venus' laws, calibrate's
    DEM-like defaults, grazing crossings included): the scatter and bias of the table path, raw, with
    the rule at several bounds and smoothed (Gaussian in ln l of bandwidth h, weighted by the bins'
    counts), against the fits' and the truth's;
(3) the DEM's tabulated cot theta, n_up and eps against their fits (tables.png).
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
BOUNDS = (0, 0.25, 0.5, 1)  # --bin-max-error; 0.5 is calibrate's default


def fits_on(table, p):
    """The power laws on the table's grid; n_up scaled to the table's hop-weighted mean (the table keeps
    the measured scale, the consumers normalise both)."""
    l, count = np.array(table["l"]), np.array(table["count"])
    n = l ** p["gamma_n"]
    n *= np.sum(np.array(table["n_up"]) * count) / np.sum(n * count)
    return {"P0": list(l ** (p["alpha"] - 1) * np.exp(-l / p["mu"])), "n_up": list(n),
            "eps": list(p["eps_1d"] * l ** p["gamma_eps"]), "cot_theta": list(p["cot_theta_1d"] * l ** p["gamma_theta"])}


def write(path, transport, table):
    with open(path, "w") as f:
        f.write("[transport]\n" + "".join(f"{k} = {v!r}\n" for k, v in transport.items()))
        f.write("[table]\n" + "".join(f"{k} = [{', '.join(repr(float(x)) for x in v)}]\n" for k, v in table.items()))


def summary(path, laws="table"):
    r = subprocess.run([binary, "dispersion", "--params", path, "--laws", laws, "--summary"], capture_output=True, text=True)
    if r.returncode:
        return None
    j = json.loads(r.stdout)
    return None if j["lambda_max"] is None else (j["lambda_max"], j["sigma_max"], j["c_at_lambda_max"])


def show(s):
    return "no maximum" if s is None else f"{s[0]:7.0f} {s[1]:10.3g} {s[2]:+8.3f}"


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


def calibrated(path, source, bound, *extra):
    if not os.path.exists(path):
        subprocess.run([binary, "calibrate", *source, "--min-hop", "0.1", "--bootstrap", "0", "--threads", "1",
                        "--bin-max-error", str(bound), *extra, "--out", path], check=True, capture_output=True)
    d = tomllib.load(open(path, "rb"))
    return {k: d["table"][k] for k in ("l", *COLS, "count")}, d["transport"]


def dispersion_of(name, transport, table):
    f = os.path.join(work, name + ".toml")
    write(f, transport, table)
    return summary(f)


lines = [f"ripples {version}: tables against fits (validation/calibration_tables/run.sh)", ""]
lines.append("(1) DEM calibrations: dispersion (first-order lag) from the tables, raw and with the rule, and with parts replaced by the fits")
lines.append(f"{'variant':44} {'lambda_max':>7} {'sigma_max':>10} {'c':>8}")
dem = {}
for planet in ("earth", "venus", "titan"):
    events = os.path.join(root, "validation", "dem_calibration", planet, "events.csv")
    if not os.path.exists(events):
        subprocess.run(["gunzip", "-k", events + ".gz"], check=True)
    raw, p = calibrated(os.path.join(work, f"{planet}-raw.toml"), ["--events", events], 0)
    rule, _ = calibrated(os.path.join(work, f"{planet}-rule.toml"), ["--events", events], 0.5)
    strict, _ = calibrated(os.path.join(work, f"{planet}-strict.toml"), ["--events", events], 0.25)
    dem[planet] = (raw, rule, p)
    lines.append(f"== {planet} ({int(sum(raw['count']))} hops of at least 0.1 d)")
    variants = [("raw tables (--bin-max-error 0)", raw), ("tables with the rule (0.5, the default)", rule),
                ("tables with --bin-max-error 0.25", strict)]
    for name, base in (("raw", raw), ("rule", rule)):
        fit = fits_on(base, p)
        variants += [(f"{name}: fit for {c}", {**base, c: fit[c]}) for c in COLS]
        variants.append((f"{name}: every column from the fits", {**base, **fit}))
        for col, ranges in (("eps", ((0, 0.6), (0.6, 3))), ("cot_theta", ((500, 1e9),)), ("n_up", ((0, 3), (10, 100), (30, 1e9)))):
            for lo, hi in ranges:
                v = [f if lo <= x < hi else t for x, t, f in zip(base["l"], base[col], fit[col])]
                variants.append((f"{name}: {col}'s fit for {lo:g} <= l < {hi:g} d", {**base, col: v}))
    for k, (name, table) in enumerate(variants):
        lines.append(f"{name:44} {show(dispersion_of(f'{planet}-variant-{k}', p, table))}")
    lines.append(f"{'power-law fits':44} {show(summary(os.path.join(work, f'{planet}-rule.toml'), 'power-law'))}")

# (1b) how well one record fixes each path: the record cut into quarters in time, each calibrated alike
lines += ["", "(1b) the DEM records in quarters of their duration, each calibrated with the defaults: lambda_max (d) of each quarter;",
          "     error of the whole record ~ sd / 2 (a quarter holds a fourth of the hops; conservative, the table path is noisier on less data)"]
for planet in dem:
    events = os.path.join(root, "validation", "dem_calibration", planet, "events.csv")
    header, rows = [], []
    for line in open(events):
        (rows if line[0].isdigit() else header).append(line)
    times = [float(r.split(",", 2)[1]) for r in rows]
    end = max(times)
    got = {"table": [], "power-law": []}
    for q in range(4):
        part = os.path.join(work, f"{planet}-quarter-{q}.csv")
        if not os.path.exists(part):
            with open(part, "w") as f:
                f.writelines(header)
                f.writelines(r for r, t in zip(rows, times) if q * end / 4 <= t < (q + 1) * end / 4 or (q == 3 and t == end))
        calibrated(part + ".toml", ["--events", part], 0.5)
        for laws in got:
            s = summary(part + ".toml", laws)
            got[laws].append(s[0] if s else float("nan"))
    whole = {"table": summary(os.path.join(work, f"{planet}-rule.toml")), "power-law": summary(os.path.join(work, f"{planet}-rule.toml"), "power-law")}
    for laws, v in got.items():
        a = np.array(v)
        lines.append(f"{planet:6} {laws:9}: quarters {' '.join(f'{x:5.0f}' for x in a)}   sd {np.nanstd(a, ddof=1):4.0f}  "
                     f"whole record {whole[laws][0]:5.0f} +- {np.nanstd(a, ddof=1) / 2:3.0f}")

# (1c) two properties of the DEM's events behind the rule: the tail of a crossing's cot theta, and what
# follows the impacts of short hops
def hops_of(events):
    """(t, x_down, l, grain, cot) of each complete hop of at least 0.1 d, and the lift-offs (t, x, grain)."""
    length = float(next(l for l in open(events) if l.startswith("# command")).split("--length ")[1].split()[0])
    rows = sorted((float(r[1]), int(r[0]), float(r[2]), float(r[4]), float(r[5]), int(r[6]))
                  for r in (l.split(",") for l in open(events) if l[0].isdigit()))
    up, hops, lifts = {}, [], []
    for t, g, x, vx, vz, d in rows:
        if d == 1:
            up[g] = x
            lifts.append((t, x, g))
        elif g in up:
            l = (x - up.pop(g)) % length
            if l >= 0.1:
                hops.append((t, x, l, g, vx / abs(vz)))
    return length, np.array(hops), np.array(lifts)


lines += ["", "(1c) the DEM's crossings: the fraction of hops whose cot theta exceeds C times its bin's median (bins of a quarter decade",
          "     in l), and for short hops the lift-offs within 40 d in the 2 sqrt(d/g) after the impact against the 2 before (other grains)"]
for planet in dem:
    length, hops, lifts = hops_of(os.path.join(root, "validation", "dem_calibration", planet, "events.csv"))
    b = np.floor(4 * np.log10(hops[:, 2] / 0.1)).astype(int)
    ratio = np.empty(len(hops))
    for k in np.unique(b):
        ratio[b == k] = hops[b == k, 4] / np.median(hops[b == k, 4])
    tail = " ".join(f"C = {c:g}: {np.mean(ratio > c):.4f}" for c in (3, 10, 30, 100))
    counts = []
    for lo, hi in ((0.1, 0.5), (0.5, 3), (3, 30)):
        sel = hops[(hops[:, 2] >= lo) & (hops[:, 2] < hi)]
        after = before = 0
        for t, x, _, g, _ in sel:
            for t0, t1 in ((t, t + 2), (t - 2, t)):
                a, z = np.searchsorted(lifts[:, 0], [t0, t1])
                near = (np.abs((lifts[a:z, 1] - x + length / 2) % length - length / 2) <= 40) & (lifts[a:z, 2] != g)
                if t0 == t:
                    after += near.sum()
                else:
                    before += near.sum()
        counts.append(f"{lo:g}-{hi:g} d: {after / len(sel):.2f} after, {before / len(sel):.2f} before")
    lines.append(f"{planet:6} cot theta tail: {tail}; lift-offs per impact: " + "; ".join(counts))

# (2) synthetic calibrations of DEM size
sets = int(os.environ.get("SETS", "20"))
truth = {}
with open(os.path.join(out_dir, "synthetic.csv.tmp"), "w") as csv:
    csv.write(f"# ripples {version}: synthetic calibrations (calibrate --synthetic, its DEM-like defaults) of params/<planet>.toml, table paths vs fits\n")
    csv.write("# units: lambda_max in d, sigma_max in phi0/d, c in phi0; path: fits, tables e=<--bin-max-error> (0 = raw), "
              "h=<smoothing bandwidth in ln l>\n")
    csv.write("planet,path,seed,lambda_max,sigma_max,c_at_lambda_max\n")
    for planet in ("earth", "venus"):
        params = os.path.join(root, "params", f"{planet}.toml")
        truth[planet] = summary(params, "power-law")
        rows = {"fits": []}
        for seed in range(1, sets + 1):
            source = ["--synthetic", params, "--seed", str(seed)]
            for e in BOUNDS:
                table, p = calibrated(os.path.join(work, f"synthetic-{planet}-{seed}-e{e:g}.toml"), source, e)
                rows.setdefault(f"tables e={e:g}", []).append(dispersion_of(f"s-{planet}-{seed}-e{e:g}", p, table))
                if e == 0.5:
                    rows.setdefault("tables e=0.5 h=0.3", []).append(dispersion_of(f"s-{planet}-{seed}-h", p, smooth(table, 0.3)))
            rows["fits"].append(summary(os.path.join(work, f"synthetic-{planet}-{seed}-e0.5.toml"), "power-law"))
        t = truth[planet]
        lines += ["", f"(2) {sets} synthetic calibrations of params/{planet}.toml at DEM size (calibrate --synthetic's defaults: 10,000 impacts "
                  "on 500 d, bursts, 1 sqrt(d/g) ejection delays, grazing crossings)",
                  f"truth (the input laws): lambda_max {t[0]:.0f} d, sigma_max {t[1]:.3g}, c {t[2]:+.3f}",
                  f"{'path':20} {'lambda_max mean +- sd (bias)':>30} {'sigma_max mean +- sd (bias)':>34} {'c mean +- sd':>18}   rms error of lambda_max"]
        for name, vals in rows.items():
            for seed, v in enumerate(vals, 1):
                csv.write(f"{planet},{name},{seed}," + (",".join(f"{x:.6g}" for x in v) if v else "nan,nan,nan") + "\n")
            a = np.array([v for v in vals if v])
            rms = math.sqrt(np.mean((a[:, 0] - t[0]) ** 2))
            lines.append(f"{name:20} {a[:, 0].mean():8.0f} +- {a[:, 0].std(ddof=1):4.0f} ({a[:, 0].mean() / t[0] - 1:+6.1%})"
                         f" {a[:, 1].mean():12.3g} +- {a[:, 1].std(ddof=1):8.2g} ({a[:, 1].mean() / t[1] - 1:+6.1%})"
                         f" {a[:, 2].mean():+8.3f} +- {a[:, 2].std(ddof=1):.3f}   {rms:5.0f} d ({len(a)} of {len(vals)} with a maximum)")
os.replace(os.path.join(out_dir, "synthetic.csv.tmp"), os.path.join(out_dir, "synthetic.csv"))
text = "\n".join(lines) + "\n"
open(os.path.join(out_dir, "study.txt.tmp"), "w").write(text)
os.replace(os.path.join(out_dir, "study.txt.tmp"), os.path.join(out_dir, "study.txt"))
print(text, end="")

# (3) the DEM's measured functions against their fits
fig, ax = plt.subplots(1, 3, figsize=(12, 3.6))
for planet, (raw, rule, p) in dem.items():
    l, fit = np.array(raw["l"]), fits_on(raw, p)
    line = ax[0].loglog(l, raw["cot_theta"], "o", ms=3, mfc="none", label=f"{planet} raw")[0]
    ax[0].loglog(rule["l"], rule["cot_theta"], ".", ms=4, color=line.get_color(), label=f"{planet} rule")
    ax[0].loglog(l, fit["cot_theta"], "-", color=line.get_color(), lw=0.8)
    ax[1].loglog(l, raw["n_up"], "o", ms=3, mfc="none", color=line.get_color())
    ax[1].loglog(l, fit["n_up"], "-", color=line.get_color(), lw=0.8)
    ax[2].semilogx(l, raw["eps"], "o", ms=3, mfc="none", color=line.get_color())
    ax[2].semilogx(rule["l"], rule["eps"], ".", ms=4, color=line.get_color())
    ax[2].semilogx(l, fit["eps"], "-", color=line.get_color(), lw=0.8)
ax[0].set_ylabel("cot theta")
ax[1].set_ylabel("n_up (fit scaled to the table's mean)")
ax[2].set_ylabel("mean lag eps (d)")
ax[2].axhline(0, color="0.7", lw=0.5)
for a in ax:
    a.set_xlabel("hop length l (d)")
ax[0].legend(fontsize=6)
fig.suptitle(f"DEM calibrations: raw tables (open), with the rule (dots), power-law fits (lines); ripples {version}", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "tables.png.tmp.png"), dpi=120)
os.replace(os.path.join(out_dir, "tables.png.tmp.png"), os.path.join(out_dir, "tables.png"))
