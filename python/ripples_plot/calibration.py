"""Figures like the paper's Fig. 3 and Fig. 1e from a params file written by `ripples calibrate`:
P0(l), n_up(l), eps(l), cot theta(l) against l on log axes ([table] points, [transport] fits;
a reference params file, e.g. Table M1, dashed), and the exceedance probability F(L > l).
usage: python3 -m ripples_plot calibration CALIBRATED.toml OUT.png [--reference PARAMS.toml] [--label TEXT]"""
import argparse
import tomllib

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def laws(t):
    """The power-law forms of Methods (P0, n_up, eps, cot theta) from a [transport] table."""
    mu, alpha, lmin = t["mu"], t["alpha"], t["l_min"]
    grid = np.geomspace(max(lmin, 1e-3), 50 * mu, 20000)
    p_raw = grid ** (alpha - 1) * np.exp(-grid / mu)
    norm = np.trapz(p_raw, grid)
    mean_gn = np.trapz(grid ** t["gamma_n"] * p_raw, grid) / norm
    return {
        "P0": lambda l: np.where(l < lmin, np.nan, l ** (alpha - 1) * np.exp(-l / mu) / norm),
        "n_up": lambda l: l ** t["gamma_n"] / mean_gn,
        "eps": lambda l: t["eps_1d"] * l ** t["gamma_eps"],
        "cot_theta": lambda l: t["cot_theta_1d"] * l ** t["gamma_theta"],
    }


def main(argv):
    ap = argparse.ArgumentParser(prog="ripples_plot calibration")
    ap.add_argument("calibrated")
    ap.add_argument("out")
    ap.add_argument("--reference")
    ap.add_argument("--label", default="calibrated")
    a = ap.parse_args(argv)
    cal = tomllib.load(open(a.calibrated, "rb"))
    tab, fit = cal["table"], cal.get("fit", {})
    l = np.array(tab["l"])
    count = np.array(tab["count"], dtype=float)
    fits = laws(cal["transport"])
    ref = laws(tomllib.load(open(a.reference, "rb"))["transport"]) if a.reference else None
    ll = np.geomspace(l.min(), l.max(), 200)

    fig, axes = plt.subplots(2, 2, figsize=(9, 7))
    panels = [("P0", "$P_0(\\ell)$ ($d^{-1}$)"), ("n_up", "$n_\\uparrow(\\ell)$"), ("eps", "$\\bar\\varepsilon(\\ell)$ (d)"),
              ("cot_theta", "$\\cot\\theta(\\ell)$")]
    for ax, (key, ylabel) in zip(axes.flat, panels):
        y = np.array(tab[key], dtype=float)
        ok = (count > 0) & (y > 0)
        # Poisson error bars from the hop counts of each bin.
        err = y[ok] / np.sqrt(count[ok])
        ax.errorbar(l[ok], y[ok], yerr=err, fmt="o", ms=3, color="tab:blue", label=a.label + " (table)")
        ax.loglog(ll, fits[key](ll), "k-", lw=1.2, label="power-law fit")
        if ref:
            ax.loglog(ll, ref[key](ll), "--", color="tab:red", lw=1, label="reference (Table M1)")
        ax.set_xlabel("hop length $\\ell$ (d)")
        ax.set_ylabel(ylabel)
    axes[0, 0].legend(fontsize=7, frameon=False, loc="upper right")
    p0_pos = np.array(tab["P0"], dtype=float)
    axes[0, 0].set_ylim(bottom=max(p0_pos[p0_pos > 0].min() / 10, 1e-12))
    # Fig. 1e inset: exceedance probability of hop lengths.
    ins = axes[0, 0].inset_axes([0.12, 0.12, 0.34, 0.34])
    p0 = np.array(tab["P0"], dtype=float)
    edges = np.sqrt(l[:-1] * l[1:])
    widths = np.diff(np.concatenate([[l[0] ** 2 / edges[0]], edges, [l[-1] ** 2 / edges[-1]]]))
    mass = p0 * widths
    exceed = 1 - np.cumsum(mass) / mass.sum()
    ins.loglog(l[exceed > 0], exceed[exceed > 0], ".", color="tab:blue", ms=2)
    ins.set_title("$F(L > \\ell)$", fontsize=7)
    ins.tick_params(labelsize=6)
    t = cal["transport"]
    fig.suptitle(f"{a.label}: $\\mu$ = {t['mu']:.0f} d, $\\alpha$ = {t['alpha']:.2f}, $\\gamma_n$ = {t['gamma_n']:.2f}, "
                 f"$\\gamma_\\varepsilon$ = {t['gamma_eps']:.2f}, $\\gamma_\\theta$ = {t['gamma_theta']:.2f}; "
                 f"$\\langle n_\\uparrow\\rangle$ = {fit.get('mean_replacement', float('nan')):.3f}, "
                 f"{int(fit.get('impacts', 0))} impacts", fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
