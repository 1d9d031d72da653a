// Automaton::stage for CPUs with AVX2 (see automaton_stage.inc): compiled with -mavx2 -mno-fma
// -ffp-contract=off, so that it rounds like the portable build, with the landings searched in
// vectors (landing_simd.hpp). `flatten` inlines every inline function it calls, so that no AVX2 copy
// of a shared inline function is emitted here for the linker to pick for the portable code
// (tests/cli/isa_symbols.sh checks the object's symbols).
#include "landing_simd.hpp"

#define RIPPLES_STAGE_LANDING_SIMD
#define RIPPLES_STAGE_NAME stage_avx2
#define RIPPLES_STAGE_ATTRIBUTES __attribute__((flatten))
#include "automaton_stage.inc"
