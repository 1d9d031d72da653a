"""Reading ripples CSV files from the plotting scripts: '#' header lines, then a row of column names."""
import io

import numpy as np


def read_csv(path):
    lines = [line for line in open(path) if not line.startswith("#")]
    return np.genfromtxt(io.StringIO("".join(lines)), delimiter=",", names=True)
