"""Our DEM time step against LAMMPS: means over the seeds of each engine's runs, the standard error
of each mean from the scatter over seeds (with one run: the run's own error where it has one, the
calibration's block bootstrap or the impact flux's batch means), and z = (LAMMPS - ours) / combined
standard error.
usage: python3 compare.py DIR   (DIR/<planet>/<engine>-<seed>/{summary.json,wind.csv,calibration.json})"""
import csv
import json
import math
import os
import sys

HEIGHTS = [2, 5, 10, 20, 50]  # d above the mean surface
SUMMARY = ["moving_grains_per_area", "mass_flux", "impact_flux", "packing"]
CALIBRATION = ["mean_hop", "mean_replacement", "mean_lag", "mu", "alpha", "gamma_n", "cot_theta_1d", "gamma_theta"]


def wind_at(path, surface, height):
    z, u = [], []
    with open(path) as f:
        for row in csv.reader(line for line in f if not line.startswith("#")):
            if row[0] == "z":
                continue
            z.append(float(row[0]))
            u.append(float(row[1]))
    target = surface + height
    for k in range(1, len(z)):
        if z[k] >= target:
            w = (target - z[k - 1]) / (z[k] - z[k - 1])
            return u[k - 1] + w * (u[k] - u[k - 1])
    return u[-1]


def run_values(folder):
    """{quantity: (value, its own standard error or nan)}"""
    s = json.load(open(os.path.join(folder, "summary.json")))
    c = json.load(open(os.path.join(folder, "calibration.json")))
    nan = float("nan")
    v = {k: (s[k], s.get(k + "_err", nan)) for k in SUMMARY}
    for h in HEIGHTS:
        v[f"u({h} d)"] = (wind_at(os.path.join(folder, "wind.csv"), s["mean_surface"], h), nan)
    for k in CALIBRATION:
        v[k] = (c[k], c.get(k + "_stderr", nan))
    return v


def mean_err(pairs):
    values = [p[0] for p in pairs]
    n = len(values)
    m = sum(values) / n
    if n < 2:
        return m, pairs[0][1]
    sd = math.sqrt(sum((x - m) ** 2 for x in values) / (n - 1))
    return m, sd / math.sqrt(n)


def main(root):
    rows = []
    for planet in sorted(d for d in os.listdir(root) if os.path.isdir(os.path.join(root, d))):
        runs = {"ripples": [], "lammps": []}
        for name in sorted(os.listdir(os.path.join(root, planet))):
            engine = name.split("-")[0]
            folder = os.path.join(root, planet, name)
            if engine in runs and os.path.exists(os.path.join(folder, "calibration.json")):
                runs[engine].append(run_values(folder))
        if not runs["ripples"] or not runs["lammps"]:
            continue
        print(f"{planet}: {len(runs['ripples'])} runs of ours, {len(runs['lammps'])} of LAMMPS (2 ranks); "
              "mean +- standard error over seeds (one run: its own error; nan: none)")
        print(f"  {'quantity':24} {'ours':>22} {'LAMMPS':>22} {'z':>6}")
        for key in runs["ripples"][0]:
            a, ea = mean_err([r[key] for r in runs["ripples"]])
            b, eb = mean_err([r[key] for r in runs["lammps"]])
            z = (b - a) / math.sqrt(ea * ea + eb * eb) if ea > 0 or eb > 0 else float("nan")
            flag = "  <- beyond 3 errors" if abs(z) > 3 else ""
            print(f"  {key:24} {a:12.5g} +- {ea:<8.2g} {b:12.5g} +- {eb:<8.2g} {z:+6.1f}{flag}")
            rows.append([planet, key, a, ea, b, eb, z])
    with open(os.path.join(root, "agreement.csv"), "w") as f:
        f.write("# ripples dem against ripples-mpi dem --engine lammps (validation/dem_engines/run.sh)\n")
        f.write("planet,quantity,ours,ours_err,lammps,lammps_err,z\n")
        for r in rows:
            f.write(",".join([r[0], r[1]] + [f"{x:.6g}" for x in r[2:]]) + "\n")


main(sys.argv[1])
