// Grain-grain contact law: a linear spring-dashpot normal force and a viscous tangential
// force capped by Coulomb friction (after Duran, Andreotti & Claudin 2012, Phys. Fluids 24,
// 103306). The dashpot is set per pair from the reduced mass, so that the normal restitution
// of a binary collision and of a grain hitting a fixed bottom grain are the same (e_n).
#pragma once

#include "ripples/dem/conditions.hpp"

namespace ripples::dem {

struct ContactLaw {
    double stiffness = 0;       // k_n, (rho_p d^3) g / d; 0 = chosen from the conditions
    double restitution = 0.9;   // e_n, normal restitution
    double friction = 0.5;      // mu_c, Coulomb cap of the tangential force
    double damping_ratio() const;  // zeta = -ln e / sqrt(pi^2 + ln^2 e)
    // Dashpot gamma_n = 2 zeta sqrt(m_eff k_n); tangential dashpot gamma_t = gamma_n.
    double dashpot(double reduced_mass) const;
    double contact_time(double reduced_mass) const;  // duration of a collision, sqrt(d/g)
    void validate() const;
};

// The stiffness that keeps the overlap of a head-on grain-on-bed impact at speed
// impact_speed below max_overlap: delta_max = v sqrt(m/k) for an undamped spring (m: grain
// of diameter d hitting a fixed grain), so k = m v^2 / delta^2.
double stiffness_for_overlap(double impact_speed, double max_overlap);

// Default reference impact speed for that choice: 6 u* (the fastest impacts of rarefied
// saltation near threshold; the run reports the largest overlap actually reached).
double reference_impact_speed(const Conditions& c);

}  // namespace ripples::dem
