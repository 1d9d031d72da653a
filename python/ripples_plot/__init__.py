"""Figures from ripples output files.

Each figure is a module with main(argv); `python3 -m ripples_plot FIGURE ARGS...` draws one:
  spacetime  SPACETIME.nc OUT.png       Z(x, t) of `ripples splash --flat` (Fig. 4b insets)
  sweep      DIR                        maps or curves of a `ripples sweep` directory
  dispersion OUT.png FILE.csv ...       sigma(lambda) and c(lambda) of `ripples dispersion` (Fig. 4)
  calibration CALIBRATED.toml OUT.png   the laws of `ripples calibrate` (Fig. 3, Fig. 1e)
`ripples_plot.tables` reads the CSV files and their '# key: value' headers.
"""
