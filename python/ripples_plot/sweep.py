"""PNGs for a `ripples sweep` output directory.

2-D sweeps: map of c(lambda_max)/phi0 (diverging colours, the c = 0 ripple/antiripple boundary
in black) with lambda_max contours. 1-D sweeps: lambda_max and c(lambda_max) against the varied
key; if <l> moves, c(lambda_max) against <l> with the fitted law (<l>/<l>_c)^gamma - 1.

usage: python3 -m ripples_plot sweep DIR
"""
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import TwoSlopeNorm


def read(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith("#")]
    names = lines[0].strip().split(",")
    values = np.array([[float(v) for v in l.split(",")] for l in lines[1:]])
    return names, values


def two_d(d, names, v):
    k1, k2 = names[0], names[1]
    x, y = np.unique(v[:, 0]), np.unique(v[:, 1])
    shape = (len(x), len(y))
    c = v[:, names.index("c_at_lambda_max")].reshape(shape)
    lam = v[:, names.index("lambda_max")].reshape(shape)
    fig, ax = plt.subplots(figsize=(7, 5.2))
    finite = np.isfinite(c)
    span = np.nanmax(np.abs(c)) if finite.any() else 1.0
    norm = TwoSlopeNorm(vmin=-span, vcenter=0.0, vmax=span)
    mesh = ax.pcolormesh(x, y, c.T, cmap="RdBu_r", norm=norm, shading="nearest")
    fig.colorbar(mesh, ax=ax, label=r"$c(\lambda_{max})/\varphi_0$  (< 0: antiripples)")
    if (c < 0).any() and (c > 0).any():
        ax.contour(x, y, c.T, levels=[0.0], colors="k", linewidths=2)
    cs = ax.contour(x, y, lam.T, colors="0.3", linewidths=0.8, levels=8)
    ax.clabel(cs, fmt="%.0f d", fontsize=7)
    for axis, key, vals in (("x", k1, x), ("y", k2, y)):
        if len(vals) > 2 and vals[0] > 0 and np.allclose(np.diff(np.log(vals)), np.log(vals[1] / vals[0])):
            getattr(ax, f"set_{axis}scale")("log")
    ax.set_xlabel(k1)
    ax.set_ylabel(k2)
    ax.set_title(r"ripple speed at $\lambda_{max}$; black: $c=0$; grey: $\lambda_{max}$ (d)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "speed_map.png"), dpi=130)


def one_d(d, names, v):
    key = names[0]
    x = v[:, 0]
    hop = v[:, names.index("mean_hop")]
    c = v[:, names.index("c_at_lambda_max")]
    lam = v[:, names.index("lambda_max")]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    a.plot(x, lam, "o-", ms=3)
    a.set_xlabel(key)
    a.set_ylabel(r"$\lambda_{max}/d$")
    logx = x[0] > 0 and len(x) > 2 and np.allclose(np.diff(np.log(x)), np.log(x[1] / x[0]))
    if logx:
        a.set_xscale("log")
    a.grid(alpha=0.3)
    fits_path = os.path.join(d, "critical_hop.json")
    if os.path.exists(fits_path) and np.ptp(hop) > 0:
        fits = json.load(open(fits_path))
        b.plot(hop, c, "o", ms=3, label="sweep")
        grid = np.geomspace(np.nanmin(hop), np.nanmax(hop), 200)
        for name, style in (("fit", "-"), ("fit_exponent_2_5", "--")):
            f = fits.get(name)
            if f:
                b.plot(grid, f["amplitude"] * ((grid / f["mean_hop_critical"]) ** f["exponent"] - 1), style,
                       label=r"$%.3f[(\langle\ell\rangle/%.1f)^{%.3f}-1]$" % (f["amplitude"], f["mean_hop_critical"], f["exponent"]))
        if fits.get("mean_hop_critical"):
            b.axvline(fits["mean_hop_critical"], color="k", lw=0.8)
        b.set_xscale("log")
        b.set_xlabel(r"$\langle\ell\rangle/d$")
    else:
        b.plot(x, c, "o-", ms=3)
        b.set_xlabel(key)
        if logx:
            b.set_xscale("log")
    b.axhline(0, color="0.5", lw=0.8)
    b.set_ylabel(r"$c(\lambda_{max})/\varphi_0$")
    b.grid(alpha=0.3)
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "speed_curve.png"), dpi=130)


def main(argv):
    (d,) = argv
    names, v = read(os.path.join(d, "sweep.csv"))
    coords = [n for n in names if n not in ("mean_hop", "lambda_max", "sigma_max", "c_at_lambda_max",
                                              "lambda_marginal", "eps_theta") and not n.endswith("_err")]
    if len(coords) >= 2:
        two_d(d, names, v)
    else:
        one_d(d, names, v)

