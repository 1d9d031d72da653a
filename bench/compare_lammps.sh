#!/usr/bin/env bash
# DEM throughput against LAMMPS on the same settled bed, stiffness and time step, measured in
# One run: particle-steps per second of ripples_bench_dem's SettledBed cases and of
# LAMMPS (pair gran/hooke, bench/lammps/settled_bed.in) on 1 core and on 2 MPI ranks.
# usage: bench/compare_lammps.sh [BUILD_DIR [FILTER [BASE]]]   (LAMMPS: scripts/install-deps.sh --with-lammps)
#        FILTER: a --benchmark_filter for ripples_bench_dem (default: every SettledBed and Transport case)
#        BASE: another build's ripples_bench_dem (a copy of the binary), run in the same job on the
#              same bed; each case is then also given as a ratio to the base's case of the same name
#              (a base whose cases are named portable:0/1 stands for isa:0/1)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
command -v lmp > /dev/null || { echo "compare_lammps: lmp not found; run scripts/install-deps.sh --with-lammps" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
filter=${2:-SettledBed|Transport}
"$build/bin/ripples_bench_dem" --benchmark_filter="$filter" --benchmark_format=json > ripples.json
if [[ -n ${3:-} ]]; then "$3" --benchmark_filter="${filter//isa:/portable:}|$filter" --benchmark_format=json > base.json; fi
read -r kn dt mu zeta grains < <(awk '{v[$1] = $2} END {print v["kn"], v["dt"], v["mu"], v["zeta"], v["grains"]}' bench_dem_bed.params)
# LAMMPS' damping is gamma_n m_eff v_n; ours 2 zeta sqrt(m_eff k_n) v_n: equal for two grains of diameter d.
gamman=$(python3 -c "import math; print(2*$zeta*math.sqrt($kn/(math.pi/12)))")
steps=10000
lammps() {  # $1: launcher prefix
  $1 lmp -in "$root/bench/lammps/settled_bed.in" -var data bench_dem_bed.data -var kn "$kn" -var gamman "$gamman" -var mu "$mu" \
    -var dt "$dt" -var steps "$steps" -log lammps.log -screen none
  grep "^Loop time" lammps.log | tail -1
}
one=$(lammps "")
two=""
if command -v mpirun > /dev/null; then two=$(lammps "mpirun --allow-run-as-root --oversubscribe -np 2" || true); fi
/usr/bin/python3 - "$one" "$two" "$grains" <<'PY'
import json, os, re, sys
one, two, grains = sys.argv[1], sys.argv[2], int(float(sys.argv[3]))
base = {}
if os.path.exists("base.json"):
    base = {b["name"].replace("portable:", "isa:"): b["particle_steps_per_second"]
            for b in json.load(open("base.json"))["benchmarks"]}
def rate(line):
    m = re.search(r"Loop time of ([0-9.e+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
    return (int(m.group(3)) * int(m.group(4)) / float(m.group(1)), int(m.group(2))) if m else (None, None)
l1, _ = rate(one)
l2, p2 = rate(two) if two else (None, None)
runs = json.load(open("ripples.json"))["benchmarks"]
print(f"settled bed: {grains} grains; LAMMPS 1 core: {l1:.4g} particle-steps/s" + (f"; LAMMPS {p2} MPI ranks: {l2:.4g}" if l2 else ""))
print(f"{'case':38s} {'particle-steps/s':>16s} {'/ LAMMPS 1 core':>16s}" + (f" {'/ LAMMPS 2 ranks':>17s}" if l2 else "")
      + (f" {'/ base':>8s}" if base else ""))
for b in runs:
    r = b["particle_steps_per_second"]
    line = f"{b['name']:38s} {r:16.4g} {r / l1:16.2f}"
    if l2: line += f" {r / l2:17.2f}"
    if base: line += f" {r / base[b['name']]:8.3f}" if b["name"] in base else f" {'-':>8s}"
    print(line)
PY
