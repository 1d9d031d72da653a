// contacts_portable (contact_kernel.hpp) eight list entries at a time with AVX-512: the
// partners gathered, each operation of the scalar loop applied lane by lane in the same order
// (no FMA: this file is built with -mno-fma -ffp-contract=off, so every result rounds as in the
// portable build), and the touching lanes summed one by one in list order. Only the touching
// test runs for every listed partner; the force, with its square root and two divisions, for the
// eight at once. Nothing but contacts_avx512 may be defined here (tests/cli/isa_symbols.sh).
#include "contact_kernel.hpp"

#include <immintrin.h>

namespace ripples::dem::kernel {

[[gnu::flatten]] void contacts_avx512(const ContactInputs& in, const int* list, const double* list_gamma, int count, GrainContacts& g) {
    const __m512d xi = _mm512_set1_pd(g.xi), zi = _mm512_set1_pd(g.zi), ri = _mm512_set1_pd(g.ri);
    const __m512d vxi = _mm512_set1_pd(g.vxi), vzi = _mm512_set1_pd(g.vzi), spin_i = _mm512_set1_pd(g.spin_i);
    const __m512d L = _mm512_set1_pd(in.length), half = _mm512_set1_pd(in.half_length), minus_half = _mm512_set1_pd(-in.half_length);
    const __m512d k = _mm512_set1_pd(in.stiffness), mu = _mm512_set1_pd(in.friction), zero = _mm512_setzero_pd();
    const __m512d sign = _mm512_set1_pd(-0.0);
    const Grain me{g.zi, g.ri, g.wake_force, g.fast, g.near_planes};
    const double *X = in.x, *Z = in.z, *VX = in.vx, *VZ = in.vz, *W = in.spin, *R = in.radius;
    ContactSums s = g.sums;
    alignas(64) double fx[8], fz[8], ft[8], fn[8], overlap[8];
    // The list has room for 24 entries, so eight indices from any base below count are readable.
    for (int base = 0; base < count; base += 8) {
        const int left = count - base;
        const __mmask8 valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
        const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(list + base));
        const __m512d xj = _mm512_mask_i32gather_pd(zero, valid, idx, X, 8);
        const __m512d zj = _mm512_mask_i32gather_pd(zero, valid, idx, Z, 8);
        const __m512d rj = _mm512_mask_i32gather_pd(zero, valid, idx, R, 8);
        const __m512d dx0 = _mm512_sub_pd(xi, xj);
        const __mmask8 wrap_down = _mm512_cmp_pd_mask(dx0, half, _CMP_GT_OQ);
        const __mmask8 wrap_up = _mm512_mask_cmp_pd_mask(__mmask8(~wrap_down), dx0, minus_half, _CMP_LT_OQ);
        const __m512d dx = _mm512_mask_add_pd(_mm512_mask_sub_pd(dx0, wrap_down, dx0, L), wrap_up, dx0, L);
        const __m512d dz = _mm512_sub_pd(zi, zj), rs = _mm512_add_pd(ri, rj);
        const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dz, dz));
        // Touching: !(d2 >= rs^2) && d2 != 0, as the scalar loop's test (unordered compares).
        __mmask8 touch = _mm512_mask_cmp_pd_mask(valid, d2, _mm512_mul_pd(rs, rs), _CMP_NGE_UQ);
        touch = _mm512_mask_cmp_pd_mask(touch, d2, zero, _CMP_NEQ_UQ);
        if (!touch) continue;
        const __m512d vxj = _mm512_mask_i32gather_pd(zero, touch, idx, VX, 8);
        const __m512d vzj = _mm512_mask_i32gather_pd(zero, touch, idx, VZ, 8);
        const __m512d wj = _mm512_mask_i32gather_pd(zero, touch, idx, W, 8);
        const __m512d gamma = _mm512_maskz_loadu_pd(touch, list_gamma + base);
        const __m512d dist = _mm512_sqrt_pd(d2), nx = _mm512_div_pd(dx, dist), nz = _mm512_div_pd(dz, dist);
        const __m512d delta = _mm512_sub_pd(rs, dist);
        // contact_force (contact_law.hpp), operation for operation.
        const __m512d vrx = _mm512_sub_pd(vxi, vxj), vrz = _mm512_sub_pd(vzi, vzj), spin_j = _mm512_mul_pd(rj, wj);
        const __m512d normal = _mm512_sub_pd(_mm512_mul_pd(k, delta),
                                             _mm512_mul_pd(gamma, _mm512_add_pd(_mm512_mul_pd(vrx, nx), _mm512_mul_pd(vrz, nz))));
        const __m512d minus_vrx = _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(vrx), _mm512_castpd_si512(sign)));
        const __m512d vt = _mm512_sub_pd(
            _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(minus_vrx, nz), _mm512_mul_pd(vrz, nx)), spin_i), spin_j);
        const __m512i sign_bits = _mm512_castpd_si512(sign);
        const __m512d abs_vt = _mm512_castsi512_pd(_mm512_andnot_si512(sign_bits, _mm512_castpd_si512(vt)));
        const __m512d abs_fn = _mm512_castsi512_pd(_mm512_andnot_si512(sign_bits, _mm512_castpd_si512(normal)));
        const __m512d viscous = _mm512_mul_pd(gamma, abs_vt), coulomb = _mm512_mul_pd(mu, abs_fn);
        const __m512d capped = _mm512_min_pd(viscous, coulomb);  // viscous < coulomb ? viscous : coulomb
        // -copysign(capped, vt)
        const __m512i magnitude = _mm512_andnot_si512(sign_bits, _mm512_castpd_si512(capped));
        const __m512i signed_ft = _mm512_or_si512(magnitude, _mm512_and_si512(sign_bits, _mm512_castpd_si512(vt)));
        const __m512d tangential = _mm512_castsi512_pd(_mm512_xor_si512(signed_ft, sign_bits));
        _mm512_store_pd(fx, _mm512_sub_pd(_mm512_mul_pd(normal, nx), _mm512_mul_pd(tangential, nz)));
        _mm512_store_pd(fz, _mm512_add_pd(_mm512_mul_pd(normal, nz), _mm512_mul_pd(tangential, nx)));
        _mm512_store_pd(ft, tangential);
        _mm512_store_pd(fn, normal);
        _mm512_store_pd(overlap, delta);
        for (unsigned bits = touch; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits), n = base + lane;
            add_contact(in, me, s, g.carried, n, list[n], fx[lane], fz[lane], ft[lane], fn[lane], overlap[lane]);
        }
    }
    g.sums = s;
}

}  // namespace ripples::dem::kernel
