// The vector builds of the SIMD kernels (the DEM's time step, step_kernel_simd.cpp and
// slab_kernel_simd.cpp; the automaton's landing search, landing_simd.cpp): Highway targets AVX-512
// and AVX2, chosen at run time. Include
// this before any Highway header: it fixes the targets every kernel is compiled for.
#pragma once

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL)
#endif

namespace ripples {

enum class SimdIsa { portable, avx2, avx512 };  // in widening order
SimdIsa widest_simd_isa();                       // the widest build this binary has and the CPU runs
const char* to_string(SimdIsa isa);              // "portable", "avx2", "avx512"
// A cap by name ("portable", "avx2"); anything else, or none, leaves the widest (avx512).
SimdIsa simd_isa_from_string(const char* name);

}  // namespace ripples
