// The automaton's landing search (Methods eq. Dl) for several grains at once, in SIMD vectors
// (landing_simd.cpp: Highway, built for AVX-512 and AVX2 from one source and chosen at run time).
// Each function applies Automaton::land_near's and land_linear's operations in their order, so it
// gives their bits (tests/unit/test_splash.cpp); the staged loop built for AVX2
// (automaton_stage_avx2.cpp) calls them. Internal to src/splash.
#pragma once

#include "../simd_isa.hpp"

#include <cstddef>

namespace ripples::splash::landing {

using Isa = SimdIsa;
Isa in_use();           // the stage's: the widest, capped by Automaton::request_stage_isa (automaton_stage.cpp)

// The bed as landings see it: z[c] the height of cell c, with periodic images for c in
// [-pad, cells + pad]; nodes at (c + 1/2) dx.
struct Lattice {
    const double* z;
    double dx, inv_dx, length, inv_length;
};

// land_near for the first n - n % lanes of n grains (x_up, l0, cot -> l, near); returns how many.
std::size_t near(Isa isa, const Lattice& bed, const double* x_up, const double* l0, const double* cot, double* l,
                 bool* near, std::size_t n);

// land_linear's walk over its first `nodes` nodes for the grains listed in `which` (indices into
// x_up, l0, cot and l): found[g] says whether grain which[g] landed within them (l written), else
// the caller walks on.
void window(Isa isa, const Lattice& bed, int nodes, const double* x_up, const double* l0, const double* cot,
            double* l, const int* which, bool* found, std::size_t count);

}  // namespace ripples::splash::landing
