#include "ripples/dem/simulation.hpp"

#include "step_kernel.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ripples::dem {
double SimulationConfig::stiffness() const {
    return contact.stiffness > 0 ? contact.stiffness
                                 : stiffness_for_overlap(reference_impact_speed(conditions), max_overlap);
}

double SimulationConfig::step_length() const {
    if (time_step > 0) return time_step;
    ContactLaw law = contact;
    law.stiffness = stiffness();
    // The shortest contact: two of the smallest grains.
    const double m = std::numbers::pi / 6.0 * std::pow(1.0 - bed.polydispersity, 3);
    return law.contact_time(0.5 * m) / 20.0;
}

namespace {

void check_resting(const SleepRule& sleep) {
    if (!(sleep.sleep_speed >= 0 && sleep.sleep_speed < 10))
        io::reject("sleep-speed", sleep.sleep_speed, "in [0, 10) sqrt(g d)");
    if (!(sleep.sleep_time > 0 && sleep.sleep_time <= 100))
        io::reject("sleep-time", sleep.sleep_time, "in (0, 100] sqrt(d/g)");
    if (!(sleep.wake_speed >= sleep.sleep_speed && sleep.wake_speed < 10))
        io::reject("wake-speed", sleep.wake_speed, "in [sleep-speed, 10) sqrt(g d)");
    if (!(sleep.wake_force > 0 && sleep.wake_force <= 1e6))
        io::reject("wake-force", sleep.wake_force, "in (0, 1e6] weights");
    if (!(sleep.wake_drag > 0 && sleep.wake_drag <= 1e3))
        io::reject("wake-drag", sleep.wake_drag, "in (0, 1e3] weights");
    if (!(sleep.wake_depth >= 0 && sleep.wake_depth <= 1e3))
        io::reject("wake-depth", sleep.wake_depth, "in [0, 1e3] d (0 = no limit)");
    if (!(sleep.sleep_depth >= 0 && sleep.sleep_depth <= 1e3))
        io::reject("sleep-depth", sleep.sleep_depth, "in [0, 1e3] d (0 = any depth)");
}

void check_planes(const std::vector<double>& stress_planes) {
    if (stress_planes.size() > kMaxStressPlanes)
        io::reject("stress-planes", static_cast<double>(stress_planes.size()), "at most 16 planes");
    for (std::size_t p = 0; p < stress_planes.size(); ++p) {
        if (!(stress_planes[p] > 0 && stress_planes[p] <= 1e4))
            io::reject("stress-planes", stress_planes[p], "in (0, 1e4] d above the surface");
        if (p > 0 && !(stress_planes[p] > stress_planes[p - 1]))
            io::reject("stress-planes", stress_planes[p], "increasing");
    }
}

}  // namespace

void SimulationConfig::validate() const {
    conditions.validate();
    contact.validate();
    bed.validate();
    if (!(max_overlap > 0 && max_overlap <= 0.2)) io::reject("max-overlap", max_overlap, "in (0, 0.2] d");
    if (!(time_step >= 0 && time_step < 0.1))
        io::reject("dt", time_step, "in [0, 0.1) sqrt(d/g) (0 = automatic)");
    if (!(wind_height >= 0)) io::reject("wind-height", wind_height, ">= 0 d (0 = automatic)");
    if (!(wind_dz > 0 && wind_dz <= 2)) io::reject("wind-dz", wind_dz, "in (0, 2] d");
    if (!(wind_start > 0 && wind_start <= 1))
        io::reject("wind-start", wind_start, "in (0, 1] (fraction of u*)");
    if (!(wind_interval > 0 && wind_interval <= 1))
        io::reject("wind-interval", wind_interval, "in (0, 1] sqrt(d/g)");
    if (!(surface_bin >= 2 && surface_bin <= bed.length))
        io::reject("surface-bin", surface_bin, "in [2 d, length]");
    if (!(launch_spacing >= 0)) io::reject("launch-spacing", launch_spacing, ">= 0 d");
    if (!(threads >= 1 && threads <= 256)) io::reject("threads", threads, "in [1, 256]");
    check_resting(sleep);
    if (bed.geometry == Geometry::slab && sleep.enabled)
        throw InputError(
            "sleep",
            "--sleep is for the plane geometry (--geometry plane): in the slab every grain is integrated");
    check_planes(stress_planes);
    if (!(wind_height <= 1e4)) io::reject("wind-height", wind_height, "at most 1e4 d");
    check_derived();
}

// Derived quantities: the stiffness, the time step and the grains' drag response must be finite
// and the explicit integration stable, whatever combination of inputs produced them.
void SimulationConfig::check_derived() const {
    const double k = stiffness(), dt = step_length();
    if (!(std::isfinite(k) && k > 0 && k <= 1e12))
        io::reject(
            "stiffness", k,
            "a finite stiffness in (0, 1e12] rho_p d^2 g (from --stiffness, or the automatic rule from u*)");
    if (!(dt > 1e-9 && dt <= 0.1))
        io::reject("dt", dt,
                   "in (1e-9, 0.1] sqrt(d/g): the contact time is set by the stiffness (k_n = " +
                       io::show_number(k) + ")");
    // Drag relaxation time of the smallest grain at rest, (rho_p/rho_f) D^2 / (18 nu): the drag is
    // explicit in the grains' step, stable while it is longer than two steps.
    const double small = 1.0 - bed.polydispersity;
    const double relaxation = conditions.density_ratio * small * small / (18.0 * conditions.viscosity());
    if (wind && !(relaxation > 2 * dt))
        throw InputError("planet.galileo", "planet.galileo = " + io::show_number(conditions.galileo) +
                                               ": the Stokes drag relaxation time " +
                                               io::show_number(relaxation) +
                                               " sqrt(d/g) is shorter than two time steps (" +
                                               io::show_number(2 * dt) + "); raise galileo or density_ratio");
    if (time_step > 0) {
        ContactLaw law = contact;
        law.stiffness = stiffness();
        const double m = std::numbers::pi / 6.0 * std::pow(1.0 - bed.polydispersity, 3);
        if (time_step > law.contact_time(0.5 * m) / 8.0)
            throw InputError("dt", "dt = " + io::show_number(time_step) +
                                       ": must be at most 1/8 of the contact time (" +
                                       io::format_number(law.contact_time(0.5 * m)) + " sqrt(d/g))");
    }
}

Simulation::Simulation(const SimulationConfig& config) : Simulation(config, make_bed(config.bed)) {}

Simulation::Simulation(const SimulationConfig& config, Grains grains)
    : config_(config), g_(std::move(grains)) {
    config_.validate();
    initialise();
}

void Simulation::initialise() {
    slab_ = config_.bed.geometry == Geometry::slab;
    stiffness_ = config_.stiffness();
    dt_ = config_.step_length();
    ContactLaw law = config_.contact;
    law.stiffness = stiffness_;
    zeta_ = law.damping_ratio();
    const std::size_t n = g_.size();
    allocate_work_arrays();
    double top = 0, r_max = 0.5;
    for (std::size_t i = 0; i < n; ++i) {
        top = std::max(top, g_.z[i]);
        r_max = std::max(r_max, g_.radius[i]);
    }
    // Cells wide enough for every pair within the skin, even from an awake grain's cell entry
    // that is up to skin/2 out of date.
    max_radius_ = r_max;
    cells_ = CellGrid(config_.bed.length, top + 40.0, 2.0 * r_max + 1.5 * lists_.skin, n);
    for (std::size_t i = 0; i < n; ++i) cells_.insert(static_cast<int>(i), cells_.cell_of(g_.x[i], g_.z[i]));
    const double height =
        config_.wind_height > 0 ? config_.wind_height : (config_.conditions.galileo < 5 ? 300.0 : 100.0);
    wind_ = WindColumn(config_.conditions, height, config_.wind_dz, config_.wind_closure);
    for (auto* v : {&coupling_.fluid_force, &coupling_.phi, &coupling_.resting_beta})
        v->assign(wind_.cells(), 0.0);
    surface_ = Surface(config_.bed.length, config_.surface_bin);
    packing_ = Surface::measure_packing(g_, config_.bed.length);
    surface_.set_flat(top);  // first pass counts every grain as resting
    surface_.update(g_, packing_);
    wind_every_ =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(config_.wind_interval / dt_)));
    next_wind_ = wind_every_;
    surface_every_ =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(config_.surface_interval / dt_)));
    plane_momentum_.assign(config_.stress_planes.size(), 0.0);
    rebuild_awake();
}

void Simulation::allocate_work_arrays() {
    const std::size_t n = g_.size();
    for (auto* v : {&fx_, &fz_, &torque_, &coupling_.drag_sum, &coupling_.fixed_sum, &coupling_.resting_sum,
                    &old_x_, &old_z_, &lists_.ref_x, &lists_.ref_z, &fy_, &torque_x_, &torque_z_,
                    &lists_.ref_y, &coupling_.shift})
        v->assign(n, 0.0);
    contacts_.assign(n, 0);
    flags_.assign(n, 0);
    resting_.wake_mask.assign(n, 0);
    lists_.partner.assign(n * kListCapacity, -1);
    lists_.gamma.assign(n * kListCapacity, 0.0);
    lists_.count.assign(n, 0);
    plane_contact_.assign(n * config_.stress_planes.size(), 0.0);
    lists_.stale = true;
    prepare_drag();
}

void Simulation::prepare_drag() {
    drag_.resize(g_.size());
    const double rho_f = config_.conditions.fluid_density(), nu = config_.conditions.viscosity();
    for (std::size_t i = 0; i < g_.size(); ++i) drag_[i] = drag_constants(rho_f, nu, 2.0 * g_.radius[i]);
}

void Simulation::rebuild_awake() {
    resting_.awake.clear();
    for (std::size_t i = 0; i < g_.size(); ++i)
        if (g_.motion[i] == Motion::awake) resting_.awake.push_back(static_cast<int>(i));
    lists_.stale = true;
    resting_.blocks_stale = true;
}

void Simulation::wake(int j) {
    const auto sj = static_cast<std::size_t>(j);
    g_.motion[sj] = Motion::awake;
    g_.calm_time[sj] = 0;
    build_list(j);  // its cell is current: it has not moved since it fell asleep
    lists_.entries_stale = true;
    resting_.woken.push_back(j);
}

void Simulation::fall_asleep(int i) {
    const auto si = static_cast<std::size_t>(i);
    if (config_.wind)
        spread_over_column(coupling_.fluid_force, g_.z[si] - coupling_.shift[si], g_.radius[si], coupling_.drag_sum[si],
                wind_.dz());
    coupling_.drag_sum[si] = 0;
    coupling_.budget.slept += g_.mass[si] * g_.vx[si];
    g_.vx[si] = g_.vz[si] = g_.spin[si] = 0;
    g_.motion[si] = Motion::asleep;
    const int c = cells_.cell_of(g_.x[si], g_.z[si]);
    if (c != cells_.cell(i)) cells_.move(i, cells_.cell(i), c);
    resting_.slept_any = true;
}

// The awake list after wake()/fall_asleep(): sorted by id, so loops run in a fixed order.
void Simulation::merge_awake() {
    if (resting_.slept_any || !resting_.woken.empty()) resting_.blocks_stale = true;
    if (resting_.slept_any)
        std::erase_if(resting_.awake,
                      [this](int i) { return g_.motion[static_cast<std::size_t>(i)] != Motion::awake; });
    if (!resting_.woken.empty()) {
        std::sort(resting_.woken.begin(), resting_.woken.end());
        const auto mid = static_cast<std::ptrdiff_t>(resting_.awake.size());
        resting_.awake.insert(resting_.awake.end(), resting_.woken.begin(), resting_.woken.end());
        std::inplace_merge(resting_.awake.begin(), resting_.awake.begin() + mid, resting_.awake.end());
        // A grain can fall asleep and be woken again in the same pass: it is in both lists.
        resting_.awake.erase(std::unique(resting_.awake.begin(), resting_.awake.end()), resting_.awake.end());
        resting_.woken.clear();
    }
    resting_.slept_any = false;
}

void Simulation::start_wind() {
    wind_.set_clear_fluid_profile(surface_.mean(), config_.wind_start);
    coupling_.budget = MomentumBudget{};
    coupling_.budget.grains0 = grain_momentum();
    coupling_.fluid_change = 0;
    for (auto* v : {&coupling_.drag_sum, &coupling_.fixed_sum, &coupling_.resting_sum})
        std::fill(v->begin(), v->end(), 0.0);
    std::fill(coupling_.fluid_force.begin(), coupling_.fluid_force.end(), 0.0);
    coupling_.fluid_samples = 0;
}

void Simulation::begin_transport() {
    time_ = 0;
    steps_ = 0;
    update_surface();
    if (config_.launch_spacing > 0) {
        const double L = config_.bed.length;
        const auto segments = std::max<std::size_t>(1, static_cast<std::size_t>(L / config_.launch_spacing));
        std::vector<long> top(segments, -1);
        for (std::size_t i = 0; i < g_.size(); ++i) {
            if (g_.motion[i] == Motion::fixed) continue;
            const std::size_t s = std::min(segments - 1, static_cast<std::size_t>(g_.x[i] / L * segments));
            if (top[s] < 0 || g_.z[i] > g_.z[static_cast<std::size_t>(top[s])]) top[s] = static_cast<long>(i);
        }
        for (long t : top) {
            if (t < 0) continue;
            const auto i = static_cast<std::size_t>(t);
            g_.motion[i] = Motion::awake;
            g_.calm_time[i] = 0;
            g_.vx[i] = config_.conditions.shear_velocity();
            g_.vz[i] = 4.0;
        }
        rebuild_awake();
    }
    max_overlap_ = 0;
    refresh_wind_shift();
    if (config_.wind)
        start_wind();
    else {
        coupling_.budget = MomentumBudget{grain_momentum()};
        for (auto* v : {&coupling_.drag_sum, &coupling_.fixed_sum, &coupling_.resting_sum})
            std::fill(v->begin(), v->end(), 0.0);
    }
}

void Simulation::step() {
    compute_forces();
    integrate();
    bookkeeping();
    ++steps_;
    time_ += dt_;
    if (config_.wind && steps_ >= next_wind_) update_wind();
    if (steps_ % surface_every_ == 0) update_surface();
}

std::vector<double> Simulation::plane_contact_momentum() const {
    const std::size_t planes = plane_momentum_.size();
    std::vector<double> total(planes, 0.0);
    for (std::size_t i = 0; i < g_.size(); ++i)  // in grain order: the same sum for any thread count
        for (std::size_t p = 0; p < planes; ++p) total[p] += plane_contact_[i * planes + p];
    return total;
}

std::vector<double> Simulation::plane_momentum() const {
    std::vector<double> total = plane_contact_momentum();
    for (std::size_t p = 0; p < total.size(); ++p) total[p] += plane_momentum_[p];
    return total;
}

void Simulation::bookkeeping() {
    const double mean = surface_.mean();
    for (const int ii : resting_.awake) {
        const auto i = static_cast<std::size_t>(ii);
        const std::uint8_t f = flags_[i];
        if (kernel::has(f, kernel::StepFlag::crossed))  // tested in integrate
            crossings_.push_back({static_cast<std::uint64_t>(ii), time_ + dt_,
                                  g_.x[i] + config_.bed.length * g_.image[i], g_.z[i], g_.vx[i], g_.vz[i],
                                  kernel::has(f, kernel::StepFlag::upward) ? 1 : -1});
        if (kernel::has(f, kernel::StepFlag::near_stress_plane)) {
            for (std::size_t p = 0; p < plane_momentum_.size(); ++p) {
                const double zp = mean + config_.stress_planes[p];
                if ((old_z_[i] > zp) != (g_.z[i] > zp))
                    plane_momentum_[p] += (g_.z[i] < zp ? 1.0 : -1.0) * g_.mass[i] * g_.vx[i];
            }
        }
        if (resting_.wake_mask[i]) {
            const std::uint32_t mask = resting_.wake_mask[i];
            resting_.wake_mask[i] = 0;
            for (int n = 0; n < lists_.count[i]; ++n) {
                const int j = lists_.partner[i * kListCapacity + static_cast<std::size_t>(n)];
                const auto sj = static_cast<std::size_t>(j);
                const double depth = config_.sleep.wake_depth;
                if ((mask >> n & 1u) && g_.motion[sj] == Motion::asleep &&
                    (depth == 0 || surface_.at(g_.x[sj]) - g_.z[sj] < depth))
                    wake(j);
            }
        }
        if (kernel::has(f, kernel::StepFlag::falls_asleep)) fall_asleep(ii);
    }
    if (config_.wind) ++coupling_.fluid_samples;
    merge_awake();
}

// The grains' heights in the wind column are z - wind_shift (WindFrame::surface: the local
// coarse-grained surface's height above the mean), fixed between wind updates like the drag's
// deposits, so that what a grain took from the wind goes back to the cells it was drawn from.
// Deep under a crest the shift would put grains below the column's floor, where their drag still
// reaches cell 0 but their volume and drag coefficient do not, and the explicit coupling grows
// unstable (a Venus run blew up after 3370 sqrt(d/g)): those grains rest on the floor instead.
void Simulation::refresh_wind_shift() {
    if (config_.wind_frame != WindFrame::surface) return;
    const double mean = surface_.mean();
    for (std::size_t i = 0; i < g_.size(); ++i)
        coupling_.shift[i] = std::min(surface_.at(g_.x[i]) - mean, g_.z[i] - g_.radius[i]);
}

// The grains' volume fraction coupling_.phi and drag derivatives per cell of the column (resting grains'
// into coupling_.resting_beta, awake grains' into awake_beta); resting grains that the wind would lift wake.
void Simulation::load_wind_column(std::vector<double>& awake_beta) {
    const std::size_t n = wind_.cells();
    const double dz = wind_.dz(), area = config_.bed.length * 1.0;  // cross-wind width 1 d
    const double rho_f = config_.conditions.fluid_density(), nu = config_.conditions.viscosity();
    const double gr = config_.conditions.reduced_gravity();
    std::fill(coupling_.phi.begin(), coupling_.phi.end(), 0.0);
    std::fill(coupling_.resting_beta.begin(), coupling_.resting_beta.end(), 0.0);
    awake_beta.assign(n, 0.0);
    for (std::size_t i = 0; i < g_.size(); ++i) {
        const double zc = g_.z[i] - coupling_.shift[i], r = g_.radius[i];
        if (static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / dz))) >= n) continue;  // above the column
        const bool resting = g_.motion[i] != Motion::awake;
        double beta = 0;
        const double u = wind_.at(zc);
        if (!resting) {
            const double speed =
                slab_ ? std::sqrt((u - g_.vx[i]) * (u - g_.vx[i]) + g_.vy[i] * g_.vy[i] + g_.vz[i] * g_.vz[i])
                      : std::hypot(u - g_.vx[i], g_.vz[i]);
            beta = drag_coefficient(rho_f, nu, 2.0 * r, speed);
        } else {
            beta = drag_coefficient(rho_f, nu, 2.0 * r, std::abs(u));
            if (g_.motion[i] == Motion::asleep && config_.sleep.enabled &&
                beta * std::abs(u) > config_.sleep.wake_drag * g_.mass[i] * gr)
                wake(static_cast<int>(i));
        }
        add_to_column(zc, r, beta, dz, area, coupling_.phi, resting ? coupling_.resting_beta : awake_beta);
    }
}

// The awake grains' drag enters explicitly (the fluid gets exactly what the grains got), which is
// stable only while rate * interval < 2 with rate = beta_awake / (rho_f (1 - phi)): many awake
// grains in the bed shorten the next interval (to rate * interval <= 0.5).
std::uint64_t Simulation::stable_wind_interval(const std::vector<double>& awake_beta) const {
    const double rho_f = config_.conditions.fluid_density();
    double rate = 0;
    for (std::size_t k = 0; k < awake_beta.size(); ++k)
        rate = std::max(rate, awake_beta[k] / (rho_f * std::max(0.1, 1.0 - coupling_.phi[k])));
    if (!(rate > 0)) return wind_every_;
    return std::clamp<std::uint64_t>(static_cast<std::uint64_t>(0.5 / (rate * dt_)), 1, wind_every_);
}

void Simulation::update_wind() {
    const double dz = wind_.dz(), area = config_.bed.length * 1.0;  // cross-wind width 1 d
    for (const int i : resting_.awake) {
        const auto si = static_cast<std::size_t>(i);
        spread_over_column(coupling_.fluid_force, g_.z[si] - coupling_.shift[si], g_.radius[si], coupling_.drag_sum[si],
                dz);
        coupling_.drag_sum[si] = 0;
    }
    refresh_wind_shift();
    std::vector<double> awake_beta;  // d(drag on the fluid)/du of the awake grains, per volume
    load_wind_column(awake_beta);
    const double samples = static_cast<double>(std::max<std::uint64_t>(1, coupling_.fluid_samples));
    for (auto& f : coupling_.fluid_force) f /= samples * area * dz;
    const WindStepBudget b = wind_.step(dt_ * samples, surface_.mean(), coupling_.phi, coupling_.fluid_force,
                                        coupling_.resting_beta);
    next_wind_ = steps_ + stable_wind_interval(awake_beta);
    coupling_.fluid_change += b.change * area;
    coupling_.budget.top += b.top * area;
    coupling_.budget.wall += b.wall * area;
    coupling_.budget.resting += b.resting * area;
    coupling_.budget.drag_on_fluid += b.moving * area;
    std::fill(coupling_.fluid_force.begin(), coupling_.fluid_force.end(), 0.0);
    coupling_.fluid_samples = 0;
    merge_awake();
}

void Simulation::update_surface() {
    packing_ = Surface::measure_packing(g_, config_.bed.length);
    surface_.update(g_, packing_);
    const double depth = config_.sleep.sleep_depth;
    if (!config_.sleep.enabled || depth <= 0) return;
    for (std::size_t i = 0; i < g_.size(); ++i)  // erosion brought the surface near: integrate it again
        if (g_.motion[i] == Motion::asleep && surface_.at(g_.x[i]) - g_.z[i] < depth)
            wake(static_cast<int>(i));
    merge_awake();
}

double Simulation::grain_momentum() const {
    double p = 0;
    for (std::size_t i = 0; i < g_.size(); ++i)
        if (g_.motion[i] == Motion::awake) p += g_.mass[i] * g_.vx[i];
    return p;
}

MomentumBudget Simulation::budget() const {
    MomentumBudget b = coupling_.budget;
    for (double f : coupling_.fixed_sum) b.fixed -= f;
    for (double f : coupling_.resting_sum) b.resting -= f;
    return b;
}

double Simulation::momentum_imbalance() const {
    const MomentumBudget b = budget();
    // Drag already given to the grains but not yet taken from the fluid (the next wind update does).
    double pending = 0;
    for (double f : coupling_.fluid_force) pending += f * dt_;
    for (double f : coupling_.drag_sum) pending += f * dt_;
    const double change = grain_momentum() - b.grains0 + coupling_.fluid_change - pending;
    return change - (b.top - b.wall - b.fixed - b.resting - b.slept);
}

}  // namespace ripples::dem
