"""Plot dispersion CSVs of `ripples dispersion` in the style of Lester et al. Fig. 4:
(a) sigma d/phi0 against lambda/d, (b) c/phi0 against lambda/<l>; negative values dashed.

usage: python3 -m ripples_plot dispersion OUT.png FILE.csv [FILE.csv ...]
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from .tables import read_header  # noqa: E402

COLOURS = {"mars": "tab:red", "earth": "tab:blue", "titan": "tab:green", "venus": "goldenrod"}


def read(path):
    header = read_header(path)
    with open(path) as f:
        rows = [line for line in f if not line.startswith("#")]
    names = rows[0].strip().split(",")
    values = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    return header, {n: values[:, i] for i, n in enumerate(names)}


def signed(ax, x, y, colour, label):
    pos = np.where(y >= 0, y, np.nan)
    neg = np.where(y < 0, -y, np.nan)
    ax.plot(x, pos, "-", color=colour, label=label)
    ax.plot(x, neg, "--", color=colour)


def main(argv):
    out, paths = argv[0], argv[1:]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for path in paths:
        header, d = read(path)
        name = path.rsplit("/", 1)[-1].split(".")[0]
        colour = COLOURS.get(name, None)
        mean_hop = float(header.get("mean_hop", "nan"))
        signed(a, d["lambda"], d["sigma"], colour, name.capitalize())
        signed(b, d["lambda_over_mean_hop"], d["c"], colour, f"{name.capitalize()} (<l> = {mean_hop:.0f} d)")
        i = np.argmax(d["sigma"])
        a.plot(d["lambda"][i], d["sigma"][i], "o", color=colour)
    for ax in (a, b):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    a.set_xlabel(r"$\lambda/d$")
    a.set_ylabel(r"$|\sigma|\,d/\varphi_0$  (dashed: $\sigma<0$)")
    a.set_ylim(1e-5, 1e-1)
    a.set_title("(a) growth rate; dots: fastest-growing mode")
    b.set_xlabel(r"$\lambda/\langle\ell\rangle$")
    b.set_ylabel(r"$|c|/\varphi_0$  (dashed: $c<0$, antiripples)")
    b.set_ylim(1e-3, 10)
    b.set_title("(b) propagation speed")
    fig.suptitle("ripples dispersion: Table M1 power laws, first-order lag", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=130)

