// Automaton::stage for CPUs with AVX2 (see automaton_stage.inc): compiled with -mavx2 -mno-fma
// -ffp-contract=off, so that it rounds like the portable build. `flatten` inlines every inline
// function it calls, so that no AVX2 copy of a shared inline function is emitted here for the
// linker to pick for the portable code (tests/CMakeLists.txt checks the object's symbols).
#include "ripples/splash/automaton.hpp"

#include <immintrin.h>

namespace ripples::splash {

namespace {
// z[i] for four cell indices (the masked form: GCC 12 warns that the plain one's pass-through
// operand is uninitialised)
__m256d gather(const double* z, __m128i index) {
    return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), z, index,
                                    _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
}
// The lattice interval of x, y = x / dx - 1/2 between nodes i = floor(y) and i + 1, f = y - i
struct Bracket {
    __m128i i;
    __m256d f;
};
Bracket bracket(__m256d x, __m256d inv_dx) {
    const __m256d y = _mm256_sub_pd(_mm256_mul_pd(x, inv_dx), _mm256_set1_pd(0.5));
    const __m256d fl = _mm256_floor_pd(y);
    return {_mm256_cvttpd_epi32(fl), _mm256_sub_pd(y, fl)};
}
// (1 - f) z[i] + f z[i + 1]: the bed height between the nodes
__m256d interpolate(const double* z, const Bracket& b) {
    return _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_set1_pd(1.0), b.f), gather(z, b.i)),
                         _mm256_mul_pd(b.f, gather(z, _mm_add_epi32(b.i, _mm_set1_epi32(1)))));
}
}  // namespace

// Automaton::land_near on four grains per step. Each operation is the scalar one's, in its order
// (floor for fast_floor, a blend on h0's sign bit for the node choice, the gathered heights of
// cells i - 1 .. i + 2), so the results are the same bits (unit test).
std::size_t Automaton::land_near_avx2(const double* x_up, const double* l0, const double* cot, double* l,
                                      bool* near, std::size_t n) const {
    const double* z = seen_.data() + kPad;
    const __m256d inv_dx = _mm256_set1_pd(inv_dx_), one = _mm256_set1_pd(1.0), two = _mm256_set1_pd(2.0),
                  zero = _mm256_setzero_pd(), dx = _mm256_set1_pd(dx_), length = _mm256_set1_pd(length_),
                  inv_length = _mm256_set1_pd(inv_length_), negate = _mm256_set1_pd(-0.0);
    const __m128i minus_one = _mm_set1_epi32(-1), plus_one = _mm_set1_epi32(1), plus_two = _mm_set1_epi32(2);
    std::size_t j = 0;
    for (; j + 4 <= n; j += 4) {
        const __m256d xu = _mm256_loadu_pd(x_up + j), hop = _mm256_loadu_pd(l0 + j),
                      c = _mm256_loadu_pd(cot + j);
        const __m256d z_up = interpolate(z, bracket(xu, inv_dx));
        __m256d flat = _mm256_add_pd(xu, hop);
        flat = _mm256_sub_pd(flat, _mm256_mul_pd(length, _mm256_floor_pd(_mm256_mul_pd(flat, inv_length))));
        const Bracket at = bracket(flat, inv_dx);
        const __m128i i = at.i;
        const __m256d f = at.f;
        const __m256d z_m1 = gather(z, _mm_add_epi32(i, minus_one)), z_0 = gather(z, i),
                      z_p1 = gather(z, _mm_add_epi32(i, plus_one)),
                      z_p2 = gather(z, _mm_add_epi32(i, plus_two));
        const __m256d neg_c = _mm256_xor_pd(c, negate);
        const __m256d z_flat =
            _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, f), z_0), _mm256_mul_pd(f, z_p1));
        const __m256d h0 = _mm256_mul_pd(neg_c, _mm256_sub_pd(z_up, z_flat));
        const __m256d longer = _mm256_blendv_pd(zero, one, h0);  // picks where h0's sign bit is set
        const __m256d step = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(two, longer), one), dx);
        const __m256d z_next = _mm256_blendv_pd(z_0, z_p1, h0), z_after = _mm256_blendv_pd(z_m1, z_p2, h0);
        const __m256d t1 = _mm256_mul_pd(_mm256_sub_pd(longer, f), dx), t2 = _mm256_add_pd(t1, step);
        const __m256d h1 = _mm256_sub_pd(t1, _mm256_mul_pd(c, _mm256_sub_pd(z_up, z_next)));
        const __m256d h2 = _mm256_sub_pd(t2, _mm256_mul_pd(c, _mm256_sub_pd(z_up, z_after)));
        const __m256d first = _mm256_add_pd(hop, _mm256_div_pd(_mm256_mul_pd(t1, h0), _mm256_sub_pd(h0, h1)));
        const __m256d second = _mm256_add_pd(_mm256_add_pd(hop, t1),
                                             _mm256_div_pd(_mm256_mul_pd(step, h1), _mm256_sub_pd(h1, h2)));
        const __m256d in_first =
            _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_mul_pd(h1, step), zero, _CMP_GE_OQ),
                                        _mm256_cmp_pd(_mm256_add_pd(hop, t1), zero, _CMP_GT_OQ)),
                          _mm256_cmp_pd(h0, h1, _CMP_NEQ_UQ));
        const __m256d in_second =
            _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_mul_pd(h2, step), zero, _CMP_GE_OQ),
                                        _mm256_cmp_pd(_mm256_add_pd(hop, t2), zero, _CMP_GT_OQ)),
                          _mm256_cmp_pd(h1, h2, _CMP_NEQ_UQ));
        _mm256_storeu_pd(l + j, _mm256_blendv_pd(second, first, in_first));
        const int found = _mm256_movemask_pd(_mm256_or_pd(in_first, in_second));
        for (int k = 0; k < 4; ++k) near[j + k] = (found >> k) & 1;
    }
    return j;
}

namespace {
// wrap(x_up + l0) of Automaton::wrap, lane by lane: in [0, L) as it is, else reduced and then put
// back into range.
inline __m256d wrap_lanes(__m256d raw, __m256d length, __m256d inv_length) {
    const __m256d zero = _mm256_setzero_pd();
    __m256d w = _mm256_sub_pd(raw, _mm256_mul_pd(length, _mm256_floor_pd(_mm256_mul_pd(raw, inv_length))));
    w = _mm256_blendv_pd(w, _mm256_sub_pd(w, length), _mm256_cmp_pd(w, length, _CMP_GE_OQ));
    w = _mm256_blendv_pd(w, _mm256_add_pd(w, length), _mm256_cmp_pd(w, zero, _CMP_LT_OQ));
    const __m256d in_range =
        _mm256_and_pd(_mm256_cmp_pd(raw, zero, _CMP_GE_OQ), _mm256_cmp_pd(raw, length, _CMP_LT_OQ));
    return _mm256_blendv_pd(w, raw, in_range);
}

// The landing between the bracketing nodes (t_prev, h_prev) and (t, h) where the walk stopped: the
// linear root of h, or, for a walk that went back behind the take-off, the point behind it.
inline __m256d landing_root(__m256d hop, __m256d tp, __m256d hp, __m256d tc, __m256d hc, __m256d back_at) {
    const __m256d behind = _mm256_div_pd(_mm256_mul_pd(_mm256_add_pd(hop, tp), hop), _mm256_add_pd(hp, hop));
    const __m256d crossing =
        _mm256_add_pd(_mm256_add_pd(hop, tp),
                      _mm256_div_pd(_mm256_mul_pd(_mm256_sub_pd(tc, tp), hp), _mm256_sub_pd(hp, hc)));
    return _mm256_blendv_pd(crossing, behind, back_at);
}
}  // namespace

// Automaton::land_linear on four listed grains per step, its walk over the first kWindow nodes
// with a mask of the lanes still walking: the same operations in the same order (wrap as blends,
// the accumulated t, the check behind the take-off before the root), so the same bits (unit test).
void Automaton::land_window_avx2(const double* x_up, const double* l0, const double* cot, double* l,
                                 const int* which, std::size_t count) const {
    const double* z = seen_.data() + kPad;
    const __m256d inv_dx = _mm256_set1_pd(inv_dx_), one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd(),
                  dx = _mm256_set1_pd(dx_), length = _mm256_set1_pd(length_),
                  inv_length = _mm256_set1_pd(inv_length_), negate = _mm256_set1_pd(-0.0);
    const __m128i plus_one = _mm_set1_epi32(1);
    for (std::size_t g = 0; g < count; g += 4) {
        int lane[4];
        for (int k = 0; k < 4; ++k)
            lane[k] = which[g + k < count ? g + k : count - 1];  // the last group padded
        const __m256d xu = _mm256_setr_pd(x_up[lane[0]], x_up[lane[1]], x_up[lane[2]], x_up[lane[3]]);
        const __m256d hop = _mm256_setr_pd(l0[lane[0]], l0[lane[1]], l0[lane[2]], l0[lane[3]]);
        const __m256d c = _mm256_setr_pd(cot[lane[0]], cot[lane[1]], cot[lane[2]], cot[lane[3]]);
        const __m256d z_up = interpolate(z, bracket(xu, inv_dx));
        const Bracket at = bracket(wrap_lanes(_mm256_add_pd(xu, hop), length, inv_length), inv_dx);
        const __m128i i = at.i;
        const __m256d f = at.f;
        const __m256d z_flat = interpolate(z, at);
        const __m256d h0 = _mm256_mul_pd(_mm256_xor_pd(c, negate), _mm256_sub_pd(z_up, z_flat));
        const __m256d flat_bed = _mm256_cmp_pd(h0, zero, _CMP_EQ_OQ);  // the walk returns l0
        const __m256d longer = _mm256_cmp_pd(h0, zero, _CMP_LT_OQ);
        const __m256d step = _mm256_blendv_pd(_mm256_xor_pd(dx, negate), dx, longer);
        __m256d t = _mm256_blendv_pd(_mm256_mul_pd(_mm256_xor_pd(f, negate), dx),
                                     _mm256_mul_pd(_mm256_sub_pd(one, f), dx), longer);
        const __m128i longer_i = _mm256_cvtpd_epi32(_mm256_and_pd(longer, one));         // 1 or 0
        __m128i node = _mm_add_epi32(i, longer_i);                                       // i + 1 or i
        const __m128i dir = _mm_sub_epi32(_mm_add_epi32(longer_i, longer_i), plus_one);  // +1 or -1
        __m256d t_prev = zero, h_prev = h0, done = flat_bed, back_at = zero;
        __m256d tp = zero, hp = zero, tc = zero, hc = zero;  // the bracketing nodes where each lane stopped
        for (int m = 1; m <= kWindow; ++m) {
            const __m256d h = _mm256_sub_pd(t, _mm256_mul_pd(c, _mm256_sub_pd(z_up, gather(z, node))));
            const __m256d back =
                _mm256_andnot_pd(longer, _mm256_cmp_pd(_mm256_add_pd(hop, t), zero, _CMP_LE_OQ));
            const __m256d root = _mm256_blendv_pd(_mm256_cmp_pd(h, zero, _CMP_LE_OQ),
                                                  _mm256_cmp_pd(h, zero, _CMP_GE_OQ), longer);
            const __m256d stop = _mm256_andnot_pd(done, _mm256_or_pd(back, root));
            tp = _mm256_blendv_pd(tp, t_prev, stop);
            hp = _mm256_blendv_pd(hp, h_prev, stop);
            tc = _mm256_blendv_pd(tc, t, stop);
            hc = _mm256_blendv_pd(hc, h, stop);
            back_at = _mm256_or_pd(back_at, _mm256_and_pd(stop, back));
            done = _mm256_or_pd(done, stop);
            if (_mm256_movemask_pd(done) == 0xf) break;
            t_prev = t;
            h_prev = h;
            t = _mm256_add_pd(t, step);
            node = _mm_add_epi32(node, dir);
        }
        const __m256d result = _mm256_blendv_pd(landing_root(hop, tp, hp, tc, hc, back_at), hop, flat_bed);
        double out[4];
        _mm256_storeu_pd(out, result);
        const int found = _mm256_movemask_pd(done);
        for (int k = 0; k < 4 && g + k < count; ++k)
            l[lane[k]] = (found >> k) & 1 ? out[k] : land_linear(x_up[lane[k]], l0[lane[k]], cot[lane[k]]);
    }
}

}  // namespace ripples::splash

#define RIPPLES_STAGE_LANDING_AVX2
#define RIPPLES_STAGE_NAME stage_avx2
#define RIPPLES_STAGE_ATTRIBUTES __attribute__((flatten))
#include "automaton_stage.inc"
