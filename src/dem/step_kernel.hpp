// The time step's two passes over the awake grains (forces.cpp, integrate.cpp) built for SIMD vectors
// (step_kernel_simd.cpp): eight consecutive grain ids at a time, the awake ones of them
// masked in, each operation of the portable loops applied lane by lane in the same order (no
// FMA), so the same bits. The grains' drag and gravity, the integration and the tests it makes
// run across the eight grains; each grain's contacts run over its list as in contact_kernel.hpp.
// What needs the surface Z(x) (the crossing test and the depth test of the resting rule) is
// left to the portable caller for the few grains that need it ("pending").
// Internal to src/dem.
#pragma once

#include "contact_kernel.hpp"
#include "ripples/dem/wind.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace ripples::dem::kernel {

struct ForcePass {  // compute_forces: the grains, the laws and where the results go
    ContactInputs contacts;
    const double* mass;
    const DragConstants* drag;
    double gravity;                // reduced gravity, g (1 - rho_f / rho_p)
    const double* wind = nullptr;  // the wind column's velocities (null: fluid at rest)
    long wind_cells = 0;
    double wind_dz = 1;
    const double* wind_shift =
        nullptr;  // per grain: subtracted from z for the wind's height (Simulation::refresh_wind_shift)
    double wake_speed2, wake_force;  // the resting rule's wake thresholds (force per unit mass)
    double planes_lo, planes_hi;     // a grain between these may touch across a stress plane
    // The neighbour lists of each block's awake grains end to end (AwakeBlock::entry_begin):
    // partner, owner (lane in the block), position in the owner's list, the pair's dashpot;
    // eight entries of slack at the end.
    const int* entry_partner;
    const std::uint8_t *entry_owner, *entry_position;
    const double* entry_gamma;
    double dt;
    double *fx, *fz, *torque, *drag_sum, *fixed_sum, *resting_sum, *plane_contact;
    std::uint8_t* contacts_out;
    std::uint32_t* wake_mask;
};

// The slab's force pass (slab_kernel_simd.cpp): the plane's inputs and outputs, and the cross-wind
// coordinate, velocity, spins and sums (ForcePass::contacts.spin is the spin about y, as in the plane).
struct SlabForcePass {
    ForcePass plane;
    const double *y, *vy, *spin_x, *spin_z;
    double *fy, *torque_x, *torque_z;
};

// What integrate() found for a grain this step (Simulation::flags_, one byte per grain), for the
// serial bookkeeping pass; the two pending flags are left by the vector pass for its portable
// caller to finish (the tests that need the surface Z(x)).
enum class StepFlag : std::uint8_t {
    crossed = 1,            // crossed the plane crossing_height above the local surface
    near_stress_plane = 2,  // may have crossed a stress plane
    falls_asleep = 4,       // calm long enough (and deep enough) to rest
    upward = 8,             // with crossed: upwards, a lift-off
    pending_crossing = 16,  // near the crossing plane: test with Z(x)
    pending_depth = 32,     // calm long enough: deep enough to rest?
};
constexpr std::uint8_t bit(StepFlag f) { return static_cast<std::uint8_t>(f); }
constexpr bool has(std::uint8_t flags, StepFlag f) { return (flags & bit(f)) != 0; }

struct SlabIntegrate {  // the slab's cross-wind motion and spins about x and z
    double *y, *vy, *spin_x, *spin_z;
    const double *fy, *torque_x, *torque_z, *ref_y;
};

struct IntegratePass {
    const SlabIntegrate* slab = nullptr;  // the slab's, else the plane's motion only
    double *x, *z, *vx, *vz, *spin;
    std::int32_t* image;
    float* calm_time;
    const double *fx, *fz, *torque, *mass, *inertia, *radius, *ref_x, *ref_z;
    const std::uint8_t* contacts;
    double *old_x, *old_z;
    std::uint8_t* flags;
    double dt, length, speed_limit;  // |vx| + |vz| beyond speed_limit is a blow-up
    double band_lo, band_hi;         // the crossing plane lies between these heights
    bool planes;
    double plane_lo, plane_hi;
    bool sleep;
    double sleep_speed2;
    float sleep_time;
    double sleep_depth, deep_below;  // with a depth rule only grains below deep_below may be deep enough
};

struct IntegrateResult {
    double moved = 0;  // largest squared displacement since the lists were built
    long bad = -1;     // the largest id of a grain with a non-finite force or a runaway speed
    int pending = 0;   // grains written to the pending array
};

// Blocks per parallel work item of the vector passes: at most 32, and four items per thread at
// least (small beds).
inline long chunk_size(long blocks, int threads) {
    return std::clamp(blocks / (4L * std::max(threads, 1)), 4L, 32L);
}

// pass(first block, count, overlap) over the blocks in chunks of chunk_size, in parallel when there
// are more than 512 awake grains; returns the largest overlap, starting from `overlap`.
template <class Pass>
double over_block_chunks(const std::vector<AwakeBlock>& blocks, int threads, bool parallel, double overlap,
                         Pass pass) {
    const auto count = static_cast<long>(blocks.size()), chunk = chunk_size(count, threads);
    const long chunks = (count + chunk - 1) / chunk;
// clang-format off
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : overlap) if (parallel)
    // clang-format on
    for (long c = 0; c < chunks; ++c) {
        const long b0 = c * chunk;
        overlap = pass(blocks.data() + b0, std::min(chunk, count - b0), overlap);
    }
    return overlap;
}

// The vector builds of the passes (step_kernel_simd.cpp, Isa as in contact_kernel.hpp); portable: the
// loops of forces.cpp and integrate.cpp.
// Over blocks [0, count): returns the largest overlap (starting from `overlap`).
double forces_simd(Isa isa, const ForcePass& p, const AwakeBlock* blocks, long count, double overlap);
// The slab's (contacts_slab's sums), over blocks [0, count): returns the largest overlap.
double forces_slab_simd(Isa isa, const SlabForcePass& p, const AwakeBlock* blocks, long count,
                        double overlap);
// Over blocks [0, count); pending: room for 8 count grain ids.
IntegrateResult integrate_simd(Isa isa, const IntegratePass& p, const AwakeBlock* blocks, long count,
                               int* pending);

}  // namespace ripples::dem::kernel
