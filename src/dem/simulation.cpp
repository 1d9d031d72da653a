#include "ripples/dem/simulation.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ripples::dem {

double SimulationConfig::stiffness() const {
    return contact.stiffness > 0 ? contact.stiffness : stiffness_for_overlap(reference_impact_speed(conditions), max_overlap);
}

double SimulationConfig::step_length() const {
    if (time_step > 0) return time_step;
    ContactLaw law = contact;
    law.stiffness = stiffness();
    // The shortest contact: two of the smallest grains.
    const double m = std::numbers::pi / 6.0 * std::pow(1.0 - bed.polydispersity, 3);
    return law.contact_time(0.5 * m) / 20.0;
}

void SimulationConfig::validate() const {
    conditions.validate();
    contact.validate();
    bed.validate();
    auto fail = [](const std::string& key, double v, const char* allowed) {
        throw InputError(key, key + " = " + io::format_number(v) + ": must be " + allowed);
    };
    if (!(max_overlap > 0 && max_overlap <= 0.2)) fail("max-overlap", max_overlap, "in (0, 0.2] d");
    if (!(time_step >= 0 && time_step < 0.1)) fail("dt", time_step, "in [0, 0.1) sqrt(d/g) (0 = automatic)");
    if (!(wind_height >= 0)) fail("wind-height", wind_height, ">= 0 d (0 = automatic)");
    if (!(wind_dz > 0 && wind_dz <= 2)) fail("wind-dz", wind_dz, "in (0, 2] d");
    if (!(wind_interval > 0 && wind_interval <= 1)) fail("wind-interval", wind_interval, "in (0, 1] sqrt(d/g)");
    if (!(surface_bin >= 2 && surface_bin <= bed.length)) fail("surface-bin", surface_bin, "in [2 d, length]");
    if (!(launch_spacing >= 0)) fail("launch-spacing", launch_spacing, ">= 0 d");
    if (!(threads >= 1 && threads <= 256)) fail("threads", threads, "in [1, 256]");
    if (time_step > 0) {
        ContactLaw law = contact;
        law.stiffness = stiffness();
        const double m = std::numbers::pi / 6.0 * std::pow(1.0 - bed.polydispersity, 3);
        if (time_step > law.contact_time(0.5 * m) / 8.0)
            throw InputError("dt", "dt = " + io::format_number(time_step) + ": must be at most 1/8 of the contact time (" +
                                       io::format_number(law.contact_time(0.5 * m)) + " sqrt(d/g))");
    }
}

Simulation::Simulation(const SimulationConfig& config) : Simulation(config, make_bed(config.bed)) {}

Simulation::Simulation(const SimulationConfig& config, Grains grains) : config_(config), g_(std::move(grains)) {
    config_.validate();
    initialise();
}

void Simulation::initialise() {
    stiffness_ = config_.stiffness();
    dt_ = config_.step_length();
    ContactLaw law = config_.contact;
    law.stiffness = stiffness_;
    zeta_ = law.damping_ratio();
    const std::size_t n = g_.size();
    for (auto* v : {&fx_, &fz_, &torque_, &drag_x_, &fixed_x_, &resting_x_, &old_x_, &old_z_}) v->assign(n, 0.0);
    contacts_.assign(n, 0);
    wake_.assign(n, 0);
    double top = 0;
    for (std::size_t i = 0; i < n; ++i) top = std::max(top, g_.z[i]);
    const double max_d = 2.0 * (1.0 + config_.bed.polydispersity) * 0.5;
    cells_ = CellGrid(config_.bed.length, top + 40.0, std::max(max_d, 1.0) * 1.0001, n);
    for (std::size_t i = 0; i < n; ++i) cells_.insert(static_cast<int>(i), cells_.cell_of(g_.x[i], g_.z[i]));
    const double height = config_.wind_height > 0 ? config_.wind_height : (config_.conditions.galileo < 5 ? 600.0 : 300.0);
    wind_ = WindColumn(config_.conditions, height, config_.wind_dz);
    for (auto* v : {&fluid_force_, &phi_, &resting_beta_}) v->assign(wind_.cells(), 0.0);
    surface_ = Surface(config_.bed.length, config_.surface_bin);
    packing_ = Surface::measure_packing(g_, config_.bed.length);
    surface_.set_flat(top);  // first pass counts every grain as resting
    surface_.update(g_, packing_);
    wind_every_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(config_.wind_interval / dt_)));
    surface_every_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(config_.surface_interval / dt_)));
    plane_momentum_.assign(config_.stress_planes.size(), 0.0);
    rebuild_awake();
}

void Simulation::rebuild_awake() {
    awake_.clear();
    for (std::size_t i = 0; i < g_.size(); ++i)
        if (g_.motion[i] == Motion::awake) awake_.push_back(static_cast<int>(i));
}

void Simulation::wake_all() {
    for (auto& m : g_.motion)
        if (m == Motion::asleep) m = Motion::awake;
    for (auto& c : g_.calm_time) c = 0;
    rebuild_awake();
}

void Simulation::start_wind() {
    wind_.set_clear_fluid_profile(surface_.mean());
    budget_ = MomentumBudget{};
    budget_.grains0 = grain_momentum();
    fluid_change_ = 0;
    std::fill(fluid_force_.begin(), fluid_force_.end(), 0.0);
    fluid_samples_ = 0;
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
    if (config_.wind) start_wind();
    else budget_ = MomentumBudget{grain_momentum()};
}

void Simulation::step() {
    compute_forces();
    integrate();
    bookkeeping();
    ++steps_;
    time_ += dt_;
    if (config_.wind && steps_ % wind_every_ == 0) update_wind();
    if (steps_ % surface_every_ == 0) update_surface();
}

void Simulation::bookkeeping() {
    const double dt = dt_, h = config_.crossing_height, mean = surface_.mean(), dz = wind_.dz();
    const double vs2 = config_.sleep.sleep_speed * config_.sleep.sleep_speed;
    const std::size_t n_cells = wind_.cells();
    bool changed = false;
    for (const int ii : awake_) {
        const auto i = static_cast<std::size_t>(ii);
        const int c = cells_.cell_of(g_.x[i], g_.z[i]);
        if (c != cells_.cell(ii)) cells_.move(ii, cells_.cell(ii), c);
        if (config_.wind) {
            // The drag fed back to the fluid, spread over the cells the grain occupies.
            const double zc = g_.z[i], r = g_.radius[i], vol = 4.0 / 3.0 * std::numbers::pi * r * r * r;
            const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / dz)));
            const auto k1 = std::min(n_cells - 1, static_cast<std::size_t>(std::max(0.0, std::floor((zc + r) / dz))));
            if (k0 >= n_cells) fluid_force_[n_cells - 1] += drag_x_[i];
            else
                for (std::size_t k = k0; k <= k1; ++k)
                    fluid_force_[k] += drag_x_[i] * sphere_slice_volume(zc, r, k * dz, (k + 1) * dz) / vol;
        }
        budget_.fixed -= fixed_x_[i] * dt;
        budget_.resting -= resting_x_[i] * dt;
        // Crossings of the plane h above the local surface, from the grain's motion only.
        const double z_lo = std::min(old_z_[i], g_.z[i]), z_hi = std::max(old_z_[i], g_.z[i]);
        const bool near_plane = z_hi > surface_.lowest() + h && z_lo < surface_.highest() + h;
        const bool above_before = near_plane && old_z_[i] > surface_.at(old_x_[i]) + h;
        const bool above_now = near_plane && g_.z[i] > surface_.at(g_.x[i]) + h;
        if (above_before != above_now)
            crossings_.push_back({static_cast<std::uint32_t>(ii), time_ + dt, g_.x[i], g_.z[i], g_.vx[i], g_.vz[i], above_now ? 1 : -1});
        for (std::size_t p = 0; p < plane_momentum_.size(); ++p) {
            const double zp = mean + config_.stress_planes[p];
            if ((old_z_[i] > zp) != (g_.z[i] > zp)) plane_momentum_[p] += (g_.z[i] < zp ? 1.0 : -1.0) * g_.mass[i] * g_.vx[i];
        }
        if (config_.sleep.enabled) {
            const double s2 = g_.vx[i] * g_.vx[i] + g_.vz[i] * g_.vz[i] + std::pow(g_.radius[i] * g_.spin[i], 2);
            if (contacts_[i] >= 1 && s2 < vs2) {
                g_.calm_time[i] += static_cast<float>(dt);
                if (g_.calm_time[i] >= config_.sleep.sleep_time) {
                    budget_.slept += g_.mass[i] * g_.vx[i];
                    g_.vx[i] = g_.vz[i] = g_.spin[i] = 0;
                    g_.motion[i] = Motion::asleep;
                    changed = true;
                }
            } else {
                g_.calm_time[i] = 0;
            }
        }
    }
    for (std::size_t j = 0; j < wake_.size(); ++j) {
        if (!wake_[j]) continue;
        wake_[j] = 0;
        if (g_.motion[j] == Motion::asleep) {
            g_.motion[j] = Motion::awake;
            g_.calm_time[j] = 0;
            changed = true;
        }
    }
    if (config_.wind) ++fluid_samples_;
    if (changed) rebuild_awake();
}

void Simulation::update_wind() {
    const std::size_t n = wind_.cells();
    const double dz = wind_.dz(), L = config_.bed.length, area = L * 1.0;  // cross-wind width 1 d
    const double rho_f = config_.conditions.fluid_density(), nu = config_.conditions.viscosity();
    const double gr = config_.conditions.reduced_gravity();
    std::fill(phi_.begin(), phi_.end(), 0.0);
    std::fill(resting_beta_.begin(), resting_beta_.end(), 0.0);
    bool woke = false;
    for (std::size_t i = 0; i < g_.size(); ++i) {
        const double zc = g_.z[i], r = g_.radius[i];
        const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / dz)));
        if (k0 >= n) continue;
        const auto k1 = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, std::floor((zc + r) / dz))));
        const bool resting = g_.motion[i] != Motion::awake;
        double beta = 0;
        if (resting) {
            const double u = wind_.at(zc);
            beta = drag_coefficient(rho_f, nu, 2.0 * r, std::abs(u));
            if (g_.motion[i] == Motion::asleep && config_.sleep.enabled && beta * std::abs(u) > config_.sleep.wake_drag * g_.mass[i] * gr) {
                g_.motion[i] = Motion::awake;
                g_.calm_time[i] = 0;
                woke = true;
            }
        }
        const double vol = 4.0 / 3.0 * std::numbers::pi * r * r * r;
        for (std::size_t k = k0; k <= k1; ++k) {
            const double v = sphere_slice_volume(zc, r, k * dz, (k + 1) * dz);
            phi_[k] += v / (area * dz);
            if (resting) resting_beta_[k] += beta * v / vol / (area * dz);
        }
    }
    const double samples = static_cast<double>(std::max<std::uint64_t>(1, fluid_samples_));
    for (auto& f : fluid_force_) f /= samples * area * dz;
    const WindStepBudget b = wind_.step(dt_ * static_cast<double>(wind_every_), surface_.mean(), phi_, fluid_force_, resting_beta_);
    fluid_change_ += b.change * area;
    budget_.top += b.top * area;
    budget_.wall += b.wall * area;
    budget_.resting += b.resting * area;
    budget_.drag_on_fluid += b.moving * area;
    std::fill(fluid_force_.begin(), fluid_force_.end(), 0.0);
    fluid_samples_ = 0;
    if (woke) rebuild_awake();
}

void Simulation::update_surface() {
    packing_ = Surface::measure_packing(g_, config_.bed.length);
    surface_.update(g_, packing_);
}

double Simulation::grain_momentum() const {
    double p = 0;
    for (std::size_t i = 0; i < g_.size(); ++i)
        if (g_.motion[i] == Motion::awake) p += g_.mass[i] * g_.vx[i];
    return p;
}

double Simulation::momentum_imbalance() const {
    const MomentumBudget& b = budget_;
    // Drag already given to the grains but not yet taken from the fluid (the next wind update does).
    double pending = 0;
    for (double f : fluid_force_) pending += f * dt_;
    const double change = grain_momentum() - b.grains0 + fluid_change_ - pending;
    return change - (b.top - b.wall - b.fixed - b.resting - b.slept);
}

}  // namespace ripples::dem
