#include "simd_isa.hpp"

#include <hwy/highway.h>

#include <cstdint>
#include <cstring>

namespace ripples {

// The kernels are compiled for HWY_TARGETS under the same HWY_DISABLED_TARGETS as here.
SimdIsa widest_simd_isa() {
    const int64_t cpu = hwy::SupportedTargets();
#if HWY_TARGETS & HWY_AVX3
    if (cpu & HWY_AVX3) return SimdIsa::avx512;
#endif
#if HWY_TARGETS & HWY_AVX2
    if (cpu & HWY_AVX2) return SimdIsa::avx2;
#endif
    (void)cpu;
    return SimdIsa::portable;
}

const char* to_string(SimdIsa isa) {
    switch (isa) {
        case SimdIsa::avx512:
            return "avx512";
        case SimdIsa::avx2:
            return "avx2";
        case SimdIsa::portable:
            break;
    }
    return "portable";
}

SimdIsa simd_isa_from_string(const char* name) {
    if (name != nullptr && std::strcmp(name, "portable") == 0) return SimdIsa::portable;
    if (name != nullptr && std::strcmp(name, "avx2") == 0) return SimdIsa::avx2;
    return SimdIsa::avx512;
}

}  // namespace ripples
