#!/usr/bin/env bash
# The objects built for a wider instruction set than the baseline (the automaton's stage for AVX2,
# the DEM's time step for AVX2 and AVX-512) must define nothing but their own strong functions, which
# run only where the CPU has that set: a weak (inline or template) function compiled there could be
# the copy the linker keeps for the portable code, and crash on a CPU without it.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
lib=$(cd "$(dirname "$bin")/../src" && pwd)/libripples.a
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
defines_only() {  # object-file regex-of-the-sorted-';'-joined-definitions
  local member
  member=$(ar t "$lib" | grep "^$1\$" || true)
  if [[ -z $member ]]; then echo "no $1 in this build (not x86-64, or RIPPLES_NATIVE)"; return; fi
  (cd "$tmp" && ar x "$lib" "$member")
  local defined
  defined=$(nm -C "$tmp/$member" | awk '$2 ~ /^[TtWwVvuDdBb]$/ && $2 != "t" && $2 != "d" && $2 != "b" {sub(/^[0-9a-f]+ . /, ""); print}' | sort | tr '\n' ';')
  expect_exit 0 "$2" -- echo "$defined"
}
defines_only 'automaton_stage_avx2\.cpp\.o' '^ripples::splash::Automaton::stage_avx2\(unsigned long\);$'
# the landing search's vector builds: each target's in its own namespace, and the dispatch
defines_only 'landing_simd\.cpp\.o' '^(ripples::splash::landing::(N_[A-Z0-9_]+::(Near|Window)|near|window|widest_simd_isa)\([^;]*\);)+$'
# the time step's vector builds: each target's passes in its own namespace, and the dispatch
defines_only 'step_kernel_simd\.cpp\.o' '^(ripples::dem::kernel::(N_[A-Z0-9_]+::(ForcesSimd|IntegrateSimd)|forces_simd|integrate_simd|widest_simd_isa)\([^;]*\);)+$'
defines_only 'slab_kernel_simd\.cpp\.o' '^(ripples::dem::kernel::(N_[A-Z0-9_]+::ForcesSlabSimd|forces_slab_simd|widest_simd_isa)\([^;]*\);)+$'
finish
