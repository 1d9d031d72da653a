// The force kernel: gravity, drag and contacts on every awake grain (contact_law.hpp), over
// Verlet neighbour lists (all grains within r_i + r_j + skin, resting and fixed ones too),
// rebuilt when some awake grain has moved more than skin/2 since its list was made; then the
// integration. Each grain sums its own contacts (no Newton's-third-law sharing between grains),
// so the loops run in parallel without races and the sums' order does not depend on the threads.
// Both passes have two builds, the same bits: the portable loops here (one grain's contacts in
// contact_kernel.hpp) and, where the CPU has AVX-512 or AVX2, step_kernel_simd.cpp over blocks of
// eight grain ids (the few tests that need the surface Z(x) finish here); the laws in both are
// laws_generic.inc's.
// Each contact is evaluated from both sides so that no pass has to scatter into a partner's
// sums (bench/RESULTS.md has the figures of the alternatives).
#include "contact_kernel.hpp"
#include "step_kernel.hpp"
#include "ripples/dem/contact_law.hpp"
#include "ripples/dem/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ripples::dem {

namespace kernel {
namespace {
std::atomic<Isa> requested_isa{simd_isa_from_string(std::getenv("RIPPLES_DEM_ISA"))};
// Blocks per parallel work item: at most 32, and four items per thread at least (small beds).
long chunk_size(long blocks, int threads) {
    return std::clamp(blocks / (4L * std::max(threads, 1)), 4L, 32L);
}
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

void Simulation::remake_blocks() {
    resting_.blocks.clear();
    for (const int i : resting_.awake) {
        const int first = i & ~7;
        if (resting_.blocks.empty() || resting_.blocks.back().first != first)
            resting_.blocks.push_back({first, 0u});
        resting_.blocks.back().awake |= 1u << (i - first);
    }
    resting_.pending.resize(resting_.blocks.size() * 8);
    resting_.blocks_stale = false;
    lists_.entries_stale = true;
}

void Simulation::lay_out_lists() {
    std::size_t total = 0;
    for (auto& b : resting_.blocks) {
        b.entry_begin = static_cast<std::int32_t>(total);
        for (unsigned bits = b.awake; bits != 0; bits &= bits - 1)
            total += static_cast<std::size_t>(
                lists_.count[static_cast<std::size_t>(b.first + __builtin_ctz(bits))]);
        b.entry_count = static_cast<std::int32_t>(total) - b.entry_begin;
    }
    // Every entry below total is written next; the eight of slack are only read into masked lanes.
    for (auto* v : {&lists_.entry_owner, &lists_.entry_position}) v->resize(total + 8, 0);
    lists_.entry_partner.resize(total + 8, 0);
    lists_.entry_gamma.resize(total + 8, 0.0);
    std::size_t e = 0;
    for (const auto& b : resting_.blocks) {
        for (unsigned bits = b.awake; bits != 0; bits &= bits - 1) {
            const int lane = __builtin_ctz(bits);
            const auto i = static_cast<std::size_t>(b.first + lane);
            for (int n = 0; n < lists_.count[i]; ++n, ++e) {
                lists_.entry_partner[e] = lists_.partner[i * kListCapacity + static_cast<std::size_t>(n)];
                lists_.entry_gamma[e] = lists_.gamma[i * kListCapacity + static_cast<std::size_t>(n)];
                lists_.entry_owner[e] = static_cast<std::uint8_t>(lane);
                lists_.entry_position[e] = static_cast<std::uint8_t>(n);
            }
        }
    }
    lists_.entries_stale = false;
}

void Simulation::build_list(int i) {
    const auto si = static_cast<std::size_t>(i);
    const double xi = g_.x[si], yi = g_.y[si], zi = g_.z[si], ri = g_.radius[si], L = config_.bed.length,
                 half = 0.5 * L;
    const double mi = g_.mass[si], two_zeta_sqrt_k = 2.0 * zeta_ * std::sqrt(stiffness_);
    int* out = &lists_.partner[si * kListCapacity];
    double* out_gamma = &lists_.gamma[si * kListCapacity];
    int count = 0;
    CellGrid::Neighbour nb[9];
    const int nn = cells_.neighbours(cells_.cell_of(xi, zi), nb);
    for (int c = 0; c < nn; ++c) {
        for (int j = cells_.head(nb[c].cell); j >= 0; j = cells_.next(j)) {
            if (j == i) continue;
            const auto sj = static_cast<std::size_t>(j);
            double dx = xi - g_.x[sj];
            if (dx > half)
                dx -= L;
            else if (dx < -half)
                dx += L;
            // (r_i + r_j) + skin: the same sum from either side, so two lists made at once are symmetric.
            const double dz = zi - g_.z[sj], r = (ri + g_.radius[sj]) + lists_.skin;
            double dy = 0;  // the slab: the nearest image in y (contacts_slab also tries the next)
            if (slab_) {
                dy = yi - g_.y[sj];  // both in [0, kSlabWidth)
                if (dy > 0.5 * kSlabWidth)
                    dy -= kSlabWidth;
                else if (dy < -0.5 * kSlabWidth)
                    dy += kSlabWidth;
            }
            if (dx * dx + dz * dz + dy * dy >= r * r) continue;
            if (count == kListCapacity)
                throw std::runtime_error(
                    "dem: more than 24 neighbours within the skin (grains overlapping deeply?)");
            // The pair's dashpot is fixed for the list's life: gamma = 2 zeta sqrt(k m_eff).
            const double meff = g_.motion[sj] == Motion::fixed ? mi : mi * g_.mass[sj] / (mi + g_.mass[sj]);
            out_gamma[count] = two_zeta_sqrt_k * std::sqrt(meff);
            out[count++] = j;
        }
    }
    lists_.count[si] = count;
    lists_.ref_x[si] = xi;
    lists_.ref_y[si] = yi;
    lists_.ref_z[si] = zi;
}

void Simulation::rebuild_lists() {
    for (const int i : resting_.awake) {
        const int c = cells_.cell_of(g_.x[static_cast<std::size_t>(i)], g_.z[static_cast<std::size_t>(i)]);
        if (c != cells_.cell(i)) cells_.move(i, cells_.cell(i), c);
    }
    const auto n_awake = static_cast<long>(resting_.awake.size());
#pragma omp parallel for schedule(static) num_threads(config_.threads) if (n_awake > 512)
    for (long a = 0; a < n_awake; ++a) build_list(resting_.awake[static_cast<std::size_t>(a)]);
    lists_.stale = false;
    lists_.entries_stale = true;
}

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

void Simulation::forces_simd(const kernel::ContactInputs& in, const StressPlaneBand& band) {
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
    const auto blocks = static_cast<long>(resting_.blocks.size()),
               chunk = kernel::chunk_size(blocks, config_.threads);
    const long chunks = (blocks + chunk - 1) / chunk;
    double overlap = max_overlap_;
    const kernel::Isa isa = kernel::step_isa();
// clang-format off
#pragma omp parallel for schedule(static) num_threads(config_.threads) reduction(max : overlap) if (resting_.awake.size() > 512)
    // clang-format on
    for (long c = 0; c < chunks; ++c) {
        const long b0 = c * chunk;
        overlap =
            kernel::forces_simd(isa, p, resting_.blocks.data() + b0, std::min(chunk, blocks - b0), overlap);
    }
    max_overlap_ = overlap;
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
    if (kernel::step_isa() != kernel::Isa::portable && !slab_) {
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
