#include "ripples/dem/conditions.hpp"
#include "ripples/dem/contact_law.hpp"

#include "ripples/error.hpp"
#include "ripples/io/params.hpp"
#include "ripples/io/output.hpp"

#include <cmath>
#include <numbers>

namespace ripples::dem {

double Conditions::viscosity() const { return std::sqrt(density_ratio - 1.0) / galileo; }
double Conditions::shear_velocity() const { return std::sqrt(shields * (density_ratio - 1.0)); }

void Conditions::validate() const {
    auto check = [](const char* key, double v, bool ok, const char* allowed) {
        io::require(std::string("planet.") + key, v, ok, allowed);
    };
    check("density_ratio", density_ratio, density_ratio > 1.0 && density_ratio <= 1e15,
          "> 1 and at most 1e15 (rho_p/rho_f)");
    check("galileo", galileo, galileo > 0 && galileo <= 1e7, "> 0 and at most 1e7");
    check("shields", shields, std::isfinite(shields) && shields > 0 && shields < 10,
          "in (0, 10) (no wind: --no-wind)");
}

Conditions conditions_from_params(const io::Params& p) {
    if (!p.planet)
        throw InputError("planet",
                         p.source + ": the DEM needs a [planet] table with density_ratio, galileo, shields");
    Conditions c;
    auto need = [&](const char* key, const std::optional<double>& v) {
        if (!v)
            throw InputError(
                std::string("planet.") + key,
                p.source + ": [planet] has no " + key + " (the DEM needs density_ratio, galileo, shields)");
        return *v;
    };
    c.density_ratio = need("density_ratio", p.planet->density_ratio);
    c.galileo = need("galileo", p.planet->galileo);
    c.shields = need("shields", p.planet->shields);
    try {
        c.validate();
    } catch (const InputError& e) {
        const auto it = p.locations.find(e.key());
        throw InputError(e.key(), (it != p.locations.end() ? it->second : p.source) + ": " + e.what());
    }
    return c;
}

namespace {

// Restitution of a head-on collision under the spring-dashpot with no tension, damping ratio zeta
// (time in 1/omega_0): x = e^{-zeta t} sin(w t) / w, v = e^{-zeta t} (cos w t - (zeta/w) sin w t),
// w = sqrt(1 - zeta^2), and the grains part when the force x + 2 zeta v reaches zero, which happens
// in (pi/2w, pi/w] for zeta < 1/sqrt(2) (Schwager & Poschel 2007, Granular Matter 9, 465).
double restitution_without_tension(double zeta) {
    const double w = std::sqrt(1.0 - zeta * zeta);
    auto velocity = [&](double t) {
        return std::exp(-zeta * t) * (std::cos(w * t) - zeta / w * std::sin(w * t));
    };
    auto force = [&](double t) {
        return std::exp(-zeta * t) * std::sin(w * t) / w + 2.0 * zeta * velocity(t);
    };
    double lo = 0.5 * std::numbers::pi / w, hi = std::numbers::pi / w;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (force(mid) > 0 ? lo : hi) = mid;
    }
    return -velocity(hi);
}

}  // namespace

double ContactLaw::lowest_restitution() { return restitution_without_tension(kLargestDampingRatio); }

double ContactLaw::damping_ratio() const {
    if (restitution >= 1.0) return 0.0;
    // restitution_without_tension falls monotonically from 1 at zeta = 0: bisect for e_n.
    double lo = 0.0, hi = kLargestDampingRatio;
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
        const double mid = 0.5 * (lo + hi);
        (restitution_without_tension(mid) > restitution ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double ContactLaw::dashpot(double reduced_mass) const {
    return 2.0 * damping_ratio() * std::sqrt(reduced_mass * stiffness);
}

double ContactLaw::contact_time(double reduced_mass) const {
    const double z = damping_ratio();
    return std::numbers::pi / (std::sqrt(stiffness / reduced_mass) * std::sqrt(1.0 - z * z));
}

void ContactLaw::validate() const {
    if (!(std::isfinite(stiffness) && stiffness >= 0))
        io::reject("stiffness", stiffness, ">= 0 (0 = automatic)");
    if (!(restitution >= lowest_restitution() && restitution <= 1))
        io::reject("restitution", restitution,
                   "in [0.21, 1] (a spring-dashpot without tension restitutes no less)");
    if (!(friction >= 0 && std::isfinite(friction))) io::reject("friction", friction, ">= 0");
}

double stiffness_for_overlap(double impact_speed, double max_overlap) {
    const double m = std::numbers::pi / 6.0;
    return m * impact_speed * impact_speed / (max_overlap * max_overlap);
}

double reference_impact_speed(const Conditions& c) { return 6.0 * c.shear_velocity(); }

}  // namespace ripples::dem
