// The force pass of the quasi-3-D slab (the paper's DEM: periodic in y over kSlabWidth = 1 d):
// gravity, drag with the cross-wind velocity, and the contacts of contacts_slab over the same
// Verlet lists as the plane (pairs within r_i + r_j + skin at their nearest image in y). One
// grain's sums in list order, in parallel over grains, so the result does not depend on the threads.
// Two builds, the same bits: the portable loop here and the vector pass of slab_kernel_simd.cpp.
#include "contact_kernel.hpp"
#include "step_kernel.hpp"
#include "ripples/dem/simulation.hpp"

#include <cmath>

namespace ripples::dem {

// One grain: gravity, drag (the fluid moves along x only) and its contacts; returns the largest overlap so
// far.
[[gnu::always_inline]] inline double Simulation::grain_forces_slab(std::size_t si,
                                                                   const kernel::ContactInputs& in,
                                                                   const StressPlaneBand& band,
                                                                   double overlap) {
    const kernel::SlabInputs slab{g_.y.data(), g_.vy.data(), g_.spin_x.data(), g_.spin_z.data()};
    const double gr = config_.conditions.reduced_gravity();
    const double vxi = g_.vx[si], vyi = g_.vy[si], vzi = g_.vz[si], zi = g_.z[si], mi = g_.mass[si];
    kernel::GrainContacts c;
    c.xi = g_.x[si];
    c.zi = zi;
    c.vxi = vxi;
    c.vzi = vzi;
    c.ri = g_.radius[si];
    c.sums.fz = -mi * gr;
    c.sums.overlap = overlap;
    kernel::SlabGrain sg;
    sg.yi = g_.y[si];
    sg.vyi = vyi;
    sg.wi[0] = g_.spin_x[si];
    sg.wi[1] = -g_.spin[si];
    sg.wi[2] = g_.spin_z[si];
    const double rx = (config_.wind ? wind_.at(zi - coupling_.shift[si]) : 0.0) - vxi, ry = -vyi, rz = -vzi;
    const double cd = drag_from_constants(drag_[si], std::sqrt(rx * rx + ry * ry + rz * rz));
    c.sums.fx += cd * rx;
    sg.fy += cd * ry;
    c.sums.fz += cd * rz;
    coupling_.drag_sum[si] += cd * rx;
    c.wake_force = config_.sleep.wake_force * gr * mi;
    const std::size_t planes = band.count;
    c.near_planes = planes && zi > band.lo && zi < band.hi;
    for (std::size_t p = 0; p < planes; ++p) c.carried[p] = 0.0;
    kernel::contacts_slab(in, slab, &lists_.partner[si * kListCapacity], &lists_.gamma[si * kListCapacity],
                          lists_.count[si], c, sg);
    if (c.near_planes)
        for (std::size_t p = 0; p < planes; ++p) plane_contact_[si * planes + p] += c.carried[p] * dt_;
    fx_[si] = c.sums.fx;
    fy_[si] = sg.fy;
    fz_[si] = c.sums.fz;
    torque_[si] = c.sums.torque;
    torque_x_[si] = sg.torque_x;
    torque_z_[si] = sg.torque_z;
    coupling_.fixed_sum[si] += c.sums.fixed_x * dt_;
    coupling_.resting_sum[si] += c.sums.resting_x * dt_;
    contacts_[si] = static_cast<std::uint8_t>(c.sums.contacts > 255 ? 255 : c.sums.contacts);
    resting_.wake_mask[si] = 0;  // nothing rests in the slab
    return c.sums.overlap;
}

void Simulation::forces_slab_simd(const kernel::ContactInputs& in, const StressPlaneBand& band) {
    const kernel::SlabForcePass p{force_pass(in, band), g_.y.data(), g_.vy.data(),     g_.spin_x.data(),
                                  g_.spin_z.data(),     fy_.data(),  torque_x_.data(), torque_z_.data()};
    const kernel::Isa isa = kernel::step_isa();
    max_overlap_ =
        kernel::over_block_chunks(resting_.blocks, config_.threads, resting_.awake.size() > 512, max_overlap_,
                                  [&](const AwakeBlock* first, long count, double overlap) {
                                      return kernel::forces_slab_simd(isa, p, first, count, overlap);
                                  });
}

void Simulation::compute_forces_slab() {
    const StressPlaneBand band = stress_plane_band();
    const kernel::ContactInputs in = contact_inputs(band);
    if (kernel::step_isa() != kernel::Isa::portable) {
        forces_slab_simd(in, band);
        return;
    }
    const auto n_awake = static_cast<long>(resting_.awake.size());
    double overlap = max_overlap_;
// clang-format off
#pragma omp parallel for schedule(static) num_threads(config_.threads) reduction(max : overlap) if (n_awake > 512)
    // clang-format on
    for (long a = 0; a < n_awake; ++a)
        overlap = grain_forces_slab(static_cast<std::size_t>(resting_.awake[static_cast<std::size_t>(a)]), in,
                                    band, overlap);
    max_overlap_ = overlap;
}

}  // namespace ripples::dem
