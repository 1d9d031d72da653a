"""Reading ripples output files: '#' header lines, then a row of column names."""
import io

import numpy as np


def read_csv(path):
    lines = [line for line in open(path) if not line.startswith("#")]
    return np.genfromtxt(io.StringIO("".join(lines)), delimiter=",", names=True)


def read_header(path):
    """The '# key: value' lines at the top of a ripples output file, as a dict of strings."""
    header = {}
    for line in open(path):
        if not line.startswith("#"):
            break
        if line.startswith("# ") and ": " in line:
            key, value = line[2:].split(": ", 1)
            header[key] = value.strip()
    return header


def header_field(path, key):
    """One header value; a clear exit if the file does not have it."""
    value = read_header(path).get(key)
    if value is None:
        raise SystemExit(f"{path}: no '# {key}:' line in the header")
    return value
