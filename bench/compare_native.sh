#!/usr/bin/env bash
# The portable x86-64 build against one compiled for this machine (-DRIPPLES_NATIVE=ON, i.e.
# -march=native), measured in one run: the two benchmark binaries run alternately, `rounds` times
# each (this VM's speed drifts by up to 20 % between minutes), and the best of each is compared.
# usage: bench/compare_native.sh [BUILD_DIR] [ROUNDS]   (BUILD_DIR: the portable build, default build;
#        the native build goes to BUILD_DIR-native; run it on an otherwise idle machine)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
rounds=${2:-3}
native=$build-native
cmake -S "$root" -B "$native" -DCMAKE_BUILD_TYPE=Release -DRIPPLES_NATIVE=ON -DRIPPLES_BUILD_TESTS=OFF > /dev/null
cmake --build "$native" -j2 --target ripples_bench_dem ripples_bench_splash > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cases=("ripples_bench_dem SettledBed/threads:1/sleep:0/columns:1" "ripples_bench_splash BM_Impacts_Default")
for ((r = 0; r < rounds; r++)); do
  for c in "${cases[@]}"; do
    read -r program filter <<< "$c"
    for kind in portable native; do
      dir=$build; [[ $kind == native ]] && dir=$native
      "$dir/bin/$program" --benchmark_filter="^$filter" --benchmark_format=json 2> /dev/null > "$kind-$program-$r.json"
    done
  done
done
/usr/bin/python3 - "$rounds" <<'PY'
import glob, json, sys
rounds = int(sys.argv[1])
def rate(b):
    return b.get("particle_steps_per_second") or b.get("items_per_second")
best = {}
for path in glob.glob("*.json"):
    kind, program = path.split("-")[0], path.split("-")[1]
    for b in json.load(open(path))["benchmarks"]:
        key = (program, b["name"], kind)
        best[key] = max(best.get(key, 0), rate(b))
print(f"best of {rounds} alternating runs; rate = particle-steps/s (DEM) or impacts/s (splash)")
print(f"{'case':58s} {'portable':>12s} {'native':>12s} {'native/portable':>16s}")
for (program, name, kind) in sorted(best):
    if kind != "portable":
        continue
    p, n = best[(program, name, "portable")], best.get((program, name, "native"), float("nan"))
    print(f"{program + ' ' + name:58s} {p:12.4g} {n:12.4g} {n / p:16.2f}")
PY
