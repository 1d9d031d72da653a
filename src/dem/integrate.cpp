// The integration pass: symplectic Euler (laws_generic.inc) for every awake grain, and each grain's
// flags (a crossing of the plane h above the surface, nearness to a stress plane, falling asleep)
// that the serial bookkeeping (simulation.cpp) records; portable loops here, the vector build in
// step_kernel_simd.cpp (the same bits; the slab's cross-wind motion too).
#include "step_kernel.hpp"
#include "ripples/dem/laws.hpp"
#include "ripples/dem/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ripples::dem {

// What every grain's integration step compares against, fixed for the step.
struct Simulation::StepBounds {
    double dt, L, half;
    double h, lo, hi;           // crossing plane h above the surface; the band any crossing lies in
    bool planes;                // stress planes asked for ...
    double plane_lo, plane_hi;  // ... and the band a grain near one lies in
    bool sleep;
    double sleep_speed2, sleep_depth;
    float sleep_time;
};

Simulation::StepBounds Simulation::step_bounds() const {
    StepBounds b{};
    b.dt = dt_;
    b.L = config_.bed.length;
    b.half = 0.5 * b.L;
    b.h = config_.crossing_height;
    b.lo = surface_.lowest() + b.h;
    b.hi = surface_.highest() + b.h;
    b.planes = !config_.stress_planes.empty();
    b.plane_lo = surface_.mean() + (b.planes ? config_.stress_planes.front() : 0.0);
    b.plane_hi = surface_.mean() + (b.planes ? config_.stress_planes.back() : 0.0);
    b.sleep = config_.sleep.enabled;
    b.sleep_speed2 = config_.sleep.sleep_speed * config_.sleep.sleep_speed;
    b.sleep_depth = config_.sleep.sleep_depth;
    b.sleep_time = static_cast<float>(config_.sleep.sleep_time);
    return b;
}

// The slab's cross-wind motion and the spins about x and z (sphere: one moment of inertia);
// returns the y displacement since the list was built.
[[gnu::always_inline]] inline double Simulation::integrate_cross_wind(std::size_t i, const StepBounds& b,
                                                                      long& bad) {
    const double dt = b.dt;
    if (!std::isfinite(fy_[i] + torque_x_[i] + torque_z_[i])) bad = static_cast<long>(i);
    const double vy = kicked(g_.vy[i], fy_[i], g_.mass[i], dt);
    g_.vy[i] = vy;
    g_.spin_x[i] = kicked(g_.spin_x[i], torque_x_[i], g_.inertia[i], dt);
    g_.spin_z[i] = kicked(g_.spin_z[i], torque_z_[i], g_.inertia[i], dt);
    double y = drifted(g_.y[i], vy, dt);
    y -= kSlabWidth * std::floor(y / kSlabWidth);
    if (!(y < kSlabWidth)) y = 0;  // floor of a tiny negative y rounds up to the period
    g_.y[i] = y;
    if (!(std::abs(vy) < 0.25 * b.L / dt)) bad = static_cast<long>(i);
    double dy = y - lists_.ref_y[i];
    dy -= kSlabWidth * std::round(dy / kSlabWidth);
    return dy;
}

// Flags (kernel::StepFlag) for the serial pass, which records in grain order. The tests run here,
// in parallel, so that the serial pass only visits the few grains that crossed.
[[gnu::always_inline]] inline std::uint8_t Simulation::step_flags(std::size_t i, double x0, double z0,
                                                                  double vx, double vz, double w,
                                                                  const StepBounds& b) {
    const double x = g_.x[i], z = g_.z[i];
    std::uint8_t f = 0;
    const double zl = z0 < z ? z0 : z, zh = z0 < z ? z : z0;
    if (zh > b.lo && zl < b.hi) {  // near the crossing plane: did it cross, from its own motion?
        const bool above_before = z0 > surface_.at(x0) + b.h, above_now = z > surface_.at(x) + b.h;
        if (above_before != above_now)
            f |= kernel::bit(kernel::StepFlag::crossed) |
                 (above_now ? kernel::bit(kernel::StepFlag::upward) : 0);
    }
    if (b.planes && zh > b.plane_lo && zl < b.plane_hi) f |= kernel::bit(kernel::StepFlag::near_stress_plane);
    if (b.sleep) {
        const double rw = g_.radius[i] * w;
        if (contacts_[i] >= 1 && vx * vx + vz * vz + rw * rw < b.sleep_speed2) {
            g_.calm_time[i] += static_cast<float>(b.dt);
            if (g_.calm_time[i] >= b.sleep_time && (b.sleep_depth <= 0 || surface_.at(x) - z > b.sleep_depth))
                f |= kernel::bit(kernel::StepFlag::falls_asleep);
        } else {
            g_.calm_time[i] = 0;
        }
    }
    return f;
}

// Symplectic Euler for one grain; its squared displacement since its list was built goes into moved.
[[gnu::always_inline]] inline void Simulation::integrate_grain(std::size_t i, const StepBounds& b,
                                                               double& moved, long& bad) {
    const double dt = b.dt, L = b.L;
    const double x0 = g_.x[i], z0 = g_.z[i];
    if (!std::isfinite(fx_[i] + fz_[i] + torque_[i]) || std::abs(fx_[i]) + std::abs(fz_[i]) > 1e12)
        bad = static_cast<long>(i);
    old_x_[i] = x0;
    old_z_[i] = z0;
    const double vx = kicked(g_.vx[i], fx_[i], g_.mass[i], dt), vz = kicked(g_.vz[i], fz_[i], g_.mass[i], dt);
    const double w = kicked(g_.spin[i], torque_[i], g_.inertia[i], dt);
    g_.vx[i] = vx;
    g_.vz[i] = vz;
    g_.spin[i] = w;
    double x = drifted(x0, vx, dt);
    if (!(std::abs(vx) + std::abs(vz) < 0.25 * L / dt)) bad = static_cast<long>(i);
    if (x >= L) {
        x -= L;
        ++g_.image[i];
    }
    if (x < 0) {
        x += L;
        --g_.image[i];
    }
    const double z = drifted(z0, vz, dt);
    g_.x[i] = x;
    g_.z[i] = z;
    double dx = x - lists_.ref_x[i];
    if (dx > b.half)
        dx -= L;
    else if (dx < -b.half)
        dx += L;
    const double dy = slab_ ? integrate_cross_wind(i, b, bad) : 0.0;
    const double dz = z - lists_.ref_z[i], d2 = dx * dx + dz * dz + dy * dy;
    if (d2 > moved) moved = d2;
    flags_[i] = step_flags(i, x0, z0, vx, vz, w, b);
}

void Simulation::integrate() {
    const StepBounds b = step_bounds();
    double moved = 0;
    long bad = -1;
    if (kernel::step_isa() != kernel::Isa::portable) {
        integrate_simd(b, moved, bad);
    } else {
        const auto n_awake = static_cast<long>(resting_.awake.size());
// clang-format off
#pragma omp parallel for schedule(static) num_threads(config_.threads) reduction(max : moved, bad) if (n_awake > 512)
        // clang-format on
        for (long a = 0; a < n_awake; ++a)
            integrate_grain(static_cast<std::size_t>(resting_.awake[static_cast<std::size_t>(a)]), b, moved,
                            bad);
    }
    if (moved > 0.25 * lists_.skin * lists_.skin) lists_.stale = true;
    if (bad >= 0) {
        const auto i = static_cast<std::size_t>(bad);
        throw std::runtime_error("dem: non-finite force on grain " + std::to_string(bad) +
                                 " at t = " + std::to_string(time_) + " (x = " + std::to_string(g_.x[i]) +
                                 ", z = " + std::to_string(g_.z[i]) + ", v = " + std::to_string(g_.vx[i]) +
                                 ", " + std::to_string(g_.vz[i]) + ", f = " + std::to_string(fx_[i]) + ", " +
                                 std::to_string(fz_[i]) + ")");
    }
}

void Simulation::integrate_simd(const StepBounds& b, double& moved, long& bad) {
    if (resting_.blocks_stale) remake_blocks();
    kernel::IntegratePass p{};
    const kernel::SlabIntegrate slab{g_.y.data(), g_.vy.data(),     g_.spin_x.data(), g_.spin_z.data(),
                                     fy_.data(),  torque_x_.data(), torque_z_.data(), lists_.ref_y.data()};
    if (slab_) p.slab = &slab;
    p.x = g_.x.data();
    p.z = g_.z.data();
    p.vx = g_.vx.data();
    p.vz = g_.vz.data();
    p.spin = g_.spin.data();
    p.image = g_.image.data();
    p.calm_time = g_.calm_time.data();
    p.fx = fx_.data();
    p.fz = fz_.data();
    p.torque = torque_.data();
    p.mass = g_.mass.data();
    p.inertia = g_.inertia.data();
    p.radius = g_.radius.data();
    p.ref_x = lists_.ref_x.data();
    p.ref_z = lists_.ref_z.data();
    p.contacts = contacts_.data();
    p.old_x = old_x_.data();
    p.old_z = old_z_.data();
    p.flags = flags_.data();
    p.dt = b.dt;
    p.length = b.L;
    p.speed_limit = 0.25 * b.L / b.dt;
    p.band_lo = b.lo;
    p.band_hi = b.hi;
    p.planes = b.planes;
    p.plane_lo = b.plane_lo;
    p.plane_hi = b.plane_hi;
    p.sleep = b.sleep;
    p.sleep_speed2 = b.sleep_speed2;
    p.sleep_time = b.sleep_time;
    p.sleep_depth = b.sleep_depth;
    // surface_.at(x) <= highest() up to rounding: only grains below this can be deeper than sleep_depth.
    p.deep_below = surface_.highest() - b.sleep_depth + 1e-9;
    const auto blocks = static_cast<long>(resting_.blocks.size()),
               chunk = kernel::chunk_size(blocks, config_.threads);
    const long chunks = (blocks + chunk - 1) / chunk;
    double m = moved;
    long worst = bad;
    const kernel::Isa isa = kernel::step_isa();
// clang-format off
#pragma omp parallel for schedule(static) num_threads(config_.threads) reduction(max : m, worst) if (resting_.awake.size() > 512)
    // clang-format on
    for (long c = 0; c < chunks; ++c) {
        const long b0 = c * chunk;
        int* pending = resting_.pending.data() + b0 * 8;
        const kernel::IntegrateResult r = kernel::integrate_simd(isa, p, resting_.blocks.data() + b0,
                                                                 std::min(chunk, blocks - b0), pending);
        m = std::max(m, r.moved);
        worst = std::max(worst, r.bad);
        for (int n = 0; n < r.pending; ++n) finish_pending(static_cast<std::size_t>(pending[n]), b);
    }
    moved = m;
    bad = worst;
}

// The tests the vector pass leaves to the portable code: they need the surface Z(x).
void Simulation::finish_pending(std::size_t i, const StepBounds& b) {
    std::uint8_t f = flags_[i];
    const double x = g_.x[i], z = g_.z[i];
    if (kernel::has(f, kernel::StepFlag::pending_crossing)) {
        const bool above_before = old_z_[i] > surface_.at(old_x_[i]) + b.h,
                   above_now = z > surface_.at(x) + b.h;
        if (above_before != above_now)
            f |= kernel::bit(kernel::StepFlag::crossed) |
                 (above_now ? kernel::bit(kernel::StepFlag::upward) : 0);
    }
    if (kernel::has(f, kernel::StepFlag::pending_depth) && surface_.at(x) - z > b.sleep_depth)
        f |= kernel::bit(kernel::StepFlag::falls_asleep);
    flags_[i] =
        f & ~(kernel::bit(kernel::StepFlag::pending_crossing) | kernel::bit(kernel::StepFlag::pending_depth));
}

}  // namespace ripples::dem
