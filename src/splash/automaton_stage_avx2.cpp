// Automaton::stage for CPUs with AVX2 (see automaton_stage.inc): compiled with -mavx2 -mno-fma
// -ffp-contract=off, so that it rounds like the portable build. `flatten` inlines every inline
// function it calls, so that no AVX2 copy of a shared inline function is emitted here for the
// linker to pick for the portable code (tests/CMakeLists.txt checks the object's symbols).
#include "ripples/splash/automaton.hpp"

#include <immintrin.h>

namespace ripples::splash {

// Automaton::land_near on four grains per step. Each operation is the scalar one's, in its order
// (floor for fast_floor, a blend on h0's sign bit for the node choice, the gathered heights of
// cells i - 1 .. i + 2), so the results are the same bits (unit test).
std::size_t Automaton::land_near_avx2(const double* x_up, const double* l0, const double* cot, double* l, bool* near,
                                      std::size_t n) const {
    const double* z = seen_.data() + kPad;
    const __m256d inv_dx = _mm256_set1_pd(inv_dx_), half = _mm256_set1_pd(0.5), one = _mm256_set1_pd(1.0),
                  two = _mm256_set1_pd(2.0), zero = _mm256_setzero_pd(), dx = _mm256_set1_pd(dx_),
                  length = _mm256_set1_pd(length_), inv_length = _mm256_set1_pd(inv_length_),
                  negate = _mm256_set1_pd(-0.0);
    const __m128i minus_one = _mm_set1_epi32(-1), plus_one = _mm_set1_epi32(1), plus_two = _mm_set1_epi32(2);
    const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    // the masked form: GCC 12 warns that the plain one's pass-through operand is uninitialised
    auto gather = [&](__m128i index) { return _mm256_mask_i32gather_pd(zero, z, index, all, 8); };
    std::size_t j = 0;
    for (; j + 4 <= n; j += 4) {
        const __m256d xu = _mm256_loadu_pd(x_up + j), hop = _mm256_loadu_pd(l0 + j), c = _mm256_loadu_pd(cot + j);
        const __m256d yu = _mm256_sub_pd(_mm256_mul_pd(xu, inv_dx), half);
        const __m256d fl_u = _mm256_floor_pd(yu);
        const __m128i iu = _mm256_cvttpd_epi32(fl_u);
        const __m256d fu = _mm256_sub_pd(yu, fl_u);
        const __m256d z_up = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, fu), gather(iu)),
                                           _mm256_mul_pd(fu, gather(_mm_add_epi32(iu, plus_one))));
        __m256d flat = _mm256_add_pd(xu, hop);
        flat = _mm256_sub_pd(flat, _mm256_mul_pd(length, _mm256_floor_pd(_mm256_mul_pd(flat, inv_length))));
        const __m256d y = _mm256_sub_pd(_mm256_mul_pd(flat, inv_dx), half);
        const __m256d fl = _mm256_floor_pd(y);
        const __m128i i = _mm256_cvttpd_epi32(fl);
        const __m256d f = _mm256_sub_pd(y, fl);
        const __m256d z_m1 = gather(_mm_add_epi32(i, minus_one)), z_0 = gather(i),
                      z_p1 = gather(_mm_add_epi32(i, plus_one)),
                      z_p2 = gather(_mm_add_epi32(i, plus_two));
        const __m256d neg_c = _mm256_xor_pd(c, negate);
        const __m256d z_flat = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, f), z_0), _mm256_mul_pd(f, z_p1));
        const __m256d h0 = _mm256_mul_pd(neg_c, _mm256_sub_pd(z_up, z_flat));
        const __m256d longer = _mm256_blendv_pd(zero, one, h0);  // picks where h0's sign bit is set
        const __m256d step = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(two, longer), one), dx);
        const __m256d z_next = _mm256_blendv_pd(z_0, z_p1, h0), z_after = _mm256_blendv_pd(z_m1, z_p2, h0);
        const __m256d t1 = _mm256_mul_pd(_mm256_sub_pd(longer, f), dx), t2 = _mm256_add_pd(t1, step);
        const __m256d h1 = _mm256_sub_pd(t1, _mm256_mul_pd(c, _mm256_sub_pd(z_up, z_next)));
        const __m256d h2 = _mm256_sub_pd(t2, _mm256_mul_pd(c, _mm256_sub_pd(z_up, z_after)));
        const __m256d first = _mm256_add_pd(hop, _mm256_div_pd(_mm256_mul_pd(t1, h0), _mm256_sub_pd(h0, h1)));
        const __m256d second =
            _mm256_add_pd(_mm256_add_pd(hop, t1), _mm256_div_pd(_mm256_mul_pd(step, h1), _mm256_sub_pd(h1, h2)));
        const __m256d in_first = _mm256_and_pd(
            _mm256_and_pd(_mm256_cmp_pd(_mm256_mul_pd(h1, step), zero, _CMP_GE_OQ),
                          _mm256_cmp_pd(_mm256_add_pd(hop, t1), zero, _CMP_GT_OQ)),
            _mm256_cmp_pd(h0, h1, _CMP_NEQ_UQ));
        const __m256d in_second = _mm256_and_pd(
            _mm256_and_pd(_mm256_cmp_pd(_mm256_mul_pd(h2, step), zero, _CMP_GE_OQ),
                          _mm256_cmp_pd(_mm256_add_pd(hop, t2), zero, _CMP_GT_OQ)),
            _mm256_cmp_pd(h1, h2, _CMP_NEQ_UQ));
        _mm256_storeu_pd(l + j, _mm256_blendv_pd(second, first, in_first));
        const int found = _mm256_movemask_pd(_mm256_or_pd(in_first, in_second));
        for (int k = 0; k < 4; ++k) near[j + k] = (found >> k) & 1;
    }
    return j;
}

}  // namespace ripples::splash

#define RIPPLES_STAGE_LANDING_AVX2
#define RIPPLES_STAGE_NAME stage_avx2
#define RIPPLES_STAGE_ATTRIBUTES __attribute__((flatten))
#include "automaton_stage.inc"
