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

inline __m512d negate(__m512d v) {
    return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(v), _mm512_set1_epi64(INT64_MIN)));
}
inline __m512d absolute(__m512d v) {
    return _mm512_castsi512_pd(_mm512_andnot_si512(_mm512_set1_epi64(INT64_MIN), _mm512_castpd_si512(v)));
}

// dx into (-L/2, L/2] as the scalar `if (dx > half) dx -= L; else if (dx < -half) dx += L;`.
inline __m512d wrap(__m512d dx, __m512d L, __m512d half, __m512d minus_half) {
    const __mmask8 down = _mm512_cmp_pd_mask(dx, half, _CMP_GT_OQ);
    const __mmask8 up = _mm512_mask_cmp_pd_mask(__mmask8(~down), dx, minus_half, _CMP_LT_OQ);
    return _mm512_mask_add_pd(_mm512_mask_sub_pd(dx, down, dx, L), up, dx, L);
}

// The contacts of the awake grains of one block, as contacts_portable (contact_kernel.hpp) for
// each: their lists laid end to end (Simulation::lay_out_lists, remade when a list or the awake
// set changes), so that eight entries of any grains fill the vector lanes (a list holds about
// five entries, two or three of them touching). The grain's own values come from the block's
// vectors by lane (a permute, not a gather); the touching entries are packed in order, their
// forces computed eight at a time, then summed grain by grain in list order.
constexpr int kMaxEntries = 8 * Simulation::kListCapacity + 8;  // eight lists and a vector of slack

struct BlockContacts {  // the touching entries, packed in entry order, and their forces
    alignas(64) int t_partner[kMaxEntries], t_owner[kMaxEntries], t_position[kMaxEntries];
    alignas(64) double t_dx[kMaxEntries], t_dz[kMaxEntries], t_d2[kMaxEntries], t_rs[kMaxEntries],
        t_rj[kMaxEntries], t_gamma[kMaxEntries];
    alignas(64) double fx[kMaxEntries], fz[kMaxEntries], ft[kMaxEntries], fn[kMaxEntries],
        overlap[kMaxEntries];
    alignas(64) double torque_arm[kMaxEntries];  // r_i F_t
    int touching = 0;
    double largest_overlap = 0;
};

struct BlockGrains {                // the block's awake grains, lane by lane
    __m512d x, z, vx, vz, spin, r;  // spin = r w
};

inline __m256i load8(const int* v) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v)); }
inline void store8(int* to, __m256i v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), v); }
// The touching lanes of v moved to the front (in order) and stored at `to` (register compress:
// the memory form is slow on some CPUs); the lanes after them are don't-care slack.
inline void pack(double* to, __mmask8 keep, __m512d v) {
    _mm512_storeu_pd(to, _mm512_maskz_compress_pd(keep, v));
}
inline void pack(int* to, __mmask8 keep, __m256i v) { store8(to, _mm256_maskz_compress_epi32(keep, v)); }
inline __m256i load8_bytes(const std::uint8_t* v) {
    return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(v)));
}

[[gnu::always_inline]] inline void find_touching(const ForcePass& p, const AwakeBlock& block,
                                                 const BlockGrains& g, BlockContacts& c) {
    const ContactInputs& in = p.contacts;
    const int* partner = p.entry_partner + block.entry_begin;
    const std::uint8_t* owner = p.entry_owner + block.entry_begin;
    const std::uint8_t* position = p.entry_position + block.entry_begin;
    const double* gamma = p.entry_gamma + block.entry_begin;
    const int entries = block.entry_count;
    const __m512d L = _mm512_set1_pd(in.length), half = _mm512_set1_pd(in.half_length),
                  minus_half = _mm512_set1_pd(-in.half_length);
    const __m512d zero = _mm512_setzero_pd();
    c.touching = 0;
    for (int base = 0; base < entries; base += 8) {
        const int left = entries - base;
        const __mmask8 valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
        const __m256i j = load8(partner + base), own = load8_bytes(owner + base);
        const __m512i lane = _mm512_cvtepi32_epi64(own);
        const __m512d xj = _mm512_mask_i32gather_pd(zero, valid, j, in.x, 8);
        const __m512d zj = _mm512_mask_i32gather_pd(zero, valid, j, in.z, 8);
        const __m512d rj = _mm512_mask_i32gather_pd(zero, valid, j, in.radius, 8);
        const __m512d dx = wrap(_mm512_sub_pd(_mm512_permutexvar_pd(lane, g.x), xj), L, half, minus_half);
        const __m512d dz = _mm512_sub_pd(_mm512_permutexvar_pd(lane, g.z), zj),
                      rs = _mm512_add_pd(_mm512_permutexvar_pd(lane, g.r), rj);
        const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dz, dz));
        // Touching: !(d2 >= rs^2) && d2 != 0, as the scalar loop's test (unordered compares).
        __mmask8 touch = _mm512_mask_cmp_pd_mask(valid, d2, _mm512_mul_pd(rs, rs), _CMP_NGE_UQ);
        touch = _mm512_mask_cmp_pd_mask(touch, d2, zero, _CMP_NEQ_UQ);
        if (!touch) continue;
        const int t = c.touching;
        pack(c.t_partner + t, touch, j);
        pack(c.t_owner + t, touch, own);
        pack(c.t_position + t, touch, load8_bytes(position + base));
        pack(c.t_dx + t, touch, dx);
        pack(c.t_dz + t, touch, dz);
        pack(c.t_d2 + t, touch, d2);
        pack(c.t_rs + t, touch, rs);
        pack(c.t_rj + t, touch, rj);
        pack(c.t_gamma + t, touch, _mm512_loadu_pd(gamma + base));
        c.touching += __builtin_popcount(touch);
    }
}

// contact_force (contact_law.hpp) for the packed touching entries, operation for operation.
[[gnu::always_inline]] inline void touching_forces(const ContactInputs& in, const BlockGrains& g,
                                                   BlockContacts& c) {
    const __m512d k = _mm512_set1_pd(in.stiffness), mu = _mm512_set1_pd(in.friction),
                  zero = _mm512_setzero_pd();
    const __m512i sign = _mm512_set1_epi64(INT64_MIN);
    __m512d largest = zero;
    for (int t = 0; t < c.touching; t += 8) {
        const int left = c.touching - t;
        const __mmask8 valid = left >= 8 ? __mmask8(0xff) : __mmask8((1u << left) - 1u);
        const __m256i j = load8(c.t_partner + t);
        const __m512i lane = _mm512_cvtepi32_epi64(load8(c.t_owner + t));
        const __m512d vxj = _mm512_mask_i32gather_pd(zero, valid, j, in.vx, 8);
        const __m512d vzj = _mm512_mask_i32gather_pd(zero, valid, j, in.vz, 8);
        const __m512d wj = _mm512_mask_i32gather_pd(zero, valid, j, in.spin, 8);
        // Lanes past the last touching entry hold stale values: zeros instead, and d2 = 1.
        const __m512d dx = _mm512_maskz_loadu_pd(valid, c.t_dx + t),
                      dz = _mm512_maskz_loadu_pd(valid, c.t_dz + t);
        const __m512d rs = _mm512_maskz_loadu_pd(valid, c.t_rs + t),
                      gamma = _mm512_maskz_loadu_pd(valid, c.t_gamma + t);
        const __m512d d2 = _mm512_mask_loadu_pd(_mm512_set1_pd(1.0), valid, c.t_d2 + t);
        const __m512d dist = _mm512_sqrt_pd(d2), nx = _mm512_div_pd(dx, dist), nz = _mm512_div_pd(dz, dist);
        const __m512d delta = _mm512_sub_pd(rs, dist);
        const __m512d vrx = _mm512_sub_pd(_mm512_permutexvar_pd(lane, g.vx), vxj),
                      vrz = _mm512_sub_pd(_mm512_permutexvar_pd(lane, g.vz), vzj);
        const __m512d spin_i = _mm512_permutexvar_pd(lane, g.spin),
                      spin_j = _mm512_mul_pd(_mm512_maskz_loadu_pd(valid, c.t_rj + t), wj);
        // max(raw, 0) gives +0 for raw = -0 or NaN, as raw > 0 ? raw : 0 does.
        const __m512d normal = _mm512_max_pd(
            _mm512_sub_pd(
                _mm512_mul_pd(k, delta),
                _mm512_mul_pd(gamma, _mm512_add_pd(_mm512_mul_pd(vrx, nx), _mm512_mul_pd(vrz, nz)))),
            zero);
        const __m512d vt = _mm512_sub_pd(
            _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(negate(vrx), nz), _mm512_mul_pd(vrz, nx)), spin_i),
            spin_j);
        const __m512d capped =
            _mm512_min_pd(_mm512_mul_pd(gamma, absolute(vt)),
                          _mm512_mul_pd(mu, normal));  // viscous < coulomb ? viscous : coulomb
        // -copysign(capped, vt)
        const __m512i signed_ft = _mm512_or_si512(_mm512_andnot_si512(sign, _mm512_castpd_si512(capped)),
                                                  _mm512_and_si512(sign, _mm512_castpd_si512(vt)));
        const __m512d tangential = _mm512_castsi512_pd(_mm512_xor_si512(signed_ft, sign));
        _mm512_store_pd(c.fx + t, _mm512_sub_pd(_mm512_mul_pd(normal, nx), _mm512_mul_pd(tangential, nz)));
        _mm512_store_pd(c.fz + t, _mm512_add_pd(_mm512_mul_pd(normal, nz), _mm512_mul_pd(tangential, nx)));
        _mm512_store_pd(c.ft + t, tangential);
        _mm512_store_pd(c.fn + t, normal);
        _mm512_store_pd(c.overlap + t, delta);
        _mm512_store_pd(c.torque_arm + t, _mm512_mul_pd(_mm512_permutexvar_pd(lane, g.r), tangential));
        largest = _mm512_mask_max_pd(largest, valid, delta, largest);
    }
    alignas(64) double lanes[8];
    _mm512_store_pd(lanes, largest);
    c.largest_overlap = 0;
    for (const double d : lanes) c.largest_overlap = d > c.largest_overlap ? d : c.largest_overlap;
}

// WindColumn::at for eight heights: linear to 0 at the wall below the first cell centre,
// linear between centres, constant above the last.
inline __m512d wind_at(const ForcePass& p, __m512d z, __mmask8 m) {
    const __m512d zero = _mm512_setzero_pd();
    const __m512d s = _mm512_sub_pd(_mm512_div_pd(z, _mm512_set1_pd(p.wind_dz)), _mm512_set1_pd(0.5));
    const __mmask8 low = _mm512_mask_cmp_pd_mask(m, s, zero, _CMP_LE_OQ);
    const __mmask8 top = _mm512_mask_cmp_pd_mask(
        __mmask8(m & ~low), s, _mm512_set1_pd(static_cast<double>(p.wind_cells - 1)), _CMP_GE_OQ);
    const __mmask8 mid = __mmask8(m & ~low & ~top);
    // max(0, u_0 z / (dz/2)): MAXPD returns its second operand unless the first is greater, as std::max(0.0,
    // v).
    const __m512d near_wall = _mm512_max_pd(
        _mm512_mul_pd(_mm512_set1_pd(p.wind[0]), _mm512_div_pd(z, _mm512_set1_pd(0.5 * p.wind_dz))), zero);
    const __m256i cell = _mm512_cvttpd_epi32(_mm512_maskz_mov_pd(mid, s));
    const __m512d w = _mm512_sub_pd(s, _mm512_cvtepi32_pd(cell));
    const __m512d u0 = _mm512_mask_i32gather_pd(zero, mid, cell, p.wind, 8);
    const __m512d u1 =
        _mm512_mask_i32gather_pd(zero, mid, _mm256_add_epi32(cell, _mm256_set1_epi32(1)), p.wind, 8);
    __m512d u = _mm512_add_pd(u0, _mm512_mul_pd(w, _mm512_sub_pd(u1, u0)));
    u = _mm512_mask_mov_pd(u, low, near_wall);
    return _mm512_mask_mov_pd(u, top, _mm512_set1_pd(p.wind[p.wind_cells - 1]));
}

// Masks of 8 grains spread to the 16 doubles of their DragConstants.
inline __mmask8 spread(unsigned four) {
    return __mmask8((four & 1u) * 3u | (four & 2u) * 6u | (four & 4u) * 12u | (four & 8u) * 24u);
}

struct LaneSums {  // each lane's sums, stored together at the end of the block
    alignas(64) double fx[8], fz[8], torque[8], fixed[8], resting[8];
    alignas(64) int contacts[8];
    alignas(64) std::uint32_t wakes[8];
};

struct BlockStart {  // per lane: gravity and drag, and what the contact sums need of the grain
    alignas(64) double fx[8], fz[8], z[8], radius[8], wake[8];
    __mmask8 fast = 0, near = 0;  // faster than the wake speed; near a stress plane
};

// Gravity and drag (drag_from_constants) of the block's awake grains m; without wind the fluid is at rest.
[[gnu::always_inline]] inline void block_start(const ForcePass& p, int first, __mmask8 m,
                                               const BlockGrains& g, __m512d mass, BlockStart& s) {
    const __m512d zero = _mm512_setzero_pd(), half = _mm512_set1_pd(0.5);
    const __m512i even = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14),
                  odd = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
    const double* constants = reinterpret_cast<const double*>(p.drag + first);
    const __m512d c_lo = _mm512_maskz_loadu_pd(spread(m & 15u), constants),
                  c_hi = _mm512_maskz_loadu_pd(spread(m >> 4), constants + 8);
    const __m512d area = _mm512_permutex2var_pd(c_lo, even, c_hi),
                  root = _mm512_permutex2var_pd(c_lo, odd, c_hi);
    const __m512d rx = _mm512_sub_pd(
        p.wind ? wind_at(p, _mm512_sub_pd(g.z, _mm512_maskz_loadu_pd(m, p.wind_shift + first)), m) : zero,
        g.vx);
    const __m512d rz = negate(g.vz);
    const __m512d a =
        _mm512_add_pd(_mm512_sqrt_pd(_mm512_mul_pd(
                          half, _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(rz, rz))))),
                      root);
    const __m512d cd = _mm512_mul_pd(_mm512_mul_pd(area, a), a);
    const __m512d drag_x = _mm512_mul_pd(cd, rx);
    _mm512_store_pd(s.fx, _mm512_add_pd(zero, drag_x));
    _mm512_store_pd(
        s.fz, _mm512_add_pd(_mm512_mul_pd(negate(mass), _mm512_set1_pd(p.gravity)), _mm512_mul_pd(cd, rz)));
    _mm512_mask_storeu_pd(p.drag_sum + first, m,
                          _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.drag_sum + first), drag_x));
    s.fast = _mm512_mask_cmp_pd_mask(m, _mm512_add_pd(_mm512_mul_pd(g.vx, g.vx), _mm512_mul_pd(g.vz, g.vz)),
                                     _mm512_set1_pd(p.wake_speed2), _CMP_GT_OQ);
    s.near = 0;
    if (p.contacts.planes)
        s.near =
            _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m, g.z, _mm512_set1_pd(p.planes_lo), _CMP_GT_OQ),
                                    g.z, _mm512_set1_pd(p.planes_hi), _CMP_LT_OQ);
    _mm512_store_pd(s.z, g.z);
    _mm512_store_pd(s.radius, g.r);
    _mm512_store_pd(s.wake, _mm512_mul_pd(_mm512_set1_pd(p.wake_force), mass));
}

// A lane near a stress plane: add_contact over its touching entries, with the planes.
[[gnu::always_inline]] inline int lane_with_planes(const ForcePass& p, const BlockContacts& c,
                                                   const BlockStart& s, int lane, int i, int t,
                                                   LaneSums& sums) {
    const ContactInputs& in = p.contacts;
    const auto si = static_cast<std::size_t>(i);
    const Grain me{s.z[lane], s.radius[lane], s.wake[lane], (s.fast >> lane & 1) != 0, true};
    ContactSums cs;
    cs.fx = s.fx[lane];
    cs.fz = s.fz[lane];
    double carried[kMaxStressPlanes];
    for (std::size_t q = 0; q < in.planes; ++q) carried[q] = 0.0;
    for (; t < c.touching && c.t_owner[t] == lane; ++t)
        add_contact(in, me, cs, carried, c.t_position[t], c.t_partner[t], c.fx[t], c.fz[t], c.ft[t], c.fn[t],
                    c.overlap[t]);
    for (std::size_t q = 0; q < in.planes; ++q) p.plane_contact[si * in.planes + q] += carried[q] * p.dt;
    sums.fx[lane] = cs.fx;
    sums.fz[lane] = cs.fz;
    sums.torque[lane] = cs.torque;
    sums.fixed[lane] = cs.fixed_x;
    sums.resting[lane] = cs.resting_x;
    sums.wakes[lane] = cs.wakes;
    return t;
}

// Any other lane: add_contact's sums in its order; the overlap is in c.largest_overlap.
[[gnu::always_inline]] inline int lane_sums(const ContactInputs& in, const BlockContacts& c,
                                            const BlockStart& s, int lane, int t, LaneSums& sums) {
    double fx = s.fx[lane], fz = s.fz[lane], torque = 0, fixed = 0, resting = 0;
    std::uint32_t wakes = 0;
    const bool fast_i = (s.fast >> lane & 1) != 0;
    const double wake_i = s.wake[lane];
    for (; t < c.touching && c.t_owner[t] == lane; ++t) {
        fx += c.fx[t];
        fz += c.fz[t];
        torque -= c.torque_arm[t];
        const Motion mj = in.motion[c.t_partner[t]];
        if (mj == Motion::fixed)
            fixed += c.fx[t];
        else if (mj == Motion::asleep) {
            resting += c.fx[t];
            if (fast_i || c.fn[t] > wake_i) wakes |= 1u << c.t_position[t];
        }
    }
    sums.fx[lane] = fx;
    sums.fz[lane] = fz;
    sums.torque[lane] = torque;
    sums.fixed[lane] = fixed;
    sums.resting[lane] = resting;
    sums.wakes[lane] = wakes;
    return t;
}

[[gnu::always_inline]] inline void store_sums(const ForcePass& p, int first, __mmask8 m,
                                              const LaneSums& sums) {
    const __m512d dt = _mm512_set1_pd(p.dt);
    _mm512_mask_storeu_pd(p.fx + first, m, _mm512_load_pd(sums.fx));
    _mm512_mask_storeu_pd(p.fz + first, m, _mm512_load_pd(sums.fz));
    _mm512_mask_storeu_pd(p.torque + first, m, _mm512_load_pd(sums.torque));
    _mm512_mask_storeu_pd(p.fixed_sum + first, m,
                          _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.fixed_sum + first),
                                        _mm512_mul_pd(_mm512_load_pd(sums.fixed), dt)));
    _mm512_mask_storeu_pd(p.resting_sum + first, m,
                          _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.resting_sum + first),
                                        _mm512_mul_pd(_mm512_load_pd(sums.resting), dt)));
    _mm256_mask_cvtepi32_storeu_epi8(p.contacts_out + first, m,
                                     _mm256_min_epi32(load8(sums.contacts), _mm256_set1_epi32(255)));
    _mm256_mask_storeu_epi32(p.wake_mask + first, m,
                             _mm256_load_si256(reinterpret_cast<const __m256i*>(sums.wakes)));
}

}  // namespace

[[gnu::flatten]] double forces_avx512(const ForcePass& p, const AwakeBlock* blocks, long count,
                                      double overlap) {
    const ContactInputs& in = p.contacts;
    BlockContacts c;
    BlockStart start;
    LaneSums sums{};
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        const __mmask8 m = static_cast<__mmask8>(blocks[b].awake);
        const __m512d x = _mm512_maskz_loadu_pd(m, in.x + first), z = _mm512_maskz_loadu_pd(m, in.z + first);
        const __m512d vx = _mm512_maskz_loadu_pd(m, in.vx + first),
                      vz = _mm512_maskz_loadu_pd(m, in.vz + first);
        const __m512d w = _mm512_maskz_loadu_pd(m, in.spin + first),
                      r = _mm512_maskz_loadu_pd(m, in.radius + first);
        const BlockGrains grains{x, z, vx, vz, _mm512_mul_pd(r, w), r};
        block_start(p, first, m, grains, _mm512_maskz_loadu_pd(m, p.mass + first), start);
        find_touching(p, blocks[b], grains, c);
        touching_forces(in, grains, c);
        int t = 0;  // the packed touching entries, grain by grain (lane order), each grain's in list order
        for (unsigned bits = m; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits), t0 = t;
            t = (start.near >> lane & 1) ? lane_with_planes(p, c, start, lane, first + lane, t, sums)
                                         : lane_sums(in, c, start, lane, t, sums);
            sums.contacts[lane] = t - t0;
        }
        if (c.largest_overlap > overlap) overlap = c.largest_overlap;
        store_sums(p, first, m, sums);
    }
    return overlap;
}

namespace {

struct BlockMotion {  // one block's step: before and after, and the lanes that went wrong
    __m512d x0, z0, x, z, vx, vz, w;
    __mmask8 bad;
};

// Symplectic Euler for the awake lanes m, as Simulation::integrate_grain: velocities, spin,
// positions wrapped into [0, L) with their periodic images, old positions kept.
[[gnu::always_inline]] inline BlockMotion advance(const IntegratePass& p, int first, __mmask8 m) {
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), dt = _mm512_set1_pd(p.dt),
                  L = _mm512_set1_pd(p.length);
    BlockMotion s;
    const __m512d fx = _mm512_maskz_loadu_pd(m, p.fx + first), fz = _mm512_maskz_loadu_pd(m, p.fz + first);
    const __m512d torque = _mm512_maskz_loadu_pd(m, p.torque + first);
    s.bad = _mm512_mask_cmp_pd_mask(m, absolute(_mm512_add_pd(_mm512_add_pd(fx, fz), torque)),
                                    _mm512_set1_pd(__builtin_inf()), _CMP_NLT_UQ);
    s.bad |= _mm512_mask_cmp_pd_mask(m, _mm512_add_pd(absolute(fx), absolute(fz)), _mm512_set1_pd(1e12),
                                     _CMP_GT_OQ);
    s.x0 = _mm512_maskz_loadu_pd(m, p.x + first);
    s.z0 = _mm512_maskz_loadu_pd(m, p.z + first);
    _mm512_mask_storeu_pd(p.old_x + first, m, s.x0);
    _mm512_mask_storeu_pd(p.old_z + first, m, s.z0);
    const __m512d mass = _mm512_mask_loadu_pd(one, m, p.mass + first),
                  inertia = _mm512_mask_loadu_pd(one, m, p.inertia + first);
    s.vx = _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.vx + first), _mm512_mul_pd(_mm512_div_pd(fx, mass), dt));
    s.vz = _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.vz + first), _mm512_mul_pd(_mm512_div_pd(fz, mass), dt));
    s.w = _mm512_add_pd(_mm512_maskz_loadu_pd(m, p.spin + first),
                        _mm512_mul_pd(_mm512_div_pd(torque, inertia), dt));
    _mm512_mask_storeu_pd(p.vx + first, m, s.vx);
    _mm512_mask_storeu_pd(p.vz + first, m, s.vz);
    _mm512_mask_storeu_pd(p.spin + first, m, s.w);
    __m512d x = _mm512_add_pd(s.x0, _mm512_mul_pd(s.vx, dt));
    s.bad |= _mm512_mask_cmp_pd_mask(m, _mm512_add_pd(absolute(s.vx), absolute(s.vz)),
                                     _mm512_set1_pd(p.speed_limit), _CMP_NLT_UQ);
    const __mmask8 past_end = _mm512_mask_cmp_pd_mask(m, x, L, _CMP_GE_OQ);
    x = _mm512_mask_sub_pd(x, past_end, x, L);
    const __mmask8 before_start = _mm512_mask_cmp_pd_mask(m, x, zero, _CMP_LT_OQ);
    s.x = _mm512_mask_add_pd(x, before_start, x, L);
    if (past_end | before_start) {
        __m256i image = _mm256_maskz_loadu_epi32(m, p.image + first);
        image = _mm256_mask_add_epi32(image, past_end, image, _mm256_set1_epi32(1));
        image = _mm256_mask_sub_epi32(image, before_start, image, _mm256_set1_epi32(1));
        _mm256_mask_storeu_epi32(p.image + first, m, image);
    }
    s.z = _mm512_add_pd(s.z0, _mm512_mul_pd(s.vz, dt));
    _mm512_mask_storeu_pd(p.x + first, m, s.x);
    _mm512_mask_storeu_pd(p.z + first, m, s.z);
    return s;
}

// The flags (Simulation::step_flags); the crossing and depth tests that need Z(x) are left
// pending. Returns the lanes left to the portable code.
[[gnu::always_inline]] inline __mmask8 block_flags(const IntegratePass& p, int first, __mmask8 m,
                                                   const BlockMotion& s) {
    const __mmask8 rising = _mm512_cmp_pd_mask(s.z0, s.z, _CMP_LT_OQ);
    const __m512d low = _mm512_mask_blend_pd(rising, s.z, s.z0),
                  high = _mm512_mask_blend_pd(rising, s.z0, s.z);
    const __mmask8 band =
        _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m, high, _mm512_set1_pd(p.band_lo), _CMP_GT_OQ), low,
                                _mm512_set1_pd(p.band_hi), _CMP_LT_OQ);
    __mmask8 near_planes = 0, asleep = 0, deep = 0;
    if (p.planes)
        near_planes =
            _mm512_mask_cmp_pd_mask(_mm512_mask_cmp_pd_mask(m, high, _mm512_set1_pd(p.plane_lo), _CMP_GT_OQ),
                                    low, _mm512_set1_pd(p.plane_hi), _CMP_LT_OQ);
    if (p.sleep) {
        const __m512d rw = _mm512_mul_pd(_mm512_maskz_loadu_pd(m, p.radius + first), s.w);
        const __m512d speed2 = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(s.vx, s.vx), _mm512_mul_pd(s.vz, s.vz)), _mm512_mul_pd(rw, rw));
        const __m256i contacts = _mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(m, p.contacts + first));
        const __mmask8 calm =
            _mm512_mask_cmp_pd_mask(_mm256_mask_cmpgt_epi32_mask(m, contacts, _mm256_setzero_si256()), speed2,
                                    _mm512_set1_pd(p.sleep_speed2), _CMP_LT_OQ);
        const __m256 calm_time = _mm256_maskz_add_ps(calm, _mm256_maskz_loadu_ps(m, p.calm_time + first),
                                                     _mm256_set1_ps(static_cast<float>(p.dt)));
        _mm256_mask_storeu_ps(p.calm_time + first, m, calm_time);
        const __mmask8 ready =
            _mm256_mask_cmp_ps_mask(calm, calm_time, _mm256_set1_ps(p.sleep_time), _CMP_GE_OQ);
        if (p.sleep_depth <= 0)
            asleep = ready;
        else
            deep = _mm512_mask_cmp_pd_mask(ready, s.z, _mm512_set1_pd(p.deep_below), _CMP_LT_OQ);
    }
    const __m256i none = _mm256_setzero_si256();
    __m256i f = _mm256_mask_mov_epi32(none, band, _mm256_set1_epi32(bit(StepFlag::pending_crossing)));
    f = _mm256_mask_or_epi32(f, near_planes, f, _mm256_set1_epi32(bit(StepFlag::near_stress_plane)));
    f = _mm256_mask_or_epi32(f, asleep, f, _mm256_set1_epi32(bit(StepFlag::falls_asleep)));
    f = _mm256_mask_or_epi32(f, deep, f, _mm256_set1_epi32(bit(StepFlag::pending_depth)));
    _mm256_mask_cvtepi32_storeu_epi8(p.flags + first, m, f);
    return __mmask8(band | deep);
}

}  // namespace

[[gnu::flatten]] IntegrateResult integrate_avx512(const IntegratePass& p, const AwakeBlock* blocks,
                                                  long count, int* pending) {
    const __m512d L = _mm512_set1_pd(p.length), half = _mm512_set1_pd(0.5 * p.length),
                  minus_half = _mm512_set1_pd(-0.5 * p.length);
    IntegrateResult out;
    __m512d moved = _mm512_setzero_pd();
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        const __mmask8 m = static_cast<__mmask8>(blocks[b].awake);
        const BlockMotion s = advance(p, first, m);
        const __m512d dx =
            wrap(_mm512_sub_pd(s.x, _mm512_maskz_loadu_pd(m, p.ref_x + first)), L, half, minus_half);
        const __m512d dz = _mm512_sub_pd(s.z, _mm512_maskz_loadu_pd(m, p.ref_z + first));
        moved =
            _mm512_mask_max_pd(moved, m, _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dz, dz)), moved);
        const __mmask8 left = block_flags(p, first, m, s);
        if (left) {
            const int n = __builtin_popcount(left);  // (a masked store: the array has room for exactly these)
            const __m256i ids =
                _mm256_add_epi32(_mm256_set1_epi32(first), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
            _mm256_mask_storeu_epi32(pending + out.pending, __mmask8((1u << n) - 1u),
                                     _mm256_maskz_compress_epi32(left, ids));
            out.pending += n;
        }
        if (s.bad) out.bad = first + 31 - __builtin_clz(s.bad);
    }
    alignas(64) double lanes[8];
    _mm512_store_pd(lanes, moved);
    for (const double d2 : lanes) out.moved = d2 > out.moved ? d2 : out.moved;
    return out;
}

}  // namespace ripples::dem::kernel
