#!/usr/bin/env python3
"""The transport load of steady DEM runs against the excess shear stress.

In steady transport the grains above a plane h carry tau_g(h) = rho_f u*^2 - tau_f(h) (the stress
balance), and their buoyant weight W(h) (the transport load M g~ above h) is held up by the bed.
The ratio mu_b(h) = tau_g(h) / W(h) is the granular friction coefficient of Pahtz & Duran (2018):
M g~ = (tau - tau_f) / mu_b. For a moving-grain density n the load is n times a grain's weight,
so at fixed Theta a density 1/50 d^-2 fixes what the fluid must still carry near the bed. This
script reads each run's stress.csv (columns weight_above and friction) and summary.json and prints,
per run: Theta, n, the fluid stress tau_f and the friction mu_b at 1, 2 and 5 d, and the fluid
stress at 2 d that the same profile would need if n were `target` (default 1/50 d^-2):
tau_f*(2 d) = rho_f u*^2 - mu_b(2 d) W(2 d) target / n, in Shields units.

usage: transport_load.py [--target N] RUN_DIR [RUN_DIR ...]
Stresses in Shields units (tau / ((rho_p - rho_f) g d)); n in grains per d^2 (width 1 d).
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from ripples_plot.tables import header_field, read_csv  # noqa: E402


def read_stress(path):
    d = read_csv(path)
    if "weight_above" not in d.dtype.names:
        raise SystemExit(f"{path}: no weight_above column (a run older than 2026-12-13); rerun it")
    return {float(r["height"]): {k: float(r[k]) for k in d.dtype.names} for r in np.atleast_1d(d)}


def main(argv):
    target = 1 / 50
    if argv[:1] == ["--target"]:
        target, argv = float(argv[1]), argv[2:]
    print(f"{'run':24s} {'Theta':>6s} {'n/d^2':>7s} "
          + " ".join(f"{'tau_f(' + str(h) + ')':>10s} {'mu_b(' + str(h) + ')':>9s}" for h in (1, 2, 5))
          + f" {'tau_f*(2) at n=' + format(target, '.3f'):>20s}")
    for d in argv:
        s = json.load(open(os.path.join(d, "summary.json")))
        rows = read_stress(os.path.join(d, "stress.csv"))
        theta = s["shields"]
        unit = 1.0 / (1.0 - 1.0 / density_ratio(d))  # stress in rho_p g d -> Shields units
        n = s["moving_grains_per_area"]
        cells = []
        for h in (1.0, 2.0, 5.0):
            r = rows.get(h)
            cells.append(f"{r['tau_fluid'] * unit:10.4f} {r['friction']:9.2f}" if r else f"{'-':>10s} {'-':>9s}")
        r2 = rows.get(2.0)
        need = (theta - r2["tau_grains"] * unit * target / n) if r2 and n > 0 else float("nan")
        print(f"{os.path.basename(os.path.normpath(d)):24s} {theta:6.3f} {n:7.4f} " + " ".join(cells) + f" {need:20.4f}")


def density_ratio(d):
    """rho_p/rho_f from the stress.csv header's conditions line."""
    conditions = header_field(os.path.join(d, "stress.csv"), "conditions")
    return float(conditions.split("rho_p/rho_f =")[1].split(",")[0])


if __name__ == "__main__":
    main(sys.argv[1:])
