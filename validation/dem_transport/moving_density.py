#!/usr/bin/env python3
"""Grains in flight per d^2 of bed under several definitions, from a `ripples dem` event log.

The summary's moving_grains_per_area counts every grain whose centre is above the crossing plane
(0.7 d above the coarse-grained surface), however short its hop. The paper counts "particles in
transport" (~1/50 d^-2, Table M1 caption) without a definition, so this script splits the same
flights by hop length and by apex height: a flight is a grain's lift-off (upward crossing)
followed by its next crossing, downward. Each definition's density is the summary's figure times
the fraction of all flight time spent in the flights it keeps (the log also spans the spin-up,
which the summary's average leaves out, so fractions are the robust part). The column `se` is the
standard error of the density over the averaging window from the means of blocks of 50 sqrt(d/g)
(flight time per block; transport near threshold comes in bursts, so blocks shorter than a burst
would understate it).

usage: moving_density.py RUN_DIR [RUN_DIR ...]   (each with events.csv and summary.json)
"""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from ripples_plot.tables import header_field, read_csv  # noqa: E402

HOPS = [0, 1, 2, 5, 10, 20, 50]      # d
APEX = [0.5, 1, 2, 5]                # d above the crossing plane
BLOCK = 50.0                         # sqrt(d/g)


def flights(events):
    by_grain = {}
    for e in events:
        by_grain.setdefault(int(e["grain"]), []).append(e)
    out = []
    for seq in by_grain.values():
        seq.sort(key=lambda e: e["t"])
        for a, b in zip(seq, seq[1:]):
            if a["direction"] > 0 and b["direction"] < 0:
                out.append((b["t"] - a["t"], abs(b["x"] - a["x"]), a["vz"], a["t"]))  # x is unwrapped in the log
    return out


def averaging_start(d):
    """Start of the run's time averages, from wind.csv's content line."""
    path = os.path.join(d, "wind.csv")
    content = header_field(path, "content")
    if "from t = " not in content:
        raise SystemExit(f"{path}: no averaging start in the content line")
    return float(content.split("from t = ")[1])


def bed_length(d):
    """The periodic length L from events.csv's '# length:' line."""
    return float(header_field(os.path.join(d, "events.csv"), "length"))


def block_error(f, start, end, length):
    """Standard error of the flight-time density over [start, end] from block means."""
    n = int((end - start) // BLOCK)
    if n < 2:
        return float("nan")
    busy = [0.0] * n
    for dt, _, _, t0 in f:
        a, b = t0, t0 + dt
        for k in range(max(0, int((a - start) // BLOCK)), min(n, int((b - start) // BLOCK) + 1)):
            lo, hi = start + k * BLOCK, start + (k + 1) * BLOCK
            busy[k] += max(0.0, min(b, hi) - max(a, lo))
    means = [x / (BLOCK * length) for x in busy]
    m = sum(means) / n
    return (sum((x - m) ** 2 for x in means) / (n - 1) / n) ** 0.5


def main(dirs):
    print(f"{'run':28s} {'summary':>8s} {'se':>7s} " + " ".join(f"{'l>' + str(h):>7s}" for h in HOPS) + " "
          + " ".join(f"{'apex>' + str(h):>8s}" for h in APEX) + "   (grains in flight per d^2)")
    for d in dirs:
        summary = json.load(open(os.path.join(d, "summary.json")))
        table = read_csv(os.path.join(d, "events.csv"))
        events = [{k: float(r[k]) for k in table.dtype.names} for r in table]
        if not events:
            continue
        f = flights(events)
        total = sum(dt for dt, _, _, _ in f)
        n = summary["moving_grains_per_area"]
        by_hop = [n * sum(dt for dt, l, _, _ in f if l > h) / total for h in HOPS]
        # apex above the plane from the lift-off speed (ballistic, unit reduced gravity)
        by_apex = [n * sum(dt for dt, _, vz, _ in f if 0.5 * vz * vz > h) / total for h in APEX]
        se = block_error(f, averaging_start(d), summary["time"], bed_length(d))
        name = os.path.basename(os.path.normpath(d))
        print(f"{name:28s} {summary['moving_grains_per_area']:8.4f} {se:7.4f} " + " ".join(f"{v:7.4f}" for v in by_hop) + " "
              + " ".join(f"{v:8.4f}" for v in by_apex))


if __name__ == "__main__":
    main(sys.argv[1:])
