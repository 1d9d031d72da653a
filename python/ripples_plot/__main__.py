"""python3 -m ripples_plot FIGURE ARGS...: draw one figure (the list is in the package docstring)."""
import importlib
import sys

import ripples_plot

FIGURES = ("spacetime", "sweep", "dispersion", "calibration")


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in FIGURES:
        sys.exit(f"usage: python3 -m ripples_plot {{{','.join(FIGURES)}}} ARGS...\n{ripples_plot.__doc__}")
    importlib.import_module(f"ripples_plot.{sys.argv[1]}").main(sys.argv[2:])


if __name__ == "__main__":
    main()
