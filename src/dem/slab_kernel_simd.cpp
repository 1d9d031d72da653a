// The slab's force pass (slab.cpp's portable loop, contacts_slab) with Highway vectors, compiled
// for AVX-512 and AVX2 and chosen at run time like the plane's (step_kernel_simd.cpp): blocks of
// eight grain ids, their lists laid end to end; the touching entries of a vector of list entries
// are packed, their 3-D forces (laws_generic.inc's contact_force_slab_of) computed a vector at a
// time, and each grain's summed one by one in list order, the nearest image in y before the next,
// so each build gives the portable loop's bits (-ffp-contract=off). Nothing rests in the slab:
// there are no wake bits. The integration is step_kernel_simd.cpp's, with the cross-wind motion.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/slab_kernel_simd.cpp"
#include "../simd_isa.hpp"       // the targets
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "step_kernel.hpp"
#include "simd_lanes-inl.h"

#include <cstddef>
#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace ripples::dem::kernel::HWY_NAMESPACE {
namespace slab {

// Two images in y per list entry at most, and a vector of slack.
constexpr int kMaxTouching = 2 * 8 * Simulation::kListCapacity + 8;

struct Grains {  // a block's grains, lane by lane; w the right-handed spins (spin_x, -spin, spin_z)
    BlockLanes x, y, z, vx, vy, vz, r, wx, wy, wz;
};

struct Touching {  // the touching (entry, image) pairs in list order, and their forces
    HWY_ALIGN int32_t partner[kMaxTouching], owner[kMaxTouching], position[kMaxTouching];
    HWY_ALIGN double dx[kMaxTouching], dy[kMaxTouching], dz[kMaxTouching], d2[kMaxTouching], rs[kMaxTouching],
        rj[kMaxTouching], gamma[kMaxTouching];
    HWY_ALIGN double f[3][kMaxTouching], torque[3][kMaxTouching], fn[kMaxTouching], overlap[kMaxTouching];
    int count = 0;
};

struct Start {  // per lane: gravity and drag, and what the stress planes need
    HWY_ALIGN double fx[8], fy[8], fz[8], z[8], radius[8];
    unsigned near = 0;
};

// The block's grains, their gravity and drag with the cross-wind velocity (slab.cpp's order).
HWY_INLINE void block_start(const SlabForcePass& sp, int first, unsigned awake, Grains& g, Start& s) {
    const D d;
    const ForcePass& p = sp.plane;
    const ContactInputs& in = p.contacts;
    const V zero = hn::Zero(d);
    s.near = 0;
    for (int part = 0; part < kParts; ++part) {
        const int o = part * kLanes, at = first + o;
        const Part q = block_part(awake, part);
        const Mask m = q.m;
        if (hn::AllFalse(d, m)) {
            for (BlockLanes* lanes : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.r, &g.wx, &g.wy, &g.wz})
                set_lanes(*lanes, o, zero);
            continue;
        }
        const V x = load(q, in.x + at), y = load(q, sp.y + at), z = load(q, in.z + at);
        const V vx = load(q, in.vx + at), vy = load(q, sp.vy + at), vz = load(q, in.vz + at);
        const V r = load(q, in.radius + at), mass = load(q, p.mass + at);
        set_lanes(g.x, o, x);
        set_lanes(g.y, o, y);
        set_lanes(g.z, o, z);
        set_lanes(g.vx, o, vx);
        set_lanes(g.vy, o, vy);
        set_lanes(g.vz, o, vz);
        set_lanes(g.r, o, r);
        set_lanes(g.wx, o, load(q, sp.spin_x + at));
        set_lanes(g.wy, o, hn::Neg(load(q, in.spin + at)));
        set_lanes(g.wz, o, load(q, sp.spin_z + at));
        V area, root;
        drag_constants(q, p.drag + at, area, root);
        const V rx = hn::Sub(p.wind ? wind_at(p, hn::Sub(z, load(q, p.wind_shift + at)), m) : zero, vx);
        const V ry = hn::Neg(vy), rz = hn::Neg(vz);
        const V cd = drag_of<VectorMath>(
            area, root, hn::Sqrt(hn::Add(hn::Add(hn::Mul(rx, rx), hn::Mul(ry, ry)), hn::Mul(rz, rz))));
        const V drag_x = hn::Mul(cd, rx);
        hn::Store(hn::Add(zero, drag_x), d, s.fx + o);
        hn::Store(hn::Add(zero, hn::Mul(cd, ry)), d, s.fy + o);
        hn::Store(hn::Add(hn::Mul(hn::Neg(mass), hn::Set(d, p.gravity)), hn::Mul(cd, rz)), d, s.fz + o);
        store(q, hn::Add(load(q, p.drag_sum + at), drag_x), p.drag_sum + at);
        if (in.planes)
            s.near |= mask_bits(hn::And(
                          m, hn::And(hn::Gt(z, hn::Set(d, p.planes_lo)), hn::Lt(z, hn::Set(d, p.planes_hi)))))
                      << o;
        hn::Store(z, d, s.z + o);
        hn::Store(r, d, s.radius + o);
    }
}

// The (entry, image) pairs that touch, packed in list order. An entry touches through its nearest
// image in y and, rarely, through the next as well: a vector with any second image is packed lane
// by lane, the nearest image first, as contacts_slab evaluates them.
HWY_INLINE void find_touching(const SlabForcePass& sp, const AwakeBlock& block, const Grains& g,
                              Touching& c) {
    const D d;
    const ForcePass& p = sp.plane;
    const ContactInputs& in = p.contacts;
    const int* partner = p.entry_partner + block.entry_begin;
    const uint8_t* owner = p.entry_owner + block.entry_begin;
    const uint8_t* position = p.entry_position + block.entry_begin;
    const double* gamma = p.entry_gamma + block.entry_begin;
    const V L = hn::Set(d, in.length), half = hn::Set(d, in.half_length), zero = hn::Zero(d);
    const V W = hn::Set(d, kSlabWidth), half_W = hn::Set(d, 0.5 * kSlabWidth);
    c.count = 0;
    for (int base = 0; base < block.entry_count; base += kLanes) {
        const Mask valid = hn::FirstN(d, static_cast<size_t>(block.entry_count - base));
        const auto j32 = hn::LoadU(DI32(), partner + base), own32 = load_entries(owner + base);
        const VI own = hn::And(hn::PromoteTo(DI(), own32), hn::Set(DI(), 7));
        const V xj = gather(valid, j32, in.x), yj = gather(valid, j32, sp.y), zj = gather(valid, j32, in.z),
                rj = gather(valid, j32, in.radius);
        const V dx = wrap(hn::Sub(by_owner(g.x, own), xj), L, half);
        const V dy = wrap(hn::Sub(by_owner(g.y, own), yj), W, half_W);
        const V dz = hn::Sub(by_owner(g.z, own), zj), rs = hn::Add(by_owner(g.r, own), rj);
        const V dy_next = hn::Sub(dy, hn::CopySign(W, dy));
        const V dx2 = hn::Mul(dx, dx), dz2 = hn::Mul(dz, dz), rs2 = hn::Mul(rs, rs);
        const V d2 = hn::Add(hn::Add(dx2, hn::Mul(dy, dy)), dz2);
        const V d2_next = hn::Add(hn::Add(dx2, hn::Mul(dy_next, dy_next)), dz2);
        // !(d2 >= rs^2) && d2 != 0, as the scalar loop's test
        const Mask touch = hn::AndNot(hn::Ge(d2, rs2), hn::AndNot(hn::Eq(d2, zero), valid));
        const Mask touch_next = hn::AndNot(hn::Ge(d2_next, rs2), hn::AndNot(hn::Eq(d2_next, zero), valid));
        if (hn::AllFalse(d, hn::Or(touch, touch_next))) continue;
        const int t = c.count;
        if (hn::AllFalse(d, touch_next)) {
            pack(DI32(), j32, touch, c.partner + t);
            pack(DI32(), own32, touch, c.owner + t);
            pack(DI32(), load_entries(position + base), touch, c.position + t);
            pack(d, dx, touch, c.dx + t);
            pack(d, dy, touch, c.dy + t);
            pack(d, dz, touch, c.dz + t);
            pack(d, d2, touch, c.d2 + t);
            pack(d, rs, touch, c.rs + t);
            pack(d, rj, touch, c.rj + t);
            c.count += pack(d, hn::LoadU(d, gamma + base), touch, c.gamma + t);
            continue;
        }
        HWY_ALIGN double lx[kLanes], ly[kLanes], ly_next[kLanes], lz[kLanes], l2[kLanes], l2_next[kLanes],
            lrs[kLanes], lrj[kLanes];
        hn::Store(dx, d, lx);
        hn::Store(dy, d, ly);
        hn::Store(dy_next, d, ly_next);
        hn::Store(dz, d, lz);
        hn::Store(d2, d, l2);
        hn::Store(d2_next, d, l2_next);
        hn::Store(rs, d, lrs);
        hn::Store(rj, d, lrj);
        const unsigned first = mask_bits(touch), next = mask_bits(touch_next);
        for (int lane = 0; lane < kLanes; ++lane)
            for (int image = 0; image < 2; ++image) {
                if (!((image ? next : first) >> lane & 1)) continue;
                const int e = base + lane, n = c.count++;
                c.partner[n] = partner[e];
                c.owner[n] = owner[e];
                c.position[n] = position[e];
                c.dx[n] = lx[lane];
                c.dy[n] = image ? ly_next[lane] : ly[lane];
                c.dz[n] = lz[lane];
                c.d2[n] = image ? l2_next[lane] : l2[lane];
                c.rs[n] = lrs[lane];
                c.rj[n] = lrj[lane];
                c.gamma[n] = gamma[e];
            }
    }
}

// contact_force_slab_of for the packed pairs.
HWY_INLINE void touching_forces(const SlabForcePass& sp, const Grains& g, Touching& c) {
    const D d;
    const ContactInputs& in = sp.plane.contacts;
    const V k = hn::Set(d, in.stiffness), mu = hn::Set(d, in.friction), one = hn::Set(d, 1.0);
    for (int t = 0; t < c.count; t += kLanes) {
        const Mask valid = hn::FirstN(d, static_cast<size_t>(c.count - t));
        const auto j = hn::LoadU(DI32(), c.partner + t);
        const VI own = index_mask(valid, hn::PromoteTo(DI(), hn::LoadU(DI32(), c.owner + t)));
        // Lanes past the last pair hold stale values: zeros instead, and d2 = 1.
        const auto packed = [&](const double* v) { return hn::IfThenElseZero(valid, hn::Load(d, v + t)); };
        const V dist = hn::Sqrt(hn::IfThenElse(valid, hn::Load(d, c.d2 + t), one));
        const V delta = hn::Sub(packed(c.rs), dist);
        const V n[3] = {hn::Div(packed(c.dx), dist), hn::Div(packed(c.dy), dist),
                        hn::Div(packed(c.dz), dist)};
        const V vr[3] = {hn::Sub(by_owner(g.vx, own), gather(valid, j, in.vx)),
                         hn::Sub(by_owner(g.vy, own), gather(valid, j, sp.vy)),
                         hn::Sub(by_owner(g.vz, own), gather(valid, j, in.vz))};
        const V wi[3] = {by_owner(g.wx, own), by_owner(g.wy, own), by_owner(g.wz, own)};
        const V wj[3] = {gather(valid, j, sp.spin_x), hn::Neg(gather(valid, j, in.spin)),
                         gather(valid, j, sp.spin_z)};
        const SlabPairForceOf<V> f = contact_force_slab_of<VectorMath>(
            n, delta, vr, by_owner(g.r, own), wi, packed(c.rj), wj, k, packed(c.gamma), mu);
        for (int a = 0; a < 3; ++a) {
            hn::Store(f.f[a], d, c.f[a] + t);
            hn::Store(f.torque[a], d, c.torque[a] + t);
        }
        hn::Store(f.normal, d, c.fn + t);
        hn::Store(delta, d, c.overlap + t);
    }
}

// One grain's sums over its pairs in contacts_slab's order, written to the pass's outputs; returns
// the index of the next grain's first pair.
HWY_INLINE int grain_sums(const SlabForcePass& sp, const Touching& c, const Start& s, int lane, int i, int t,
                          double& overlap) {
    const ForcePass& p = sp.plane;
    const ContactInputs& in = p.contacts;
    const auto si = static_cast<std::size_t>(i);
    const bool near = (s.near >> lane & 1) != 0;
    const Grain me{s.z[lane], s.radius[lane], 0.0, false, near};
    ContactSums cs;
    cs.fx = s.fx[lane];
    cs.fz = s.fz[lane];
    cs.overlap = overlap;
    double fy = s.fy[lane], tx = 0, tz = 0;
    double carried[kMaxStressPlanes];
    for (std::size_t q = 0; q < in.planes; ++q) carried[q] = 0.0;
    for (; t < c.count && c.owner[t] == lane; ++t) {
        cs.fx += c.f[0][t];
        fy += c.f[1][t];
        cs.fz += c.f[2][t];
        cs.torque -= c.torque[1][t];
        tx += c.torque[0][t];
        tz += c.torque[2][t];
        record_partner(in, me, cs, carried, c.position[t], c.partner[t], c.f[0][t], c.fn[t], c.overlap[t]);
    }
    if (near)
        for (std::size_t q = 0; q < in.planes; ++q) p.plane_contact[si * in.planes + q] += carried[q] * p.dt;
    p.fx[si] = cs.fx;
    sp.fy[si] = fy;
    p.fz[si] = cs.fz;
    p.torque[si] = cs.torque;
    sp.torque_x[si] = tx;
    sp.torque_z[si] = tz;
    p.fixed_sum[si] += cs.fixed_x * p.dt;
    p.resting_sum[si] += cs.resting_x * p.dt;
    p.contacts_out[si] = static_cast<uint8_t>(cs.contacts > 255 ? 255 : cs.contacts);
    p.wake_mask[si] = 0;
    overlap = cs.overlap;
    return t;
}

}  // namespace slab

double ForcesSlabSimd(const SlabForcePass& p, const AwakeBlock* blocks, long count, double overlap) {
    slab::Touching c;
    slab::Grains grains;
    slab::Start start;
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        const unsigned awake = blocks[b].awake;
        slab::block_start(p, first, awake, grains, start);
        slab::find_touching(p, blocks[b], grains, c);
        slab::touching_forces(p, grains, c);
        int t = 0;
        for (unsigned bits = awake; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits);
            t = slab::grain_sums(p, c, start, lane, first + lane, t, overlap);
        }
    }
    return overlap;
}

}  // namespace ripples::dem::kernel::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ripples::dem::kernel {

double forces_slab_simd(Isa isa, const SlabForcePass& p, const AwakeBlock* blocks, long count,
                        double overlap) {
#if HWY_TARGETS & HWY_AVX3
    if (isa == Isa::avx512) return N_AVX3::ForcesSlabSimd(p, blocks, count, overlap);
#endif
#if HWY_TARGETS & HWY_AVX2
    if (isa == Isa::avx2) return N_AVX2::ForcesSlabSimd(p, blocks, count, overlap);
#endif
    (void)isa, (void)p, (void)blocks, (void)count;
    return overlap;
}

}  // namespace ripples::dem::kernel
#endif
