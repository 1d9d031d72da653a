#!/usr/bin/env python3
"""Compare DEM runs with every grain integrated (integrated-<seed>) against runs with a resting
rule (<mode>-<seed>, e.g. resting-1): transport and splash statistics per seed, their means over
the seeds with the standard error of the mean, and the difference in units of the combined
standard error. usage: compare.py DIR      (writes DIR/comparison.csv and DIR/comparison.png,
prints the table)"""
import csv
import json
import math
import pathlib
import sys

QUANTITIES = [  # (label, file, key, scale); scale None: a count per 100 d and 100 sqrt(d/g)
    ("moving grains / d^2", "summary", "moving_grains_per_area", 1.0),
    ("mass flux (rho_p d sqrt(gd))", "summary", "mass_flux", 1.0),
    ("impacts / (100 d 100 sqrt(d/g))", "summary", "impacts", None),
    ("<n_up>", "calibration", "mean_replacement", 1.0),
    ("mean hop (d)", "calibration", "mean_hop", 1.0),
    ("mean lag (d)", "calibration", "mean_lag", 1.0),
    ("cot theta at 1 d", "calibration", "cot_theta_1d", 1.0),
    ("gamma_n", "calibration", "gamma_n", 1.0),
    ("mean awake grains", "summary", "mean_awake", 1.0),
    ("particle-steps/s (1e6)", "summary", "particle_steps_per_second", 1e-6),
]


def load(run):
    out = {}
    for name in ("summary", "calibration"):
        path = run / f"{name}.json"
        out[name] = json.loads(path.read_text()) if path.exists() and path.stat().st_size else {}
    return out


def value(data, q):
    _, file, key, scale = q
    v = data[file].get(key)
    if v is None:
        return math.nan
    if scale is None:  # impacts are counted over the whole run
        s = data["summary"]
        return v / (s["time"] / 100) / (s.get("length", 300) / 100)
    return v * scale


def mean_sem(xs):
    xs = [x for x in xs if not math.isnan(x)]
    if not xs:
        return math.nan, math.nan
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, math.nan
    return m, math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs))


def main():
    here = pathlib.Path(sys.argv[1])
    done = [p for p in here.iterdir() if p.is_dir() and (p / "summary.json").exists() and "-" in p.name]
    seeds = sorted({p.name.rsplit("-", 1)[1] for p in done if p.name.startswith("integrated-")})
    modes = sorted({p.name.rsplit("-", 1)[0] for p in done} - {"integrated"})
    rows = []
    fmt = lambda xs: " ".join(f"{x:.4g}" for x in xs)
    for mode in modes:
        ms = [s for s in seeds if (here / f"{mode}-{s}" / "summary.json").exists()]
        print(f"\nEarth, L = 300 d, 400 sqrt(d/g), seeds {', '.join(ms)}: every grain integrated vs '{mode}'")
        print(f"{'quantity':34s} {'integrated, per seed':>26s} {mode + ', per seed':>26s} {'integrated':>16s} {mode:>16s} {'diff/err':>8s}")
        for q in QUANTITIES:
            a = [value(load(here / f"integrated-{s}"), q) for s in ms]
            b = [value(load(here / f"{mode}-{s}"), q) for s in ms]
            ma, ea = mean_sem(a)
            mb, eb = mean_sem(b)
            err = math.hypot(ea, eb)
            z = (mb - ma) / err if err > 0 else math.nan
            print(f"{q[0]:34s} {fmt(a):>26s} {fmt(b):>26s} {ma:8.4g} +- {ea:<5.2g} {mb:8.4g} +- {eb:<5.2g} {z:8.2f}")
            rows.append({"mode": mode, "quantity": q[0], "seeds": " ".join(ms), "integrated": fmt(a), "resting": fmt(b),
                         "mean_integrated": ma, "sem_integrated": ea, "mean_resting": mb, "sem_resting": eb, "diff_over_err": z})
    tmp = here / "comparison.csv.tmp"
    with open(tmp, "w", newline="") as f:
        f.write("# DEM resting rules vs every grain integrated (validation/dem_resting/run.sh); lengths d, time sqrt(d/g)\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    tmp.replace(here / "comparison.csv")
    plot(rows, here / "comparison.png")


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    labels = [q[0] for q in QUANTITIES[:-2]]  # the physics; awake grains and speed are in the table
    modes = sorted({r["mode"] for r in rows})
    fig, ax = plt.subplots(figsize=(8, 4.5))
    width = 0.8 / max(1, len(modes))
    for m, mode in enumerate(modes):
        ratio, err = [], []
        for label in labels:
            r = next(r for r in rows if r["mode"] == mode and r["quantity"] == label)
            a, b = r["mean_integrated"], r["mean_resting"]
            ratio.append(b / a if a else math.nan)
            e = math.hypot(r["sem_integrated"] / a, r["sem_resting"] / a) * (b / a) if a else math.nan
            err.append(e if not math.isnan(e) else 0.0)
        ax.bar([i + (m - (len(modes) - 1) / 2) * width for i in range(len(labels))], ratio, width, yerr=err, capsize=3, label=mode)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("resting rule / every grain integrated")
    ax.set_title("DEM, Earth (Table M1), L = 300 d: mean over seeds, error bars 1 s.e.m.", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=120)
    tmp.replace(path)


if __name__ == "__main__":
    main()
