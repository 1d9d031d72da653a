#!/usr/bin/env bash
# The same benchmarks of two builds in one run, alternating (base, new, base, new, ...) so that a
# slow spell of the machine hits both: the ratio new/base of each case's rate (median of the rounds).
# usage: bench/compare_builds.sh BASE_BUILD NEW_BUILD BENCH FILTER [ROUNDS]
#   BENCH: ripples_bench_dem or ripples_bench_splash; FILTER: a --benchmark_filter regex.
# Pin it to one core (taskset -c 1) and keep the machine otherwise idle.
set -euo pipefail
base=$(cd "$1" && pwd); new=$(cd "$2" && pwd); bench=$3; filter=$4; rounds=${5:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for r in $(seq 1 "$rounds"); do
  for which in base new; do
    dir=$base; [[ $which == new ]] && dir=$new
    (cd "$work" && "$dir/bin/$bench" --benchmark_filter="$filter" --benchmark_format=json > "$work/$which.$r.json")
  done
done
/usr/bin/python3 - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
def rates(which):
    out = {}
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{work}/{which}.{r}.json"))["benchmarks"]:
            rate = b.get("particle_steps_per_second") or b.get("items_per_second") or 1e9 / b["real_time"]
            out.setdefault(b["name"], []).append(rate)
    return out
base, new = rates("base"), rates("new")
print(f"{'case':66} {'base':>10} {'new':>10} {'new/base':>8}  (median of {rounds} rounds, rates per second)")
for name in base:
    b, n = statistics.median(base[name]), statistics.median(new[name])
    print(f"{name:66} {b:10.4g} {n:10.4g} {n / b:8.3f}")
PY
