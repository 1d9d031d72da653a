# The AVX2 build of the automaton's stage must define nothing but Automaton::stage_avx2,
# Automaton::land_near_avx2 and Automaton::land_window_avx2 (strong symbols, used only where the CPU has AVX2): a weak
# (inline or template) function compiled there for AVX2 could be the copy the linker keeps for the
# portable code, and crash on a CPU without AVX2.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
lib=$(cd "$(dirname "$bin")/../src" && pwd)/libripples.a
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
member=$(ar t "$lib" | grep '^automaton_stage_avx2\.cpp\.o$' || true)
if [[ -z $member ]]; then echo "no AVX2 stage in this build (not x86-64, or RIPPLES_NATIVE)"; exit 0; fi
(cd "$tmp" && ar x "$lib" "$member")
defined=$(nm -C "$tmp/$member" | awk '$2 ~ /^[TtWwVvuDdBb]$/ && $2 != "t" && $2 != "d" && $2 != "b" {sub(/^[0-9a-f]+ . /, ""); print}' | sort | tr '\n' ';')
expect_exit 0 '^ripples::splash::Automaton::land_near_avx2\(double const\*, double const\*, double const\*, double\*, bool\*, unsigned long\) const;ripples::splash::Automaton::land_window_avx2\(double const\*, double const\*, double const\*, double\*, int const\*, unsigned long\) const;ripples::splash::Automaton::stage_avx2\(unsigned long\);$' -- echo "$defined"
finish
