// Grain-grain contact law: a linear spring-dashpot normal force that never pulls (F_n >= 0) and
// a viscous tangential force capped by Coulomb friction (after Duran, Andreotti & Claudin 2012,
// Phys. Fluids 24, 103306). The dashpot is set per pair from the reduced mass, and its damping
// ratio so that a head-on collision without tension restitutes exactly e_n (the grains part
// when the force reaches zero, before the overlap does), for a binary collision and for a grain
// hitting a fixed bottom grain alike.
#pragma once

#include "ripples/dem/conditions.hpp"

#include <cmath>

namespace ripples::dem {

struct ContactLaw {
    double stiffness = 0;       // k_n, (rho_p d^3) g / d; 0 = chosen from the conditions
    double restitution = 0.9;   // e_n, normal restitution
    double friction = 0.5;      // mu_c, Coulomb cap of the tangential force
    static constexpr double kLargestDampingRatio = 0.7;  // below 1/sqrt(2), where the force always returns to zero
    static double lowest_restitution();                  // e_n at the largest damping ratio (0.21)
    double damping_ratio() const;  // zeta with the no-tension restitution equal to e_n
    // Dashpot gamma_n = 2 zeta sqrt(m_eff k_n); tangential dashpot gamma_t = gamma_n.
    double dashpot(double reduced_mass) const;
    double contact_time(double reduced_mass) const;  // duration of a collision, sqrt(d/g)
    void validate() const;
};

// The stiffness that keeps the overlap of a head-on grain-on-bed impact at speed
// impact_speed below max_overlap: delta_max = v sqrt(m/k) for an undamped spring (m: grain
// of diameter d hitting a fixed grain), so k = m v^2 / delta^2.
double stiffness_for_overlap(double impact_speed, double max_overlap);

// The force on grain i from a contact with j (the kernel's inner step, also checked against
// tests/reference/dem_contact_force.csv). n = (x_i - x_j)/|x_i - x_j|, t = (-n_z, n_x);
// delta > 0 the overlap, (vrx, vrz) = v_i - v_j, spin_i = r_i w_i, spin_j = r_j w_j, gamma
// the pair's dashpot. Normal: max(0, k delta - gamma v_n); tangential: -sign(v_t) min(gamma |v_t|, mu F_n).
struct PairForce {
    double fx, fz, torque_arm_force;  // torque on i = -r_i * torque_arm_force
    double normal;                    // F_n, for the wake rule
};
inline PairForce contact_force(double nx, double nz, double delta, double vrx, double vrz, double spin_i, double spin_j, double k,
                               double gamma, double mu) {
    const double spring_dashpot = k * delta - gamma * (vrx * nx + vrz * nz);
    const double fn = spring_dashpot > 0 ? spring_dashpot : 0.0;
    const double vt = -vrx * nz + vrz * nx - spin_i - spin_j;
    const double viscous = gamma * std::fabs(vt), coulomb = mu * fn;
    const double ft = -std::copysign(viscous < coulomb ? viscous : coulomb, vt);
    return {fn * nx - ft * nz, fn * nz + ft * nx, ft, fn};
}

// Default reference impact speed for that choice: 6 u* (the fastest impacts of rarefied
// saltation near threshold; the run reports the largest overlap actually reached).
double reference_impact_speed(const Conditions& c);

}  // namespace ripples::dem
