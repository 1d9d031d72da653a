// step_kernel.hpp's passes with AVX-512: eight grains at a time for drag, gravity and the
// integration, eight list entries at a time for each grain's contacts. Every operation of the
// portable code (forces.cpp, contact_kernel.hpp) is applied lane by lane in the same order
// (built with -mno-fma -ffp-contract=off, so every result rounds as in the portable build);
// a grain's touching contacts are summed one by one in list order. Nothing but the two passes
// may be defined here (tests/cli/isa_symbols.sh): an inline function compiled for AVX-512
// could be the copy the linker keeps for the portable code.
#include "step_kernel.hpp"

#include <immintrin.h>

namespace ripples::dem::kernel {
namespace {

inline __m512d negate(__m512d v) { return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(v), _mm512_set1_epi64(INT64_MIN))); }
inline __m512d absolute(__m512d v) { return _mm512_castsi512_pd(_mm512_andnot_si512(_mm512_set1_epi64(INT64_MIN), _mm512_castpd_si512(v))); }

// dx into (-L/2, L/2] as the scalar `if (dx > half) dx -= L; else if (dx < -half) dx += L;`.
inline __m512d wrap(__m512d dx, __m512d L, __m512d half, __m512d minus_half) {
    const __mmask8 down = _mm512_cmp_pd_mask(dx, half, _CMP_GT_OQ);
    const __mmask8 up = _mm512_mask_cmp_pd_mask(__mmask8(~down), dx, minus_half, _CMP_LT_OQ);
    return _mm512_mask_add_pd(_mm512_mask_sub_pd(dx, down, dx, L), up, dx, L);
}

// contacts_portable (contact_kernel.hpp) for one grain, eight list entries at a time.
[[gnu::always_inline]] inline void grain_contacts(const ContactInputs& in, const int* list, const double* list_gamma, int count, const Grain& me,
                                                  double xi_, double vxi_, double vzi_, double spin_i_, ContactSums& s, double* carried) {
    const __m512d xi = _mm512_set1_pd(xi_), zi = _mm512_set1_pd(me.zi), ri = _mm512_set1_pd(me.ri);
    const __m512d vxi = _mm512_set1_pd(vxi_), vzi = _mm512_set1_pd(vzi_), spin_i = _mm512_set1_pd(spin_i_);
    const __m512d L = _mm512_set1_pd(in.length), half = _mm512_set1_pd(in.half_length), minus_half = _mm512_set1_pd(-in.half_length);
    const __m512d k = _mm512_set1_pd(in.stiffness), mu = _mm512_set1_pd(in.friction), zero = _mm512_setzero_pd();
    const __m512i sign = _mm512_set1_epi64(INT64_MIN);
    alignas(64) double fx[8], fz[8], ft[8], fn[8], overlap[8];
    // The list has room for list_capacity (a multiple of 8) entries: eight from any base below count are readable.
    for (int base = 0; base < count; base += 8) {
        const int left = count - base;
        const __mmask8 valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
        const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(list + base));
        const __m512d xj = _mm512_mask_i32gather_pd(zero, valid, idx, in.x, 8);
        const __m512d zj = _mm512_mask_i32gather_pd(zero, valid, idx, in.z, 8);
        const __m512d rj = _mm512_mask_i32gather_pd(zero, valid, idx, in.radius, 8);
        const __m512d dx = wrap(_mm512_sub_pd(xi, xj), L, half, minus_half);
        const __m512d dz = _mm512_sub_pd(zi, zj), rs = _mm512_add_pd(ri, rj);
        const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dz, dz));
        // Touching: !(d2 >= rs^2) && d2 != 0, as the scalar loop's test (unordered compares).
        __mmask8 touch = _mm512_mask_cmp_pd_mask(valid, d2, _mm512_mul_pd(rs, rs), _CMP_NGE_UQ);
        touch = _mm512_mask_cmp_pd_mask(touch, d2, zero, _CMP_NEQ_UQ);
        if (!touch) continue;
        const __m512d vxj = _mm512_mask_i32gather_pd(zero, touch, idx, in.vx, 8);
        const __m512d vzj = _mm512_mask_i32gather_pd(zero, touch, idx, in.vz, 8);
        const __m512d wj = _mm512_mask_i32gather_pd(zero, touch, idx, in.spin, 8);
        const __m512d gamma = _mm512_maskz_loadu_pd(touch, list_gamma + base);
        const __m512d dist = _mm512_sqrt_pd(d2), nx = _mm512_div_pd(dx, dist), nz = _mm512_div_pd(dz, dist);
        const __m512d delta = _mm512_sub_pd(rs, dist);
        // contact_force (contact_law.hpp), operation for operation.
        const __m512d vrx = _mm512_sub_pd(vxi, vxj), vrz = _mm512_sub_pd(vzi, vzj), spin_j = _mm512_mul_pd(rj, wj);
        const __m512d normal = _mm512_sub_pd(_mm512_mul_pd(k, delta),
                                             _mm512_mul_pd(gamma, _mm512_add_pd(_mm512_mul_pd(vrx, nx), _mm512_mul_pd(vrz, nz))));
        const __m512d vt = _mm512_sub_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(negate(vrx), nz), _mm512_mul_pd(vrz, nx)), spin_i), spin_j);
        const __m512d capped = _mm512_min_pd(_mm512_mul_pd(gamma, absolute(vt)), _mm512_mul_pd(mu, absolute(normal)));  // viscous < coulomb ? viscous : coulomb
        // -copysign(capped, vt)
        const __m512i signed_ft = _mm512_or_si512(_mm512_andnot_si512(sign, _mm512_castpd_si512(capped)), _mm512_and_si512(sign, _mm512_castpd_si512(vt)));
        const __m512d tangential = _mm512_castsi512_pd(_mm512_xor_si512(signed_ft, sign));
        _mm512_store_pd(fx, _mm512_sub_pd(_mm512_mul_pd(normal, nx), _mm512_mul_pd(tangential, nz)));
        _mm512_store_pd(fz, _mm512_add_pd(_mm512_mul_pd(normal, nz), _mm512_mul_pd(tangential, nx)));
        _mm512_store_pd(ft, tangential);
        _mm512_store_pd(fn, normal);
        _mm512_store_pd(overlap, delta);
        for (unsigned bits = touch; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits), n = base + lane;
            add_contact(in, me, s, carried, n, list[n], fx[lane], fz[lane], ft[lane], fn[lane], overlap[lane]);
        }
    }
}

// WindColumn::at for eight heights: linear to 0 at the wall below the first cell centre,
// linear between centres, constant above the last.
inline __m512d wind_at(const ForcePass& p, __m512d z, __mmask8 m) {
    const __m512d zero = _mm512_setzero_pd();
    const __m512d s = _mm512_sub_pd(_mm512_div_pd(z, _mm512_set1_pd(p.wind_dz)), _mm512_set1_pd(0.5));
    const __mmask8 low = _mm512_mask_cmp_pd_mask(m, s, zero, _CMP_LE_OQ);
    const __mmask8 top = _mm512_mask_cmp_pd_mask(__mmask8(m & ~low), s, _mm512_set1_pd(static_cast<double>(p.wind_cells - 1)), _CMP_GE_OQ);
    const __mmask8 mid = __mmask8(m & ~low & ~top);
    // max(0, u_0 z / (dz/2)): MAXPD returns its second operand unless the first is greater, as std::max(0.0, v).
    const __m512d near_wall = _mm512_max_pd(_mm512_mul_pd(_mm512_set1_pd(p.wind[0]), _mm512_div_pd(z, _mm512_set1_pd(0.5 * p.wind_dz))), zero);
    const __m256i cell = _mm512_cvttpd_epi32(_mm512_maskz_mov_pd(mid, s));
    const __m512d w = _mm512_sub_pd(s, _mm512_cvtepi32_pd(cell));
    const __m512d u0 = _mm512_mask_i32gather_pd(zero, mid, cell, p.wind, 8);
    const __m512d u1 = _mm512_mask_i32gather_pd(zero, mid, _mm256_add_epi32(cell, _mm256_set1_epi32(1)), p.wind, 8);
    __m512d u = _mm512_add_pd(u0, _mm512_mul_pd(w, _mm512_sub_pd(u1, u0)));
    u = _mm512_mask_mov_pd(u, low, near_wall);
    return _mm512_mask_mov_pd(u, top, _mm512_set1_pd(p.wind[p.wind_cells - 1]));
}

// Masks of 8 grains spread to the 16 doubles of their DragConstants.
inline __mmask8 spread(unsigned four) { return __mmask8((four & 1u) * 3u | (four & 2u) * 6u | (four & 4u) * 12u | (four & 8u) * 24u); }

}  // namespace

[[gnu::flatten]] double forces_avx512(const ForcePass& p, const AwakeBlock* blocks, long count, double overlap) {
    const ContactInputs& in = p.contacts;
    const __m512d zero = _mm512_setzero_pd(), gravity = _mm512_set1_pd(p.gravity), wake_speed2 = _mm512_set1_pd(p.wake_speed2);
    const __m512d wake_force = _mm512_set1_pd(p.wake_force), half = _mm512_set1_pd(0.5);
    const __m512d planes_lo = _mm512_set1_pd(p.planes_lo), planes_hi = _mm512_set1_pd(p.planes_hi);
    const __m512i even = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), odd = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
    alignas(64) double xs[8], zs[8], vxs[8], vzs[8], spins[8], radii[8], fx0[8], fz0[8], wake[8];
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        const __mmask8 m = static_cast<__mmask8>(blocks[b].awake);
        const __m512d x = _mm512_maskz_loadu_pd(m, in.x + first), z = _mm512_maskz_loadu_pd(m, in.z + first);
        const __m512d vx = _mm512_maskz_loadu_pd(m, in.vx + first), vz = _mm512_maskz_loadu_pd(m, in.vz + first);
        const __m512d w = _mm512_maskz_loadu_pd(m, in.spin + first), r = _mm512_maskz_loadu_pd(m, in.radius + first);
        const __m512d mass = _mm512_maskz_loadu_pd(m, p.mass + first);
        const double* constants = reinterpret_cast<const double*>(p.drag + first);
        const __m512d c_lo = _mm512_maskz_loadu_pd(spread(m & 15u), constants), c_hi = _mm512_maskz_loadu_pd(spread(m >> 4), constants + 8);
        const __m512d area = _mm512_permutex2var_pd(c_lo, even, c_hi), root = _mm512_permutex2var_pd(c_lo, odd, c_hi);
        // Drag (drag_from_constants); without wind the fluid is at rest.
        const __m512d rx = _mm512_sub_pd(p.wind ? wind_at(p, z, m) : zero, vx), rz = negate(vz);
        const __m512d a = _mm512_add_pd(_mm512_sqrt_pd(_mm512_mul_pd(half, _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(rz, rz))))), root);
        const __m512d cd = _mm512_mul_pd(_mm512_mul_pd(area, a), a);
        const __m512d drag_x = _mm512_mul_pd(cd, rx);
        _mm512_store_pd(fx0, _mm512_add_pd(zero, drag_x));
        _mm512_store_pd(fz0, _mm512_add_pd(_mm512_mul_pd(negate(mass), gravity), _mm512_mul_pd(cd, rz)));
        _mm512_mask_storeu_pd(p.drag_sum + first, m, _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.drag_sum + first), drag_x));
        const __mmask8 fast = _mm512_mask_cmp_pd_mask(m, _mm512_add_pd(_mm512_mul_pd(vx, vx), _mm512_mul_pd(vz, vz)), wake_speed2, _CMP_GT_OQ);
        __mmask8 near = 0;
        if (in.planes) near = _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m, z, planes_lo, _CMP_GT_OQ), z, planes_hi, _CMP_LT_OQ);
        _mm512_store_pd(xs, x);
        _mm512_store_pd(zs, z);
        _mm512_store_pd(vxs, vx);
        _mm512_store_pd(vzs, vz);
        _mm512_store_pd(spins, _mm512_mul_pd(r, w));
        _mm512_store_pd(radii, r);
        _mm512_store_pd(wake, _mm512_mul_pd(wake_force, mass));
        for (unsigned bits = m; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits), i = first + lane;
            const auto si = static_cast<std::size_t>(i);
            const Grain me{zs[lane], radii[lane], wake[lane], (fast >> lane & 1) != 0, (near >> lane & 1) != 0};
            ContactSums s;
            s.fx = fx0[lane];
            s.fz = fz0[lane];
            s.overlap = overlap;
            double carried[kMaxStressPlanes];
            for (std::size_t q = 0; q < in.planes; ++q) carried[q] = 0.0;
            const std::size_t entries = si * static_cast<std::size_t>(p.list_capacity);
            grain_contacts(in, p.neighbours + entries, p.list_gamma + entries, p.list_count[si], me, xs[lane], vxs[lane], vzs[lane], spins[lane], s, carried);
            overlap = s.overlap;
            if (me.near_planes)
                for (std::size_t q = 0; q < in.planes; ++q) p.plane_contact[si * in.planes + q] += carried[q] * p.dt;
            p.fx[si] = s.fx;
            p.fz[si] = s.fz;
            p.torque[si] = s.torque;
            p.fixed_sum[si] += s.fixed_x * p.dt;
            p.resting_sum[si] += s.resting_x * p.dt;
            p.contacts_out[si] = static_cast<std::uint8_t>(s.contacts > 255 ? 255 : s.contacts);
            p.wake_mask[si] = s.wakes;
        }
    }
    return overlap;
}

[[gnu::flatten]] IntegrateResult integrate_avx512(const IntegratePass& p, const AwakeBlock* blocks, long count, int* pending) {
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), dt = _mm512_set1_pd(p.dt);
    const __m512d L = _mm512_set1_pd(p.length), half = _mm512_set1_pd(0.5 * p.length), minus_half = _mm512_set1_pd(-0.5 * p.length);
    const __m512d infinity = _mm512_set1_pd(__builtin_inf()), force_limit = _mm512_set1_pd(1e12), speed_limit = _mm512_set1_pd(p.speed_limit);
    const __m512d band_lo = _mm512_set1_pd(p.band_lo), band_hi = _mm512_set1_pd(p.band_hi);
    const __m512d plane_lo = _mm512_set1_pd(p.plane_lo), plane_hi = _mm512_set1_pd(p.plane_hi);
    const __m512d sleep_speed2 = _mm512_set1_pd(p.sleep_speed2), deep_below = _mm512_set1_pd(p.deep_below);
    const __m256 calm_step = _mm256_set1_ps(static_cast<float>(p.dt)), sleep_time = _mm256_set1_ps(p.sleep_time);
    IntegrateResult out;
    __m512d moved = zero;
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        const __mmask8 m = static_cast<__mmask8>(blocks[b].awake);
        const __m512d fx = _mm512_maskz_loadu_pd(m, p.fx + first), fz = _mm512_maskz_loadu_pd(m, p.fz + first);
        const __m512d torque = _mm512_maskz_loadu_pd(m, p.torque + first);
        __mmask8 bad = _mm512_mask_cmp_pd_mask(m, absolute(_mm512_add_pd(_mm512_add_pd(fx, fz), torque)), infinity, _CMP_NLT_UQ);
        bad |= _mm512_mask_cmp_pd_mask(m, _mm512_add_pd(absolute(fx), absolute(fz)), force_limit, _CMP_GT_OQ);
        const __m512d x0 = _mm512_maskz_loadu_pd(m, p.x + first), z0 = _mm512_maskz_loadu_pd(m, p.z + first);
        _mm512_mask_storeu_pd(p.old_x + first, m, x0);
        _mm512_mask_storeu_pd(p.old_z + first, m, z0);
        const __m512d mass = _mm512_mask_loadu_pd(one, m, p.mass + first), inertia = _mm512_mask_loadu_pd(one, m, p.inertia + first);
        const __m512d vx = _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.vx + first), _mm512_mul_pd(_mm512_div_pd(fx, mass), dt));
        const __m512d vz = _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.vz + first), _mm512_mul_pd(_mm512_div_pd(fz, mass), dt));
        const __m512d w = _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.spin + first), _mm512_mul_pd(_mm512_div_pd(torque, inertia), dt));
        _mm512_mask_storeu_pd(p.vx + first, m, vx);
        _mm512_mask_storeu_pd(p.vz + first, m, vz);
        _mm512_mask_storeu_pd(p.spin + first, m, w);
        __m512d x = _mm512_add_pd(x0, _mm512_mul_pd(vx, dt));
        bad |= _mm512_mask_cmp_pd_mask(m, _mm512_add_pd(absolute(vx), absolute(vz)), speed_limit, _CMP_NLT_UQ);
        const __mmask8 past_end = _mm512_mask_cmp_pd_mask(m, x, L, _CMP_GE_OQ);
        x = _mm512_mask_sub_pd(x, past_end, x, L);
        const __mmask8 before_start = _mm512_mask_cmp_pd_mask(m, x, zero, _CMP_LT_OQ);
        x = _mm512_mask_add_pd(x, before_start, x, L);
        if (past_end | before_start) {
            __m256i image = _mm256_maskz_loadu_epi32(m, p.image + first);
            image = _mm256_mask_add_epi32(image, past_end, image, _mm256_set1_epi32(1));
            image = _mm256_mask_sub_epi32(image, before_start, image, _mm256_set1_epi32(1));
            _mm256_mask_storeu_epi32(p.image + first, m, image);
        }
        const __m512d z = _mm512_add_pd(z0, _mm512_mul_pd(vz, dt));
        _mm512_mask_storeu_pd(p.x + first, m, x);
        _mm512_mask_storeu_pd(p.z + first, m, z);
        const __m512d dx = wrap(_mm512_sub_pd(x, _mm512_maskz_loadu_pd(m, p.ref_x + first)), L, half, minus_half);
        const __m512d dz = _mm512_sub_pd(z, _mm512_maskz_loadu_pd(m, p.ref_z + first));
        moved = _mm512_mask_max_pd(moved, m, _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dz, dz)), moved);
        // The flags (forces.cpp's integrate): the crossing and depth tests that need Z(x) are left pending.
        const __mmask8 rising = _mm512_cmp_pd_mask(z0, z, _CMP_LT_OQ);
        const __m512d low = _mm512_mask_blend_pd(rising, z, z0), high = _mm512_mask_blend_pd(rising, z0, z);
        const __mmask8 band = _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m, high, band_lo, _CMP_GT_OQ), low, band_hi, _CMP_LT_OQ);
        __mmask8 near_planes = 0, asleep = 0, deep = 0;
        if (p.planes) near_planes = _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m, high, plane_lo, _CMP_GT_OQ), low, plane_hi, _CMP_LT_OQ);
        if (p.sleep) {
            const __m512d rw = _mm512_mul_pd(_mm512_maskz_loadu_pd(m, p.radius + first), w);
            const __m512d speed2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(vx, vx), _mm512_mul_pd(vz, vz)), _mm512_mul_pd(rw, rw));
            const __m256i contacts = _mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(m, p.contacts + first));
            const __mmask8 calm = _mm512_mask_cmp_pd_mask(_mm256_mask_cmpgt_epi32_mask(m, contacts, _mm256_setzero_si256()), speed2, sleep_speed2, _CMP_LT_OQ);
            const __m256 calm_time = _mm256_maskz_add_ps(calm, _mm256_maskz_loadu_ps(m, p.calm_time + first), calm_step);
            _mm256_mask_storeu_ps(p.calm_time + first, m, calm_time);
            const __mmask8 ready = _mm256_mask_cmp_ps_mask(calm, calm_time, sleep_time, _CMP_GE_OQ);
            if (p.sleep_depth <= 0) asleep = ready;
            else deep = _mm512_mask_cmp_pd_mask(ready, z, deep_below, _CMP_LT_OQ);
        }
        for (unsigned bits = m; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits), i = first + lane;
            const unsigned f = (band >> lane & 1u) * kPendingCrossing | (near_planes >> lane & 1u) * 2u | (asleep >> lane & 1u) * 4u | (deep >> lane & 1u) * kPendingDepth;
            p.flags[i] = static_cast<std::uint8_t>(f);
            if (f & (kPendingCrossing | kPendingDepth)) pending[out.pending++] = i;
        }
        if (bad) out.bad = first + 31 - __builtin_clz(bad);
    }
    alignas(64) double lanes[8];
    _mm512_store_pd(lanes, moved);
    for (const double d2 : lanes) out.moved = d2 > out.moved ? d2 : out.moved;
    return out;
}

}  // namespace ripples::dem::kernel
