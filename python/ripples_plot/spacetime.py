"""Space-time PNG of a `ripples splash --flat` run, like the insets of Fig. 4b: Z(x, t) - <Z>
as an image, x along the wind, time upwards.

usage: python3 -m ripples_plot spacetime spacetime.nc out.png
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from netCDF4 import Dataset


def main(argv):
    path, out = argv
    with Dataset(path) as nc:
        x = nc["x"][:]
        t = nc["time"][:]
        z = np.array(nc["Z"][:], dtype=float)
        title = getattr(nc, "params", "")
    z -= z.mean(axis=1, keepdims=True)
    span = np.percentile(np.abs(z[len(z) // 2:]), 99) or 1.0
    fig, ax = plt.subplots(figsize=(8, 4.5))
    mesh = ax.pcolormesh(x, t, z, cmap="copper", vmin=-span, vmax=span, shading="auto")
    fig.colorbar(mesh, ax=ax, label=r"$Z - \langle Z\rangle$ (d)")
    ax.set_xlabel(r"$x/d$ (wind $\rightarrow$)")
    ax.set_ylabel(r"$t\,\varphi_0/d$")
    ax.set_title(f"splash automaton from a flat bed: {title}", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)

