#!/usr/bin/env bash
# The AVX-512 build of the DEM's contact loop must define nothing but
# ripples::dem::kernel::contacts_avx512 (a strong symbol, called only where the CPU has AVX-512): a
# weak (inline or template) function compiled there for AVX-512 could be the copy the linker keeps
# for the portable code, and crash on a CPU without AVX-512.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
lib=$(cd "$(dirname "$bin")/../src" && pwd)/libripples.a
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
member=$(ar t "$lib" | grep '^contact_kernel_avx512\.cpp\.o$' || true)
if [[ -z $member ]]; then echo "no AVX-512 contact loop in this build (not x86-64, or RIPPLES_NATIVE)"; exit 0; fi
(cd "$tmp" && ar x "$lib" "$member")
defined=$(nm -C "$tmp/$member" | awk '$2 ~ /^[TtWwVvuDdBb]$/ && $2 != "t" && $2 != "d" && $2 != "b" {sub(/^[0-9a-f]+ . /, ""); print}' | sort | tr '\n' ';')
expect_exit 0 '^ripples::dem::kernel::contacts_avx512\(ripples::dem::kernel::ContactInputs const&, int const\*, double const\*, int, ripples::dem::kernel::GrainContacts&\);$' -- echo "$defined"
finish
