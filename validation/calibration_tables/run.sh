#!/usr/bin/env bash
# Tables against fits: which parts of the DEM calibrations' tables move their dispersion relation
# away from the power-law fits', what calibrate's table rule (--bin-max-error) does to them, and
# how noisy and biased each table path is at DEM size on synthetic data from known laws (study.py
# says how).
# Outputs (committed): study.txt, synthetic.csv, tables.png; cache/ (not in git) holds the variants.
# SETS=N synthetic calibrations per planet (default 20).
# Rerun: bash validation/calibration_tables/run.sh   (about 5 min on one core)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
"${RIPPLES_PYTHON:-/usr/bin/python3}" "$here/study.py" "$here" "${RIPPLES_BIN:-$root/build/bin/ripples}"
