#!/usr/bin/env bash
# Particle-steps per second of Venus transport (Table M1; every grain integrated, 20 sqrt(d/g)
# after 2 of settling) against bed length and parallelism, both engines in one run: our time step
# on 1 and 2 threads, LAMMPS (`ripples-mpi dem --engine lammps`) on 1 and 2 ranks. The ratio column is
# each case's rate over our time step on one thread at the same length (the baseline of the run).
# GEOMETRY=slab measures the quasi-3-D slab (`ripples dem`'s default geometry) in both engines instead of the
# plane; both with the local mixing length.
# Keep the machine otherwise idle.   usage: [GEOMETRY=plane|slab] bench/dem_engines.sh [BUILD] [LENGTHS]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}; lengths=${2:-"200 800"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
rate() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$1"; }
geometry=${GEOMETRY:-plane}
common=(--params "$root/params/venus.toml" --geometry "$geometry" --mixing-length local --time 20 --settle-time 2
  --average-after 0 --summary)
printf "%-8s %-22s %14s %8s\n" length case particle-steps/s ratio
for L in $lengths; do
  base=
  for c in "ripples 1" "ripples 2" "lammps 1" "lammps 2"; do
    set -- $c
    out=$work/$1-$2-$L
    if [[ $1 == ripples ]]; then
      "$build/bin/ripples" dem "${common[@]}" --length "$L" --threads "$2" --out "$out" > "$out.json" 2>/dev/null
    else
      mpirun -np "$2" "$build/bin/ripples-mpi" dem --engine lammps "${common[@]}" --length "$L" --out "$out" \
        > "$out.json" 2>/dev/null
    fi
    r=$(rate "$out.json"); base=${base:-$r}
    printf "%-8s %-22s %14.4g %8.3f\n" "$L" "$1 ($2 $([[ $1 == ripples ]] && echo threads || echo ranks))" "$r" \
      "$(/usr/bin/python3 -c "print($r / $base)")"
  done
done
