// What the vector passes of the time step share (step_kernel_simd.cpp for the plane,
// slab_kernel_simd.cpp for the slab), for one Highway target: the lane types, the arithmetic of
// laws_generic.inc for vectors, masked loads and stores of a block's parts, the packing of chosen
// lanes, the periodic wrap, gathers, and the wind and drag of a vector of grains. Included by each
// pass once per target (Highway's per-target include guard below), after step_kernel.hpp.
#if defined(RIPPLES_DEM_SIMD_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RIPPLES_DEM_SIMD_LANES_INL_H_
#undef RIPPLES_DEM_SIMD_LANES_INL_H_
#else
#define RIPPLES_DEM_SIMD_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include <cstdint>

HWY_BEFORE_NAMESPACE();
namespace ripples::dem::kernel::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using DI = hn::RebindToSigned<D>;     // 64-bit lanes: gather indices
using DI32 = hn::Rebind<int32_t, D>;  // grain ids, list positions, wind cells
using DU8 = hn::Rebind<uint8_t, D>;
using DF = hn::Rebind<float, D>;  // the calm times
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using Mask = hn::Mask<D>;
constexpr int kLanes = static_cast<int>(HWY_LANES(double));
constexpr int kParts = 8 / kLanes;  // vectors per block of eight grains

// The arithmetic of laws_generic.inc for this target's vectors of doubles.
struct VectorMath {
    using V = hn::Vec<D>;
    HWY_INLINE static V zero() { return hn::Zero(D()); }
    HWY_INLINE static V set(double c) { return hn::Set(D(), c); }
    HWY_INLINE static V max(V a, V b) { return hn::Max(a, b); }
    HWY_INLINE static V min(V a, V b) { return hn::Min(a, b); }
    HWY_INLINE static V abs(V a) { return hn::Abs(a); }
    HWY_INLINE static V neg(V a) { return hn::Neg(a); }
    HWY_INLINE static V copysign(V magnitude, V sign) { return hn::CopySign(magnitude, sign); }
    HWY_INLINE static V sqrt(V a) { return hn::Sqrt(a); }
    HWY_INLINE static V if_positive(V c, V a, V b) { return hn::IfThenElse(hn::Gt(c, zero()), a, b); }
};
#include "ripples/dem/laws_generic.inc"

HWY_INLINE unsigned mask_bits(Mask m) {
    uint8_t bits[8] = {};
    hn::StoreMaskBits(D(), m, bits);
    return bits[0];
}

// The awake lanes of one part of a block (m, and the same as bits). A part of all-awake lanes lies
// inside the arrays and is read and written whole; any other through fault-free masked loads and
// stores (a block may end past the last grain), which are slow on some CPUs but AVX-512's.
struct Part {
    Mask m;
    bool full;
    uint8_t bits;
};
HWY_INLINE Part block_part(unsigned awake, int part) {
    const unsigned lanes = (1u << kLanes) - 1u, bits = (awake >> (part * kLanes)) & lanes;
    const uint8_t b = static_cast<uint8_t>(bits);
    return {hn::LoadMaskBits(D(), &b), bits == lanes, b};
}
HWY_INLINE Mask lanes_of(D, const Part& q) { return q.m; }
template <class DT>
HWY_INLINE hn::Mask<DT> lanes_of(DT dt, const Part& q) {
    return hn::LoadMaskBits(dt, &q.bits);
}
template <class DT = D>
HWY_INLINE hn::Vec<DT> load(const Part& q, const hn::TFromD<DT>* from, DT dt = DT()) {
    if (HWY_TARGET == HWY_AVX3 || !q.full) return hn::MaskedLoad(lanes_of(dt, q), dt, from);
    return hn::LoadU(dt, from);
}
template <class DT = D>
HWY_INLINE void store(const Part& q, hn::Vec<DT> v, hn::TFromD<DT>* to, DT dt = DT()) {
    if (HWY_TARGET == HWY_AVX3 || !q.full)
        hn::BlendedStore(v, lanes_of(dt, q), dt, to);
    else
        hn::StoreU(v, dt, to);
}
// The lanes of v under m moved to the front (in order) and stored at `to`, with don't-care lanes
// after them; returns their count. AVX-512 has the instruction (its register form: the memory form
// is slow on some CPUs); elsewhere a permutation from a table of every mask's lane order.
template <class T>
struct CompressLanes {
    T lane[1 << kLanes][kLanes];
};
template <class T>
constexpr CompressLanes<T> compress_lanes() {
    CompressLanes<T> t{};
    for (int bits = 0; bits < (1 << kLanes); ++bits) {
        int n = 0;
        for (int lane = 0; lane < kLanes; ++lane)
            if (bits >> lane & 1) t.lane[bits][n++] = static_cast<T>(lane);
        for (int lane = 0; lane < kLanes; ++lane)
            if (!(bits >> lane & 1)) t.lane[bits][n++] = static_cast<T>(lane);
    }
    return t;
}
#if HWY_TARGET != HWY_AVX3
// Internal linkage on purpose: an inline variable would be a weak symbol of every vector object,
// which tests/cli/isa_symbols.sh forbids (the linker could keep another target's copy).
constexpr CompressLanes<int64_t> kOrder64 = compress_lanes<int64_t>();
constexpr CompressLanes<int32_t> kOrder32 = compress_lanes<int32_t>();
#endif
template <class DT>
HWY_INLINE int pack(DT dt, hn::Vec<DT> v, Mask m, hn::TFromD<DT>* to) {
    using T = hn::TFromD<DT>;
    static_assert(sizeof(T) == 8 || sizeof(T) == 4);
#if HWY_TARGET == HWY_AVX3
    if constexpr (sizeof(T) == 8) {
        const V packed{_mm512_maskz_compress_pd(m.raw, hn::BitCast(D(), v).raw)};
        hn::StoreU(hn::BitCast(dt, packed), dt, to);
    } else {
        hn::StoreU(hn::Vec<DT>{_mm256_maskz_compress_epi32(m.raw, v.raw)}, dt, to);
    }
    return __builtin_popcount(m.raw);
#else
    const unsigned bits = mask_bits(m);
    if constexpr (sizeof(T) == 8)
        hn::StoreU(hn::TableLookupLanes(v, hn::SetTableIndices(dt, kOrder64.lane[bits])), dt, to);
    else
        hn::StoreU(hn::TableLookupLanes(v, hn::SetTableIndices(dt, kOrder32.lane[bits])), dt, to);
    return __builtin_popcount(bits);
#endif
}
HWY_INLINE VI index_mask(Mask m, VI v) { return hn::IfThenElseZero(hn::RebindMask(DI(), m), v); }

// dx into (-L/2, L/2] as the scalar `if (dx > half) dx -= L; else if (dx < -half) dx += L;`.
HWY_INLINE V wrap(V dx, V L, V half) {
    const Mask down = hn::Gt(dx, half), up = hn::AndNot(down, hn::Lt(dx, hn::Neg(half)));
    return hn::IfThenElse(down, hn::Sub(dx, L), hn::IfThenElse(up, hn::Add(dx, L), dx));
}

// A block's grain values, lane by lane, and the lookup of entry owners' values in them.
#if HWY_TARGET == HWY_AVX3
using BlockLanes = V;  // the block's eight lanes: one register
HWY_INLINE void set_lanes(BlockLanes& to, int, V v) { to = v; }
HWY_INLINE V by_owner(const BlockLanes& block, VI owner) {
    return hn::TableLookupLanes(block, hn::IndicesFromVec(D(), owner));
}
#else
struct BlockLanes {
    HWY_ALIGN double v[8];
};
HWY_INLINE void set_lanes(BlockLanes& to, int o, V v) { hn::Store(v, D(), to.v + o); }
HWY_INLINE V by_owner(const BlockLanes& block, VI owner) { return hn::GatherIndex(D(), block.v, owner); }
#endif
struct BlockGrains {
    BlockLanes x, z, vx, vz, spin, r;  // spin = r w
};

// base[j] in the lanes of valid, 0 elsewhere (AVX-512 gathers only those lanes).
HWY_INLINE V gather(Mask valid, hn::Vec<DI32> j, const double* base) {
#if HWY_TARGET == HWY_AVX3
    return V{_mm512_mask_i32gather_pd(_mm512_setzero_pd(), valid.raw, j.raw, base, 8)};
#elif HWY_TARGET == HWY_AVX2
    return V{_mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, j.raw, hn::VecFromMask(D(), valid).raw, 8)};
#else
    return hn::IfThenElseZero(valid, hn::GatherIndex(D(), base, index_mask(valid, hn::PromoteTo(DI(), j))));
#endif
}

HWY_INLINE hn::Vec<DI32> load_entries(const uint8_t* v) { return hn::PromoteTo(DI32(), hn::LoadU(DU8(), v)); }

// WindColumn::at for a vector of heights: linear to 0 at the wall below the first cell centre,
// linear between centres, constant above the last.
HWY_INLINE V wind_at(const ForcePass& p, V z, Mask m) {
    const D d;
    const V zero = hn::Zero(d);
    const V s = hn::Sub(hn::Div(z, hn::Set(d, p.wind_dz)), hn::Set(d, 0.5));
    const Mask low = hn::And(m, hn::Le(s, zero));
    const Mask top =
        hn::AndNot(low, hn::And(m, hn::Ge(s, hn::Set(d, static_cast<double>(p.wind_cells - 1)))));
    const Mask mid = hn::AndNot(hn::Or(low, top), m);
    // max(0, u_0 z / (dz/2)) as std::max(0.0, v): the second operand unless the first is greater.
    const V near_wall =
        hn::Max(hn::Mul(hn::Set(d, p.wind[0]), hn::Div(z, hn::Set(d, 0.5 * p.wind_dz))), zero);
    const auto cell = hn::DemoteTo(DI32(), hn::IfThenElseZero(mid, s));  // truncation, as size_t(s)
    const V w = hn::Sub(s, hn::PromoteTo(d, cell));
    const V u0 = gather(mid, cell, p.wind), u1 = gather(mid, hn::Add(cell, hn::Set(DI32(), 1)), p.wind);
    const V u = hn::Add(u0, hn::Mul(w, hn::Sub(u1, u0)));
    return hn::IfThenElse(top, hn::Set(d, p.wind[p.wind_cells - 1]), hn::IfThenElse(low, near_wall, u));
}

// DragConstants {area, root} of the part's grains; 0 in lanes not awake.
HWY_INLINE void drag_constants(const Part& q, const DragConstants* at, V& area, V& root) {
    const D d;
    const double* constants = reinterpret_cast<const double*>(at);
    if (q.full) {
        hn::LoadInterleaved2(d, constants, area, root);
        return;
    }
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX2
    // Each vector of constants holds half the part's grains: a grain's bit spread to its two lanes.
    constexpr unsigned half = kLanes / 2;
    const auto spread = [](unsigned grains) {
        unsigned lanes = 0;
        for (unsigned g = 0; g < half; ++g) lanes |= (grains >> g & 1u) * (3u << (2 * g));
        return static_cast<uint8_t>(lanes);
    };
    const uint8_t lo = spread(q.bits & ((1u << half) - 1u)), hi = spread(q.bits >> half);
    const V a = hn::MaskedLoad(hn::LoadMaskBits(d, &lo), d, constants),
            b = hn::MaskedLoad(hn::LoadMaskBits(d, &hi), d, constants + kLanes);
    area = hn::ConcatEven(d, b, a);
    root = hn::ConcatOdd(d, b, a);
#else
    const VI lane = index_mask(q.m, hn::Add(hn::Iota(DI(), 0), hn::Iota(DI(), 0)));
    area = hn::GatherIndex(d, constants, lane);
    root = hn::GatherIndex(d, constants, hn::Add(lane, hn::Set(DI(), 1)));
#endif
}

}  // namespace ripples::dem::kernel::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // RIPPLES_DEM_SIMD_LANES_INL_H_
