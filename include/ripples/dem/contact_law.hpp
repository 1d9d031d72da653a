// Grain-grain contact law: a linear spring-dashpot normal force that never pulls (F_n >= 0) and
// a viscous tangential force capped by Coulomb friction (after Duran, Andreotti & Claudin 2012,
// Phys. Fluids 24, 103306). The dashpot is set per pair from the reduced mass, and its damping
// ratio so that a head-on collision without tension restitutes exactly e_n (the grains part
// when the force reaches zero, before the overlap does), for a binary collision and for a grain
// hitting a fixed bottom grain alike.
#pragma once

#include "ripples/dem/conditions.hpp"
#include "ripples/dem/laws.hpp"

#include <cmath>

namespace ripples::dem {

struct ContactLaw {
    double stiffness = 0;      // k_n, (rho_p d^3) g / d; 0 = chosen from the conditions
    double restitution = 0.9;  // e_n, normal restitution
    double friction = 0.5;     // mu_c, Coulomb cap of the tangential force
    // k_t / k_n of a tangential spring with history, Coulomb-capped (the LAMMPS engine only, its
    // linear_history model); 0: the viscous tangential law above, the only one of our own time step
    double tangential_spring = 0;
    static constexpr double kLargestDampingRatio =
        0.7;                             // below 1/sqrt(2), where the force always returns to zero
    static double lowest_restitution();  // e_n at the largest damping ratio (0.21)
    double damping_ratio() const;        // zeta with the no-tension restitution equal to e_n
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

inline PairForce contact_force(double nx, double nz, double delta, double vrx, double vrz, double spin_i,
                               double spin_j, double k, double gamma, double mu) {
    const PairForceOf<double> f =
        contact_force_of<ScalarMath>(nx, nz, delta, vrx, vrz, spin_i, spin_j, k, gamma, mu);
    return {f.fx, f.fz, f.torque_arm_force, f.normal};
}

// The same law between spheres in 3-D (the slab). n = (x_i - x_j)/|x_i - x_j| (3-vector), v_r =
// v_i - v_j, w_i, w_j the spins (right-handed); the contact points slip at
// v_s = v_r - (r_i w_i + r_j w_j) x n, with tangential part v_t = v_s - (v_s . n) n.
// Normal: max(0, k delta - gamma v_r . n) n; tangential: -min(gamma |v_t|, mu F_n) v_t/|v_t|; the
// torque on i is (-r_i n) x F_t. With n, v_r in the x-z plane and the spins about y it is
// contact_force (whose spin is minus the right-handed y component) term for term.
struct SlabPairForce {
    double f[3], torque[3];  // on i
    double normal;           // F_n
};
inline SlabPairForce contact_force_slab(const double n[3], double delta, const double vr[3], double ri,
                                        const double wi[3], double rj, const double wj[3], double k,
                                        double gamma, double mu) {
    const SlabPairForceOf<double> f =
        contact_force_slab_of<ScalarMath>(n, delta, vr, ri, wi, rj, wj, k, gamma, mu);
    return {{f.f[0], f.f[1], f.f[2]}, {f.torque[0], f.torque[1], f.torque[2]}, f.normal};
}

// Default reference impact speed for that choice: 6 u* (the fastest impacts of rarefied
// saltation near threshold; the run reports the largest overlap actually reached).
double reference_impact_speed(const Conditions& c);

}  // namespace ripples::dem
