#!/usr/bin/env bash
# Convergence of the automaton to the linear theory (exponential lag), one knob at a time, at the
# points where a bias would show first: Mars at lambda = 150 d (shorter than <l>), Earth at 250 d
# (next to lambda_max) and Venus at 1000 d (small sigma) for the grain quantum, Mars 150 d for the
# other knobs. Each knob is varied around the defaults with every other setting at its default:
#   quantum (grain quantum q, d), dx (lattice spacing, d), slope (initial k A), bed_refresh
#   (events between refreshes of the bed seen by landings), flight_density (grains in flight per
#   d), repose_slope (angle-of-repose relaxation; 0 = off).
# Each point: antithetic pairs in rounds of 8 until sigma_err <= 5 % of sigma_max, seed 1.
# Outputs (committed): convergence.csv, convergence.txt, convergence.png and cache/ (one --summary
# JSON per point). Points already in cache/ are not rerun, so a killed run resumes.
# Rerun: bash validation/splash_convergence/run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${RIPPLES_BIN:-$root/build/bin/ripples}
py=${RIPPLES_PYTHON:-/usr/bin/python3}
cache=$here/cache
mkdir -p "$cache"

declare -A values=(
  [quantum]="0.02 0.01 0.005 0.0025 0.00125"
  [dx]="0.5 1 2"
  [slope]="0.01 0.02 0.04"
  [bed-refresh]="1 64"
  [flight-density]="0.25 1 4"
  [repose-slope]="0 0.6"
)
knobs=${KNOBS:-"quantum dx slope bed-refresh flight-density repose-slope"}  # KNOBS=... measures a subset

declare -A defaults=([quantum]=0.0025 [dx]=1 [slope]=0.02 [bed-refresh]=64 [flight-density]=1 [repose-slope]=0.6)

point() {  # planet lambda knob value
  local file="$cache/$1-$2-$3-$4.json"
  [[ -s $file ]] && return
  if [[ $3 != quantum && $4 == "${defaults[$3]}" && -s $cache/$1-$2-quantum-${defaults[quantum]}.json ]]; then
    cp "$cache/$1-$2-quantum-${defaults[quantum]}.json" "$file"  # the defaults: the same run
    return
  fi
  "$bin" splash --params "$root/params/$1.toml" --lambda "$2" --seed 1 --"$3" "$4" --summary 2>/dev/null > "$file.tmp"
  mv "$file.tmp" "$file"
  echo "measured $1 $2 --$3 $4" >&2
}

# The grain quantum at all three points, the other knobs at Mars 150 d, where the bias showed.
# PLOT_ONLY=1: tables and figure from the points in cache/, measuring none.
[[ -n ${PLOT_ONLY:-} ]] || for spec in "mars 150" "earth 250" "venus 1000"; do
  set -- $spec
  for knob in $knobs; do
    [[ $knob != quantum && $1 != mars ]] && continue
    for v in ${values[$knob]}; do point "$1" "$2" "$knob" "$v"; done
  done
done

"$py" - "$here" "$("$bin" --version)" "$knobs" <<'PY'
import json, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
here, version, knobs = sys.argv[1], sys.argv[2], sys.argv[3].split()
rows = []
for name in sorted(os.listdir(os.path.join(here, "cache"))):
    if not name.endswith(".json"):
        continue
    planet, lam, rest = name[:-5].split("-", 2)
    knob, value = rest.rsplit("-", 1)
    j = json.load(open(os.path.join(here, "cache", name)))
    rows.append((planet, float(lam), knob, float(value), j))
with open(os.path.join(here, "convergence.csv.tmp"), "w") as f:
    f.write(f"# ripples {version} splash convergence, one knob at a time (others at their defaults); seed 1, default effort\n")
    f.write("# units: lambda, quantum, dx in d; sigma in phi0/d; c in phi0; z = (measured - theory) / standard error\n")
    f.write("planet,lambda,knob,value,sigma,sigma_err,sigma_theory,z_sigma,c,c_err,c_theory,z_c,members,events\n")
    for p, lam, knob, v, j in rows:
        zs = (j["sigma"] - j["sigma_theory"]) / j["sigma_err"]
        zc = (j["c"] - j["c_theory"]) / j["c_err"]
        f.write(f"{p},{lam:g},{knob},{v:g},{j['sigma']:.6e},{j['sigma_err']:.3e},{j['sigma_theory']:.6e},{zs:.2f},"
                f"{j['c']:.6f},{j['c_err']:.6f},{j['c_theory']:.6f},{zc:.2f},{j['members']},{j['events']}\n")
os.replace(os.path.join(here, "convergence.csv.tmp"), os.path.join(here, "convergence.csv"))

with open(os.path.join(here, "convergence.txt"), "w") as f:
    f.write(f"{'planet':6} {'lambda':>6} {'knob':>15} {'value':>8} {'z_sigma':>8} {'z_c':>7} {'c - c_theory':>13} {'members':>7}\n")
    for p, lam, knob, v, j in rows:
        zs = (j["sigma"] - j["sigma_theory"]) / j["sigma_err"]
        zc = (j["c"] - j["c_theory"]) / j["c_err"]
        f.write(f"{p:6} {lam:6.0f} {knob:>15} {v:8g} {zs:+8.2f} {zc:+7.2f} {j['c'] - j['c_theory']:+13.4f} {j['members']:7d}\n")
print(open(os.path.join(here, "convergence.txt")).read(), end="")

colours = {"mars": "tab:red", "earth": "tab:blue", "venus": "goldenrod"}
knobs = [k for k in knobs if any(row[2] == k for row in rows)]  # the knobs measured so far
fig, axes = plt.subplots(2, len(knobs), figsize=(3.2 * len(knobs) + 1, 6.4), sharey="row", squeeze=False)
for col, knob in enumerate(knobs):
    for p in colours:
        r = sorted((v, j) for pp, lam, k, v, j in rows if pp == p and k == knob)
        if not r:
            continue
        x = [v for v, _ in r]
        axes[0, col].plot(x, [(j["sigma"] - j["sigma_theory"]) / j["sigma_err"] for _, j in r], "o-", color=colours[p], label=p)
        axes[1, col].plot(x, [(j["c"] - j["c_theory"]) / j["c_err"] for _, j in r], "o-", color=colours[p], label=p)
    for ax in axes[:, col]:
        ax.axhspan(-3, 3, color="0.9")
        ax.axhline(0, color="k", lw=0.8)
        if knob in ("quantum", "dx", "flight-density", "bed-refresh"):
            ax.set_xscale("log")
        ax.grid(alpha=0.3)
    axes[1, col].set_xlabel(knob)
axes[0, 0].set_ylabel(r"$(\sigma - \sigma_{theory})/\mathrm{s.e.}$")
axes[1, 0].set_ylabel(r"$(c - c_{theory})/\mathrm{s.e.}$")
axes[0, 0].legend(fontsize=8, title="Mars 150 d, Earth 250 d, Venus 1000 d", title_fontsize=7)
fig.suptitle("splash automaton against the linear theory, one knob at a time (grey: within 3 standard errors)", fontsize=10)
fig.tight_layout()
fig.savefig(os.path.join(here, "convergence.png"), dpi=120)
PY
