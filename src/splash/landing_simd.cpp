// landing_simd.hpp's searches with Highway vectors, compiled for AVX-512 and AVX2 and chosen at run
// time: a vector holds four grains on AVX2 and eight on AVX-512. Each lane applies the scalar
// search's operations in its order (floor for fast_floor, a select on h0's sign bit for the node
// choice, the gathered heights of the cells around the landing point), and -ffp-contract=off keeps
// FMA out, so every build gives the portable automaton's bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "splash/landing_simd.cpp"
#include "../simd_isa.hpp"     // the targets
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "landing_simd.hpp"

#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace ripples::splash::landing::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DI32 = hn::Rebind<int32_t, D>;  // cell indices
using V = hn::Vec<D>;
using VI = hn::Vec<DI32>;
using Mask = hn::Mask<D>;
constexpr std::size_t kLanes = HWY_LANES(double);

// z[i] in every lane (the masked gather: the unmasked one is slower on some CPUs, and GCC warns
// about the plain AVX2 form's pass-through operand)
HWY_INLINE V gather(const double* z, VI i) {
#if HWY_TARGET == HWY_AVX3
    return V{_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, i.raw, z, 8)};
#elif HWY_TARGET == HWY_AVX2
    return V{_mm256_mask_i32gather_pd(_mm256_setzero_pd(), z, i.raw,
                                      _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8)};
#else
    return hn::GatherIndex(D(), z, hn::PromoteTo(hn::RebindToSigned<D>(), i));
#endif
}

// The lattice interval of x: y = x / dx - 1/2 between nodes i = floor(y) and i + 1, f = y - i.
struct Bracket {
    VI i;
    V f;
};
HWY_INLINE Bracket bracket(V x, const Lattice& bed) {
    const D d;
    const V y = hn::Sub(hn::Mul(x, hn::Set(d, bed.inv_dx)), hn::Set(d, 0.5));
    const V fl = hn::Floor(y);
    return {hn::DemoteTo(DI32(), fl), hn::Sub(y, fl)};
}
// (1 - f) z[i] + f z[i + 1]: the bed between the nodes
HWY_INLINE V interpolate(const double* z, const Bracket& b) {
    const D d;
    return hn::Add(hn::Mul(hn::Sub(hn::Set(d, 1.0), b.f), gather(z, b.i)),
                   hn::Mul(b.f, gather(z, hn::Add(b.i, hn::Set(DI32(), 1)))));
}
HWY_INLINE Mask differ(V a, V b) { return hn::Not(hn::Eq(a, b)); }  // a != b, true for NaN as in C++

std::size_t Near(const Lattice& bed, const double* x_up, const double* l0, const double* cot, double* l,
                 bool* near, std::size_t n) {
    const D d;
    const double* z = bed.z;
    const V one = hn::Set(d, 1.0), two = hn::Set(d, 2.0), zero = hn::Zero(d), dx = hn::Set(d, bed.dx),
            length = hn::Set(d, bed.length), inv_length = hn::Set(d, bed.inv_length);
    const VI plus_one = hn::Set(DI32(), 1);
    std::size_t j = 0;
    for (; j + kLanes <= n; j += kLanes) {
        const V xu = hn::LoadU(d, x_up + j), hop = hn::LoadU(d, l0 + j), c = hn::LoadU(d, cot + j);
        const V z_up = interpolate(z, bracket(xu, bed));
        V flat = hn::Add(xu, hop);
        flat = hn::Sub(flat, hn::Mul(length, hn::Floor(hn::Mul(flat, inv_length))));
        const Bracket at = bracket(flat, bed);
        const V f = at.f;
        const V z_m1 = gather(z, hn::Sub(at.i, plus_one)), z_0 = gather(z, at.i),
                z_p1 = gather(z, hn::Add(at.i, plus_one)), z_p2 = gather(z, hn::Add(at.i, hn::Add(plus_one, plus_one)));
        const V z_flat = hn::Add(hn::Mul(hn::Sub(one, f), z_0), hn::Mul(f, z_p1));
        const V h0 = hn::Mul(hn::Neg(c), hn::Sub(z_up, z_flat));
        const V longer = hn::IfNegativeThenElse(h0, one, zero);
        const V step = hn::Mul(hn::Sub(hn::Mul(two, longer), one), dx);
        const V z_next = hn::IfNegativeThenElse(h0, z_p1, z_0), z_after = hn::IfNegativeThenElse(h0, z_p2, z_m1);
        const V t1 = hn::Mul(hn::Sub(longer, f), dx), t2 = hn::Add(t1, step);
        const V h1 = hn::Sub(t1, hn::Mul(c, hn::Sub(z_up, z_next)));
        const V h2 = hn::Sub(t2, hn::Mul(c, hn::Sub(z_up, z_after)));
        const V first = hn::Add(hop, hn::Div(hn::Mul(t1, h0), hn::Sub(h0, h1)));
        const V second = hn::Add(hn::Add(hop, t1), hn::Div(hn::Mul(step, h1), hn::Sub(h1, h2)));
        const Mask in_first =
            hn::And(hn::And(hn::Ge(hn::Mul(h1, step), zero), hn::Gt(hn::Add(hop, t1), zero)), differ(h0, h1));
        const Mask in_second =
            hn::And(hn::And(hn::Ge(hn::Mul(h2, step), zero), hn::Gt(hn::Add(hop, t2), zero)), differ(h1, h2));
        hn::StoreU(hn::IfThenElse(in_first, first, second), d, l + j);
        uint8_t found[8] = {};
        hn::StoreMaskBits(d, hn::Or(in_first, in_second), found);
        for (std::size_t k = 0; k < kLanes; ++k) near[j + k] = (found[0] >> k) & 1;
    }
    return j;
}

// Automaton::wrap lane by lane: in [0, L) as it is, else reduced and then put back into range.
HWY_INLINE V wrap_lanes(V raw, V length, V inv_length) {
    const V zero = hn::Zero(D());
    V w = hn::Sub(raw, hn::Mul(length, hn::Floor(hn::Mul(raw, inv_length))));
    w = hn::IfThenElse(hn::Ge(w, length), hn::Sub(w, length), w);
    w = hn::IfThenElse(hn::Lt(w, zero), hn::Add(w, length), w);
    return hn::IfThenElse(hn::And(hn::Ge(raw, zero), hn::Lt(raw, length)), raw, w);
}

// The landing between the bracketing nodes (tp, hp) and (tc, hc) where the walk stopped: the linear
// root of h, or, for a walk that went back behind the take-off, the point behind it.
HWY_INLINE V landing_root(V hop, V tp, V hp, V tc, V hc, Mask back_at) {
    const V behind = hn::Div(hn::Mul(hn::Add(hop, tp), hop), hn::Add(hp, hop));
    const V crossing = hn::Add(hn::Add(hop, tp), hn::Div(hn::Mul(hn::Sub(tc, tp), hp), hn::Sub(hp, hc)));
    return hn::IfThenElse(back_at, behind, crossing);
}

void Window(const Lattice& bed, int nodes, const double* x_up, const double* l0, const double* cot, double* l,
            const int* which, bool* found, std::size_t count) {
    const D d;
    const DI32 di;
    const double* z = bed.z;
    const V one = hn::Set(d, 1.0), zero = hn::Zero(d), dx = hn::Set(d, bed.dx), length = hn::Set(d, bed.length),
            inv_length = hn::Set(d, bed.inv_length);
    for (std::size_t g = 0; g < count; g += kLanes) {
        HWY_ALIGN double xs[kLanes], hops[kLanes], cs[kLanes], out[kLanes];
        int lane[kLanes];
        for (std::size_t k = 0; k < kLanes; ++k) {
            lane[k] = which[g + k < count ? g + k : count - 1];  // the last group padded
            xs[k] = x_up[lane[k]];
            hops[k] = l0[lane[k]];
            cs[k] = cot[lane[k]];
        }
        const V xu = hn::Load(d, xs), hop = hn::Load(d, hops), c = hn::Load(d, cs);
        const V z_up = interpolate(z, bracket(xu, bed));
        const Bracket at = bracket(wrap_lanes(hn::Add(xu, hop), length, inv_length), bed);
        const V z_flat = interpolate(z, at);
        const V h0 = hn::Mul(hn::Neg(c), hn::Sub(z_up, z_flat));
        const Mask flat_bed = hn::Eq(h0, zero);  // the walk returns l0
        const Mask longer = hn::Lt(h0, zero);
        const V step = hn::IfThenElse(longer, dx, hn::Neg(dx));
        V t = hn::IfThenElse(longer, hn::Mul(hn::Sub(one, at.f), dx), hn::Mul(hn::Neg(at.f), dx));
        const VI longer_i = hn::DemoteTo(di, hn::IfThenElseZero(longer, one));  // 1 or 0
        VI node = hn::Add(at.i, longer_i);                                        // i + 1 or i
        const VI dir = hn::Sub(hn::Add(longer_i, longer_i), hn::Set(di, 1));      // +1 or -1
        V t_prev = zero, h_prev = h0, tp = zero, hp = zero, tc = zero, hc = zero;
        Mask done = flat_bed, back_at = hn::MaskFromVec(zero);
        for (int m = 1; m <= nodes; ++m) {
            const V h = hn::Sub(t, hn::Mul(c, hn::Sub(z_up, gather(z, node))));
            const Mask back = hn::AndNot(longer, hn::Le(hn::Add(hop, t), zero));
            const Mask root = hn::Or(hn::And(longer, hn::Ge(h, zero)), hn::AndNot(longer, hn::Le(h, zero)));
            const Mask stop = hn::AndNot(done, hn::Or(back, root));
            tp = hn::IfThenElse(stop, t_prev, tp);
            hp = hn::IfThenElse(stop, h_prev, hp);
            tc = hn::IfThenElse(stop, t, tc);
            hc = hn::IfThenElse(stop, h, hc);
            back_at = hn::Or(back_at, hn::And(stop, back));
            done = hn::Or(done, stop);
            if (hn::AllTrue(d, done)) break;
            t_prev = t;
            h_prev = h;
            t = hn::Add(t, step);
            node = hn::Add(node, dir);
        }
        hn::Store(hn::IfThenElse(flat_bed, hop, landing_root(hop, tp, hp, tc, hc, back_at)), d, out);
        uint8_t bits[8] = {};
        hn::StoreMaskBits(d, done, bits);
        for (std::size_t k = 0; k < kLanes && g + k < count; ++k) {
            found[g + k] = (bits[0] >> k) & 1;
            if (found[g + k]) l[lane[k]] = out[k];
        }
    }
}

}  // namespace ripples::splash::landing::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace ripples::splash::landing {

std::size_t near(Isa isa, const Lattice& bed, const double* x_up, const double* l0, const double* cot, double* l,
                 bool* near, std::size_t n) {
#if HWY_TARGETS & HWY_AVX3
    if (isa == Isa::avx512) return N_AVX3::Near(bed, x_up, l0, cot, l, near, n);
#endif
#if HWY_TARGETS & HWY_AVX2
    if (isa == Isa::avx2) return N_AVX2::Near(bed, x_up, l0, cot, l, near, n);
#endif
    (void)isa, (void)bed, (void)x_up, (void)l0, (void)cot, (void)l, (void)near, (void)n;
    return 0;
}

void window(Isa isa, const Lattice& bed, int nodes, const double* x_up, const double* l0, const double* cot,
            double* l, const int* which, bool* found, std::size_t count) {
#if HWY_TARGETS & HWY_AVX3
    if (isa == Isa::avx512) return N_AVX3::Window(bed, nodes, x_up, l0, cot, l, which, found, count);
#endif
#if HWY_TARGETS & HWY_AVX2
    if (isa == Isa::avx2) return N_AVX2::Window(bed, nodes, x_up, l0, cot, l, which, found, count);
#endif
    for (std::size_t g = 0; g < count; ++g) found[g] = false;  // the caller walks every grain
    (void)isa, (void)bed, (void)nodes, (void)x_up, (void)l0, (void)cot, (void)l, (void)which;
}

}  // namespace ripples::splash::landing
#endif
