// The force kernel: gravity, drag and contacts on every awake grain (contact_law.hpp), over
// Verlet neighbour lists (neighbour_lists.cpp); the integration follows (integrate.cpp). Each grain
// sums its own contacts (no Newton's-third-law sharing between grains), so the loops run in
// parallel without races and the sums' order does not depend on the threads. Both passes have two
// builds, the same bits: the portable loops (here, one grain's contacts in contact_kernel.hpp; and
// integrate.cpp) and, where the CPU has AVX-512 or AVX2, step_kernel_simd.cpp over blocks of eight
// grain ids (the few tests that need the surface Z(x) finish in integrate.cpp); the laws in both
// are laws_generic.inc's.
// Each contact is evaluated from both sides so that no pass has to scatter into a partner's
// sums (bench/RESULTS.md has the figures of the alternatives). The build both passes run is chosen
// here: the widest the CPU has, capped by RIPPLES_DEM_ISA or Simulation::request_step_isa.
#include "contact_kernel.hpp"
#include "step_kernel.hpp"
#include "ripples/dem/contact_law.hpp"
#include "ripples/dem/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <string>

namespace ripples::dem {

namespace kernel {
namespace {
std::atomic<Isa> requested_isa{simd_isa_from_string(std::getenv("RIPPLES_DEM_ISA"))};
}  // namespace

void request_isa(Isa widest) { requested_isa = widest; }

Isa step_isa() {
    static const Isa cpu = widest_simd_isa();
    return std::min(cpu, requested_isa.load());
}
}  // namespace kernel

const char* Simulation::step_isa() { return to_string(kernel::step_isa()); }
bool Simulation::request_step_isa(const std::string& widest) {
    if (widest != "portable" && widest != "avx2" && widest != "avx512") return false;
    kernel::request_isa(simd_isa_from_string(widest.c_str()));
    return step_isa() == widest;
}
void Simulation::use_portable_contacts(bool portable) { request_step_isa(portable ? "portable" : "avx512"); }

Simulation::StressPlaneBand Simulation::stress_plane_band() const {
    StressPlaneBand b;
    b.count = config_.stress_planes.size();
    for (std::size_t p = 0; p < b.count; ++p) b.z[p] = surface_.mean() + config_.stress_planes[p];
    const double reach = 2.0 * max_radius_;
    if (b.count) {
        b.lo = b.z[0] - reach;
        b.hi = b.z[b.count - 1] + reach;
    }
    return b;
}

// What every contact pass reads: the grains' state, the contact law, the period and the stress planes.
kernel::ContactInputs Simulation::contact_inputs(const StressPlaneBand& band) const {
    return {g_.x.data(),
            g_.z.data(),
            g_.vx.data(),
            g_.vz.data(),
            g_.spin.data(),
            g_.radius.data(),
            g_.motion.data(),
            stiffness_,
            config_.contact.friction,
            config_.bed.length,
            0.5 * config_.bed.length,
            band.count,
            band.z};
}

void Simulation::compute_forces() {
    if (lists_.stale) rebuild_lists();
    if (slab_) {
        compute_forces_slab();
        return;
    }
    // Stress planes (heights fixed for this step): a contact straddling one carries x-momentum down
    // through it, F_x on the lower grain from the upper; counted by the lower grain when it is
    // integrated, else by the upper one (under --sleep, contacts between two resting grains are
    // not evaluated and carry nothing).
    const StressPlaneBand band = stress_plane_band();
    const kernel::ContactInputs in = contact_inputs(band);
    if (kernel::step_isa() != kernel::Isa::portable)
        forces_simd(in, band);
    else
        forces_portable(in, band);
}

// The vector passes' inputs and outputs (plane and slab); the blocks and their lists laid out first.
kernel::ForcePass Simulation::force_pass(const kernel::ContactInputs& in, const StressPlaneBand& band) {
    if (resting_.blocks_stale) remake_blocks();
    if (lists_.entries_stale) lay_out_lists();
    kernel::ForcePass p{};
    p.contacts = in;
    p.mass = g_.mass.data();
    p.drag = drag_.data();
    p.gravity = config_.conditions.reduced_gravity();
    if (config_.wind) {
        p.wind = wind_.velocity().data();
        p.wind_cells = static_cast<long>(wind_.cells());
        p.wind_dz = wind_.dz();
        p.wind_shift = coupling_.shift.data();
    }
    p.wake_speed2 = config_.sleep.wake_speed * config_.sleep.wake_speed;
    p.wake_force = config_.sleep.wake_force * p.gravity;
    p.planes_lo = band.lo;
    p.planes_hi = band.hi;
    p.entry_partner = lists_.entry_partner.data();
    p.entry_owner = lists_.entry_owner.data();
    p.entry_position = lists_.entry_position.data();
    p.entry_gamma = lists_.entry_gamma.data();
    p.dt = dt_;
    p.fx = fx_.data();
    p.fz = fz_.data();
    p.torque = torque_.data();
    p.drag_sum = coupling_.drag_sum.data();
    p.fixed_sum = coupling_.fixed_sum.data();
    p.resting_sum = coupling_.resting_sum.data();
    p.plane_contact = plane_contact_.data();
    p.contacts_out = contacts_.data();
    p.wake_mask = resting_.wake_mask.data();
    return p;
}

void Simulation::forces_simd(const kernel::ContactInputs& in, const StressPlaneBand& band) {
    const kernel::ForcePass p = force_pass(in, band);
    const kernel::Isa isa = kernel::step_isa();
    max_overlap_ =
        kernel::over_block_chunks(resting_.blocks, config_.threads, resting_.awake.size() > 512, max_overlap_,
                                  [&](const AwakeBlock* first, long count, double overlap) {
                                      return kernel::forces_simd(isa, p, first, count, overlap);
                                  });
}

// Gravity, drag (without wind the fluid is at rest) and the contacts of one grain; returns the
// largest overlap so far.
[[gnu::always_inline]] inline double Simulation::grain_forces(std::size_t i, const kernel::ContactInputs& in,
                                                              const StressPlaneBand& band, double overlap) {
    const double gr = config_.conditions.reduced_gravity();
    const double vxi = g_.vx[i], vzi = g_.vz[i], zi = g_.z[i], mi = g_.mass[i];
    kernel::GrainContacts c;
    c.xi = g_.x[i];
    c.zi = zi;
    c.vxi = vxi;
    c.vzi = vzi;
    c.spin_i = g_.radius[i] * g_.spin[i];
    c.ri = g_.radius[i];
    c.sums.fz = -mi * gr;
    c.sums.overlap = overlap;
    const double rx = (config_.wind ? wind_.at(zi - coupling_.shift[i]) : 0.0) - vxi, rz = -vzi;
    const double cd = drag_from_constants(drag_[i], std::sqrt(rx * rx + rz * rz));
    c.sums.fx += cd * rx;
    c.sums.fz += cd * rz;
    coupling_.drag_sum[i] += cd * rx;
    c.fast = vxi * vxi + vzi * vzi > config_.sleep.wake_speed * config_.sleep.wake_speed;
    c.wake_force = config_.sleep.wake_force * gr * mi;
    const std::size_t planes = band.count;
    c.near_planes = planes && zi > band.lo && zi < band.hi;
    for (std::size_t p = 0; p < planes; ++p) c.carried[p] = 0.0;
    kernel::contacts_portable(in, &lists_.partner[i * kListCapacity], &lists_.gamma[i * kListCapacity],
                              lists_.count[i], c);
    if (c.near_planes)
        for (std::size_t p = 0; p < planes; ++p) plane_contact_[i * planes + p] += c.carried[p] * dt_;
    fx_[i] = c.sums.fx;
    fz_[i] = c.sums.fz;
    torque_[i] = c.sums.torque;
    coupling_.fixed_sum[i] += c.sums.fixed_x * dt_;
    coupling_.resting_sum[i] += c.sums.resting_x * dt_;
    contacts_[i] = static_cast<std::uint8_t>(c.sums.contacts > 255 ? 255 : c.sums.contacts);
    resting_.wake_mask[i] = c.sums.wakes;
    return c.sums.overlap;
}

void Simulation::forces_portable(const kernel::ContactInputs& in, const StressPlaneBand& band) {
    const auto n_awake = static_cast<long>(resting_.awake.size());
    double overlap = max_overlap_;
// clang-format off
#pragma omp parallel for schedule(static) num_threads(config_.threads) reduction(max : overlap) if (n_awake > 512)
    // clang-format on
    for (long a = 0; a < n_awake; ++a)
        overlap = grain_forces(static_cast<std::size_t>(resting_.awake[static_cast<std::size_t>(a)]), in,
                               band, overlap);
    max_overlap_ = overlap;
}

}  // namespace ripples::dem
