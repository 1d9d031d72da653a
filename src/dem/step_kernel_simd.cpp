// step_kernel.hpp's two passes with Highway vectors, compiled for AVX-512 and AVX2 and chosen at
// run time (forces.cpp; called from forces.cpp and integrate.cpp): a block of eight grain ids is
// one vector of doubles on AVX-512 and two on AVX2. The laws are laws_generic.inc's templates
// instantiated for the target's vectors, so each build applies the portable loops' operations in
// their order (-ffp-contract=off: no FMA) and gives their bits. A grain's touching contacts are
// evaluated a vector of list entries at a time and summed one by one in list order. What needs the
// surface Z(x) is left to the portable caller. Both targets use fault-free masked loads and stores
// (a block may end past the last grain).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "dem/step_kernel_simd.cpp"
#include "../simd_isa.hpp"     // the targets
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "step_kernel.hpp"
#include "simd_lanes-inl.h"

#include <cstddef>
#include <cstdint>
#include <limits>

HWY_BEFORE_NAMESPACE();
namespace ripples::dem::kernel::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The contacts of the awake grains of one block: their lists laid end to end
// (Simulation::lay_out_lists), so that a vector of entries of any grains fills the lanes (a list
// holds about five entries, two or three of them touching). The touching entries are packed in
// order, their forces computed a vector at a time, then summed grain by grain in list order.
constexpr int kMaxEntries = 8 * Simulation::kListCapacity + 8;  // eight lists and a vector of slack

struct BlockContacts {  // the touching entries, packed in entry order, and their forces
    HWY_ALIGN int32_t t_partner[kMaxEntries], t_owner[kMaxEntries], t_position[kMaxEntries];
    HWY_ALIGN double t_dx[kMaxEntries], t_dz[kMaxEntries], t_d2[kMaxEntries], t_rs[kMaxEntries],
        t_rj[kMaxEntries], t_gamma[kMaxEntries];
    HWY_ALIGN double fx[kMaxEntries], fz[kMaxEntries], ft[kMaxEntries], fn[kMaxEntries], overlap[kMaxEntries];
    HWY_ALIGN double torque_arm[kMaxEntries];  // r_i F_t
    int touching = 0;
    double largest_overlap = 0;
};

HWY_INLINE void find_touching(const ForcePass& p, const AwakeBlock& block, const BlockGrains& g,
                              BlockContacts& c) {
    const D d;
    const ContactInputs& in = p.contacts;
    const int* partner = p.entry_partner + block.entry_begin;
    const uint8_t* owner = p.entry_owner + block.entry_begin;
    const uint8_t* position = p.entry_position + block.entry_begin;
    const double* gamma = p.entry_gamma + block.entry_begin;
    const V L = hn::Set(d, in.length), half = hn::Set(d, in.half_length), zero = hn::Zero(d);
    c.touching = 0;
    for (int base = 0; base < block.entry_count; base += kLanes) {
        const Mask valid = hn::FirstN(d, static_cast<size_t>(block.entry_count - base));
        const auto j32 = hn::LoadU(DI32(), partner + base), own32 = load_entries(owner + base);
        const VI own =
            hn::And(hn::PromoteTo(DI(), own32), hn::Set(DI(), 7));  // lanes in [0, 8), the slack too
        const V xj = gather(valid, j32, in.x), zj = gather(valid, j32, in.z),
                rj = gather(valid, j32, in.radius);
        const V dx = wrap(hn::Sub(by_owner(g.x, own), xj), L, half);
        const V dz = hn::Sub(by_owner(g.z, own), zj), rs = hn::Add(by_owner(g.r, own), rj);
        const V d2 = hn::Add(hn::Mul(dx, dx), hn::Mul(dz, dz));
        // Touching: !(d2 >= rs^2) && d2 != 0, as the scalar loop's test (true for a NaN d2).
        const Mask touch = hn::AndNot(hn::Ge(d2, hn::Mul(rs, rs)), hn::AndNot(hn::Eq(d2, zero), valid));
        if (hn::AllFalse(d, touch)) continue;
        const int t = c.touching;
        pack(DI32(), j32, touch, c.t_partner + t);
        pack(DI32(), own32, touch, c.t_owner + t);
        pack(DI32(), load_entries(position + base), touch, c.t_position + t);
        pack(d, dx, touch, c.t_dx + t);
        pack(d, dz, touch, c.t_dz + t);
        pack(d, d2, touch, c.t_d2 + t);
        pack(d, rs, touch, c.t_rs + t);
        pack(d, rj, touch, c.t_rj + t);
        c.touching += pack(d, hn::LoadU(d, gamma + base), touch, c.t_gamma + t);
    }
}

// contact_force_of for the packed touching entries.
HWY_INLINE void touching_forces(const ContactInputs& in, const BlockGrains& g, BlockContacts& c) {
    const D d;
    const V k = hn::Set(d, in.stiffness), mu = hn::Set(d, in.friction), one = hn::Set(d, 1.0);
    V largest = hn::Zero(d);
    for (int t = 0; t < c.touching; t += kLanes) {
        const Mask valid = hn::FirstN(d, static_cast<size_t>(c.touching - t));
        const auto j = hn::LoadU(DI32(), c.t_partner + t);
        const VI own = index_mask(valid, hn::PromoteTo(DI(), hn::LoadU(DI32(), c.t_owner + t)));
        // Lanes past the last touching entry hold stale values: zeros instead, and d2 = 1.
        const V dx = hn::IfThenElseZero(valid, hn::Load(d, c.t_dx + t)),
                dz = hn::IfThenElseZero(valid, hn::Load(d, c.t_dz + t));
        const V rs = hn::IfThenElseZero(valid, hn::Load(d, c.t_rs + t)),
                gamma = hn::IfThenElseZero(valid, hn::Load(d, c.t_gamma + t));
        const V d2 = hn::IfThenElse(valid, hn::Load(d, c.t_d2 + t), one);
        const V dist = hn::Sqrt(d2), nx = hn::Div(dx, dist), nz = hn::Div(dz, dist),
                delta = hn::Sub(rs, dist);
        const V vrx = hn::Sub(by_owner(g.vx, own), gather(valid, j, in.vx)),
                vrz = hn::Sub(by_owner(g.vz, own), gather(valid, j, in.vz));
        const V spin_j =
            hn::Mul(hn::IfThenElseZero(valid, hn::Load(d, c.t_rj + t)), gather(valid, j, in.spin));
        const PairForceOf<V> f = contact_force_of<VectorMath>(nx, nz, delta, vrx, vrz, by_owner(g.spin, own),
                                                              spin_j, k, gamma, mu);
        hn::Store(f.fx, d, c.fx + t);
        hn::Store(f.fz, d, c.fz + t);
        hn::Store(f.torque_arm_force, d, c.ft + t);
        hn::Store(f.normal, d, c.fn + t);
        hn::Store(delta, d, c.overlap + t);
        hn::Store(hn::Mul(by_owner(g.r, own), f.torque_arm_force), d, c.torque_arm + t);
        largest = hn::IfThenElse(valid, hn::Max(delta, largest), largest);
    }
    HWY_ALIGN double lanes[kLanes];
    hn::Store(largest, d, lanes);
    c.largest_overlap = 0;
    for (const double o : lanes) c.largest_overlap = o > c.largest_overlap ? o : c.largest_overlap;
}

struct LaneSums {  // each lane's sums, stored together at the end of the block
    HWY_ALIGN double fx[8], fz[8], torque[8], fixed[8], resting[8];
    int contacts[8];
    std::uint32_t wakes[8];
};

struct BlockStart {  // per lane: gravity and drag, and what the contact sums need of the grain
    HWY_ALIGN double fx[8], fz[8], z[8], radius[8], wake[8];
    unsigned fast = 0, near = 0;  // faster than the wake speed; near a stress plane
};

// The block's grains (BlockGrains), and their gravity and drag; without wind the fluid is at rest.
HWY_INLINE void block_start(const ForcePass& p, int first, unsigned awake, BlockGrains& g, BlockStart& s) {
    const D d;
    const ContactInputs& in = p.contacts;
    const V zero = hn::Zero(d);
    s.fast = s.near = 0;
    for (int part = 0; part < kParts; ++part) {
        const int o = part * kLanes, at = first + o;
        const Part q = block_part(awake, part);
        const Mask m = q.m;
        if (hn::AllFalse(d, m)) {
            for (BlockLanes* lanes : {&g.x, &g.z, &g.vx, &g.vz, &g.spin, &g.r}) set_lanes(*lanes, o, zero);
            continue;
        }
        const V x = load(q, in.x + at), z = load(q, in.z + at);
        const V vx = load(q, in.vx + at), vz = load(q, in.vz + at);
        const V r = load(q, in.radius + at), mass = load(q, p.mass + at);
        set_lanes(g.x, o, x);
        set_lanes(g.z, o, z);
        set_lanes(g.vx, o, vx);
        set_lanes(g.vz, o, vz);
        set_lanes(g.spin, o, hn::Mul(r, load(q, in.spin + at)));
        set_lanes(g.r, o, r);
        V area, root;
        drag_constants(q, p.drag + at, area, root);
        const V rx = hn::Sub(p.wind ? wind_at(p, hn::Sub(z, load(q, p.wind_shift + at)), m) : zero, vx);
        const V rz = hn::Neg(vz);
        const V cd = drag_of<VectorMath>(area, root, hn::Sqrt(hn::Add(hn::Mul(rx, rx), hn::Mul(rz, rz))));
        const V drag_x = hn::Mul(cd, rx);
        hn::Store(hn::Add(zero, drag_x), d, s.fx + o);
        hn::Store(hn::Add(hn::Mul(hn::Neg(mass), hn::Set(d, p.gravity)), hn::Mul(cd, rz)), d, s.fz + o);
        store(q, hn::Add(load(q, p.drag_sum + at), drag_x), p.drag_sum + at);
        const V speed2 = hn::Add(hn::Mul(vx, vx), hn::Mul(vz, vz));
        s.fast |= mask_bits(hn::And(m, hn::Gt(speed2, hn::Set(d, p.wake_speed2)))) << o;
        if (in.planes)
            s.near |= mask_bits(hn::And(
                          m, hn::And(hn::Gt(z, hn::Set(d, p.planes_lo)), hn::Lt(z, hn::Set(d, p.planes_hi)))))
                      << o;
        hn::Store(z, d, s.z + o);
        hn::Store(r, d, s.radius + o);
        hn::Store(hn::Mul(hn::Set(d, p.wake_force), mass), d, s.wake + o);
    }
}

// A lane near a stress plane: add_contact over its touching entries, with the planes.
HWY_INLINE int lane_with_planes(const ForcePass& p, const BlockContacts& c, const BlockStart& s, int lane,
                                int i, int t, LaneSums& sums) {
    const ContactInputs& in = p.contacts;
    const auto si = static_cast<std::size_t>(i);
    const Grain me{s.z[lane], s.radius[lane], s.wake[lane], (s.fast >> lane & 1) != 0, true};
    ContactSums cs;
    cs.fx = s.fx[lane];
    cs.fz = s.fz[lane];
    double carried[kMaxStressPlanes];
    for (std::size_t q = 0; q < in.planes; ++q) carried[q] = 0.0;
    for (; t < c.touching && c.t_owner[t] == lane; ++t)
        add_contact(in, me, cs, carried, static_cast<int>(c.t_position[t]), static_cast<int>(c.t_partner[t]),
                    c.fx[t], c.fz[t], c.ft[t], c.fn[t], c.overlap[t]);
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
HWY_INLINE int lane_sums(const ContactInputs& in, const BlockContacts& c, const BlockStart& s, int lane,
                         int t, LaneSums& sums) {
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

HWY_INLINE void store_sums(const ForcePass& p, int first, unsigned awake, const LaneSums& sums) {
    const D d;
    const V dt = hn::Set(d, p.dt);
    for (int part = 0; part < kParts; ++part) {
        const int o = part * kLanes, at = first + o;
        const Part q = block_part(awake, part);
        store(q, hn::Load(d, sums.fx + o), p.fx + at);
        store(q, hn::Load(d, sums.fz + o), p.fz + at);
        store(q, hn::Load(d, sums.torque + o), p.torque + at);
        store(q, hn::Add(load(q, p.fixed_sum + at), hn::Mul(hn::Load(d, sums.fixed + o), dt)),
              p.fixed_sum + at);
        store(q, hn::Add(load(q, p.resting_sum + at), hn::Mul(hn::Load(d, sums.resting + o), dt)),
              p.resting_sum + at);
    }
    const auto lane_out = [&](int lane) {
        p.contacts_out[first + lane] =
            static_cast<uint8_t>(sums.contacts[lane] > 255 ? 255 : sums.contacts[lane]);
        p.wake_mask[first + lane] = sums.wakes[lane];
    };
    if (awake == 0xffu)
        for (int lane = 0; lane < 8; ++lane) lane_out(lane);
    else
        for (unsigned bits = awake; bits != 0; bits &= bits - 1) lane_out(__builtin_ctz(bits));
}

double ForcesSimd(const ForcePass& p, const AwakeBlock* blocks, long count, double overlap) {
    BlockContacts c;
    BlockGrains grains;
    BlockStart start;
    LaneSums sums{};
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        const unsigned awake = blocks[b].awake;
        block_start(p, first, awake, grains, start);
        find_touching(p, blocks[b], grains, c);
        touching_forces(p.contacts, grains, c);
        int t = 0;  // the packed touching entries, grain by grain (lane order), each grain's in list order
        for (unsigned bits = awake; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits), t0 = t;
            t = (start.near >> lane & 1) ? lane_with_planes(p, c, start, lane, first + lane, t, sums)
                                         : lane_sums(p.contacts, c, start, lane, t, sums);
            sums.contacts[lane] = t - t0;
        }
        if (c.largest_overlap > overlap) overlap = c.largest_overlap;
        store_sums(p, first, awake, sums);
    }
    return overlap;
}

struct PartMotion {  // one part of a block's step: before and after, and the lanes that went wrong
    V x0, z0, x, z, vx, vz, w;
    Mask bad;
};

// Symplectic Euler (laws_generic.inc) for the awake lanes m, as Simulation::integrate_grain:
// velocities, spin, positions wrapped into [0, L) with their periodic images, old positions kept.
HWY_INLINE PartMotion advance(const IntegratePass& p, int at, const Part& q) {
    const D d;
    const Mask m = q.m;
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0), dt = hn::Set(d, p.dt), L = hn::Set(d, p.length);
    PartMotion s;
    const V fx = load(q, p.fx + at), fz = load(q, p.fz + at);
    const V torque = load(q, p.torque + at);
    s.bad = hn::AndNot(hn::Lt(hn::Abs(hn::Add(hn::Add(fx, fz), torque)),
                              hn::Set(d, std::numeric_limits<double>::infinity())),
                       m);
    s.bad = hn::Or(s.bad, hn::And(m, hn::Gt(hn::Add(hn::Abs(fx), hn::Abs(fz)), hn::Set(d, 1e12))));
    s.x0 = load(q, p.x + at);
    s.z0 = load(q, p.z + at);
    store(q, s.x0, p.old_x + at);
    store(q, s.z0, p.old_z + at);
    const V mass = hn::IfThenElse(m, load(q, p.mass + at), one),
            inertia = hn::IfThenElse(m, load(q, p.inertia + at), one);
    s.vx = kicked(load(q, p.vx + at), fx, mass, dt);
    s.vz = kicked(load(q, p.vz + at), fz, mass, dt);
    s.w = kicked(load(q, p.spin + at), torque, inertia, dt);
    store(q, s.vx, p.vx + at);
    store(q, s.vz, p.vz + at);
    store(q, s.w, p.spin + at);
    V x = drifted(s.x0, s.vx, dt);
    s.bad = hn::Or(s.bad,
                   hn::AndNot(hn::Lt(hn::Add(hn::Abs(s.vx), hn::Abs(s.vz)), hn::Set(d, p.speed_limit)), m));
    const Mask past_end = hn::And(m, hn::Ge(x, L));
    x = hn::IfThenElse(past_end, hn::Sub(x, L), x);
    const Mask before_start = hn::And(m, hn::Lt(x, zero));
    s.x = hn::IfThenElse(before_start, hn::Add(x, L), x);
    const unsigned up = mask_bits(past_end), down = mask_bits(before_start);
    for (unsigned bits = up | down; bits != 0; bits &= bits - 1) {
        const int lane = __builtin_ctz(bits);
        p.image[at + lane] += static_cast<int>(up >> lane & 1) - static_cast<int>(down >> lane & 1);
    }
    s.z = drifted(s.z0, s.vz, dt);
    store(q, s.x, p.x + at);
    store(q, s.z, p.z + at);
    return s;
}

// Simulation::integrate_cross_wind for the awake lanes of a part: returns dy since the list was
// built, and adds the lanes that went wrong to bad. std::round (half away from zero) is Trunc and
// one more away from zero where the remainder reaches a half; the floor of a tiny negative y may round up to
// the period.
HWY_INLINE V cross_wind(const IntegratePass& p, int at, const Part& q, Mask& bad) {
    const D d;
    const SlabIntegrate& sl = *p.slab;
    const Mask m = q.m;
    const V one = hn::Set(d, 1.0), dt = hn::Set(d, p.dt), W = hn::Set(d, kSlabWidth);
    const V fy = load(q, sl.fy + at), tx = load(q, sl.torque_x + at), tz = load(q, sl.torque_z + at);
    bad = hn::Or(bad, hn::AndNot(hn::Lt(hn::Abs(hn::Add(hn::Add(fy, tx), tz)),
                                        hn::Set(d, std::numeric_limits<double>::infinity())),
                                 m));
    const V mass = hn::IfThenElse(m, load(q, p.mass + at), one),
            inertia = hn::IfThenElse(m, load(q, p.inertia + at), one);
    const V vy = kicked(load(q, sl.vy + at), fy, mass, dt);
    store(q, vy, sl.vy + at);
    store(q, kicked(load(q, sl.spin_x + at), tx, inertia, dt), sl.spin_x + at);
    store(q, kicked(load(q, sl.spin_z + at), tz, inertia, dt), sl.spin_z + at);
    V y = drifted(load(q, sl.y + at), vy, dt);
    y = hn::Sub(y, hn::Mul(W, hn::Floor(hn::Div(y, W))));
    y = hn::IfThenElseZero(hn::Lt(y, W), y);
    store(q, y, sl.y + at);
    bad = hn::Or(bad, hn::AndNot(hn::Lt(hn::Abs(vy), hn::Set(d, p.speed_limit)), m));
    V dy = hn::Sub(y, load(q, sl.ref_y + at));
    const V ratio = hn::Div(dy, W), whole = hn::Trunc(ratio);
    const V rounded = hn::IfThenElse(hn::Ge(hn::Abs(hn::Sub(ratio, whole)), hn::Set(d, 0.5)),
                                     hn::Add(whole, hn::CopySign(one, ratio)), whole);
    dy = hn::Sub(dy, hn::Mul(W, rounded));
    return hn::IfThenElseZero(m, dy);
}

// The flags (Simulation::step_flags); the crossing and depth tests that need Z(x) are left
// pending. Returns the lanes (bits) left to the portable code.
HWY_INLINE unsigned part_flags(const IntegratePass& p, int at, const Part& q, const PartMotion& s) {
    const D d;
    const Mask m = q.m;
    const Mask rising = hn::Lt(s.z0, s.z);
    const V low = hn::IfThenElse(rising, s.z0, s.z), high = hn::IfThenElse(rising, s.z, s.z0);
    const unsigned band = mask_bits(
        hn::And(m, hn::And(hn::Gt(high, hn::Set(d, p.band_lo)), hn::Lt(low, hn::Set(d, p.band_hi)))));
    unsigned near_planes = 0, asleep = 0, deep = 0;
    if (p.planes)
        near_planes = mask_bits(
            hn::And(m, hn::And(hn::Gt(high, hn::Set(d, p.plane_lo)), hn::Lt(low, hn::Set(d, p.plane_hi)))));
    if (p.sleep) {
        const V rw = hn::Mul(load(q, p.radius + at), s.w);
        const V speed2 = hn::Add(hn::Add(hn::Mul(s.vx, s.vx), hn::Mul(s.vz, s.vz)), hn::Mul(rw, rw));
        const unsigned slow = mask_bits(hn::And(m, hn::Lt(speed2, hn::Set(d, p.sleep_speed2))));
        unsigned touching = 0;  // lanes with a contact
        if (q.full) {
            const DI32 di;
            uint8_t bits[8] = {};
            hn::StoreMaskBits(di, hn::Gt(hn::PromoteTo(di, hn::LoadU(DU8(), p.contacts + at)), hn::Zero(di)),
                              bits);
            touching = bits[0];
        } else {
            for (unsigned bits = q.bits; bits != 0; bits &= bits - 1)
                if (p.contacts[at + __builtin_ctz(bits)] > 0) touching |= bits & -bits;
        }
        // The calm time (float) grows by dt in calm lanes and restarts elsewhere.
        const DF df;
        const uint8_t calm = static_cast<uint8_t>(slow & touching);
        const auto calm_lanes = hn::LoadMaskBits(df, &calm);
        const auto calm_time = hn::IfThenElseZero(
            calm_lanes, hn::Add(load(q, p.calm_time + at, df), hn::Set(df, static_cast<float>(p.dt))));
        store(q, calm_time, p.calm_time + at, df);
        uint8_t ready[8] = {};
        hn::StoreMaskBits(df, hn::And(calm_lanes, hn::Ge(calm_time, hn::Set(df, p.sleep_time))), ready);
        if (p.sleep_depth <= 0)
            asleep = ready[0];
        else if (ready[0])
            deep = ready[0] & mask_bits(hn::Lt(s.z, hn::Set(d, p.deep_below)));
    }
    const DI32 di;
    const auto flag = [&](unsigned lanes, StepFlag f) {
        const uint8_t bits = static_cast<uint8_t>(lanes);
        return hn::IfThenElseZero(hn::LoadMaskBits(di, &bits), hn::Set(di, bit(f)));
    };
    const auto flags =
        hn::Or(hn::Or(flag(band, StepFlag::pending_crossing), flag(near_planes, StepFlag::near_stress_plane)),
               hn::Or(flag(asleep, StepFlag::falls_asleep), flag(deep, StepFlag::pending_depth)));
    store(q, hn::DemoteTo(DU8(), flags), p.flags + at, DU8());
    return band | deep;
}

IntegrateResult IntegrateSimd(const IntegratePass& p, const AwakeBlock* blocks, long count, int* pending) {
    const D d;
    const V L = hn::Set(d, p.length), half = hn::Set(d, 0.5 * p.length);
    IntegrateResult out;
    V moved = hn::Zero(d);
    for (long b = 0; b < count; ++b) {
        const int first = blocks[b].first;
        unsigned left = 0, bad = 0;
        for (int part = 0; part < kParts; ++part) {
            const int o = part * kLanes, at = first + o;
            const Part q = block_part(blocks[b].awake, part);
            const Mask m = q.m;
            if (hn::AllFalse(d, m)) continue;
            PartMotion s = advance(p, at, q);
            const V dx = wrap(hn::Sub(s.x, load(q, p.ref_x + at)), L, half);
            const V dz = hn::Sub(s.z, load(q, p.ref_z + at));
            V d2 = hn::Add(hn::Mul(dx, dx), hn::Mul(dz, dz));
            if (p.slab) {
                const V dy = cross_wind(p, at, q, s.bad);
                d2 = hn::Add(d2, hn::Mul(dy, dy));
            }
            moved = hn::IfThenElse(m, hn::Max(d2, moved), moved);
            left |= part_flags(p, at, q, s) << o;
            bad |= mask_bits(s.bad) << o;
        }
        for (unsigned bits = left; bits != 0; bits &= bits - 1)
            pending[out.pending++] = first + __builtin_ctz(bits);
        if (bad) out.bad = first + 31 - __builtin_clz(bad);
    }
    HWY_ALIGN double lanes[kLanes];
    hn::Store(moved, d, lanes);
    for (const double d2 : lanes) out.moved = d2 > out.moved ? d2 : out.moved;
    return out;
}

}  // namespace ripples::dem::kernel::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ripples::dem::kernel {

double forces_simd(Isa isa, const ForcePass& p, const AwakeBlock* blocks, long count, double overlap) {
#if HWY_TARGETS & HWY_AVX3
    if (isa == Isa::avx512) return N_AVX3::ForcesSimd(p, blocks, count, overlap);
#endif
#if HWY_TARGETS & HWY_AVX2
    if (isa == Isa::avx2) return N_AVX2::ForcesSimd(p, blocks, count, overlap);
#endif
    (void)isa, (void)p, (void)blocks, (void)count;
    return overlap;
}

IntegrateResult integrate_simd(Isa isa, const IntegratePass& p, const AwakeBlock* blocks, long count,
                               int* pending) {
#if HWY_TARGETS & HWY_AVX3
    if (isa == Isa::avx512) return N_AVX3::IntegrateSimd(p, blocks, count, pending);
#endif
#if HWY_TARGETS & HWY_AVX2
    if (isa == Isa::avx2) return N_AVX2::IntegrateSimd(p, blocks, count, pending);
#endif
    (void)isa, (void)p, (void)blocks, (void)count, (void)pending;
    return {};
}

}  // namespace ripples::dem::kernel
#endif
