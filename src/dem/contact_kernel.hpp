// The contact loop of the force kernel (forces.cpp) for one grain: the forces of the touching
// entries of its neighbour list (contact_law.hpp), summed in list order, and what the run records
// of them (fixed and resting partners' share, wake bits, stress planes); contacts_slab for the
// quasi-3-D slab. Each has two builds, the same bits: the portable loop here, and the vector pass
// of step_kernel_simd.cpp (plane) or slab_kernel_simd.cpp (slab), which evaluates a vector of list
// entries at once with the same operations in their order and sums them in list order.
// Internal to src/dem: the helpers have internal linkage, so each build keeps its own copy.
#pragma once

#include "../simd_isa.hpp"

#include "ripples/dem/contact_law.hpp"
#include "ripples/dem/grains.hpp"
#include "ripples/dem/simulation.hpp"

#include <cmath>
#include <cstdint>

namespace ripples::dem::kernel {

struct ContactInputs {  // the grains and the law, fixed for one force computation
    const double *x, *z, *vx, *vz, *spin, *radius;
    const Motion* motion;
    double stiffness, friction, length, half_length;
    std::size_t planes;
    const double* plane_z;
};

// The running sums of one grain's contacts. The loops keep them in a local copy (in registers:
// stores through GrainContacts could alias the grain arrays) and write it back once.
struct ContactSums {
    double fx = 0, fz = 0, torque = 0, fixed_x = 0, resting_x = 0, overlap = 0;
    int contacts = 0;
    std::uint32_t wakes = 0;  // list entries to wake
};

struct GrainContacts {                                            // one grain: its state in, the sums out
    double xi = 0, zi = 0, vxi = 0, vzi = 0, spin_i = 0, ri = 0;  // spin_i = r_i w_i
    bool fast = false,
         near_planes = false;  // faster than the wake speed; a contact may straddle a stress plane
    double wake_force = 0;     // wake threshold times the grain's mass
    ContactSums sums;
    double carried[kMaxStressPlanes];  // set by the caller for its planes
};

namespace {

// The grain's own constants for add_contact, copied out of GrainContacts for the same reason.
struct Grain {
    double zi, ri, wake_force;
    bool fast, near_planes;
};

// One touching contact, entry n of the list (partner j): the sums in the scalar loop's order.
// What the run records of a touching contact besides its force: the count, the deepest overlap,
// the fixed and resting partners' share of F_x, wake bits and the stress planes.
[[gnu::always_inline]] inline void record_partner(const ContactInputs& in, const Grain& me, ContactSums& s,
                                                  double* carried, int n, int j, double Fx, double fn,
                                                  double delta) {
    ++s.contacts;
    if (delta > s.overlap) s.overlap = delta;
    const Motion mj = in.motion[j];
    if (mj == Motion::fixed)
        s.fixed_x += Fx;
    else if (mj == Motion::asleep) {
        s.resting_x += Fx;
        if (me.fast || fn > me.wake_force) s.wakes |= 1u << n;
    }
    if (me.near_planes) {
        const double zj = in.z[j];
        for (std::size_t p = 0; p < in.planes; ++p) {
            if (me.zi < in.plane_z[p] && zj >= in.plane_z[p])
                carried[p] += Fx;  // i below: the force from above
            else if (zj < in.plane_z[p] && me.zi >= in.plane_z[p] && mj != Motion::awake)
                carried[p] -= Fx;
        }
    }
}

[[gnu::always_inline]] inline void add_contact(const ContactInputs& in, const Grain& me, ContactSums& s,
                                               double* carried, int n, int j, double Fx, double Fz, double ft,
                                               double fn, double delta) {
    s.fx += Fx;
    s.fz += Fz;
    s.torque -= me.ri * ft;
    record_partner(in, me, s, carried, n, j, Fx, fn, delta);
}

[[gnu::always_inline]] inline void contacts_portable(const ContactInputs& in, const int* list,
                                                     const double* list_gamma, int count, GrainContacts& g) {
    const Grain me{g.zi, g.ri, g.wake_force, g.fast, g.near_planes};
    const double xi = g.xi, zi = g.zi, vxi = g.vxi, vzi = g.vzi, spin_i = g.spin_i, ri = g.ri;
    const double *X = in.x, *Z = in.z, *VX = in.vx, *VZ = in.vz, *W = in.spin, *R = in.radius;
    const double L = in.length, half = in.half_length, k = in.stiffness, mu = in.friction;
    ContactSums s = g.sums;
    for (int n = 0; n < count; ++n) {
        const int j = list[n];
        double dx = xi - X[j];
        if (dx > half)
            dx -= L;
        else if (dx < -half)
            dx += L;
        const double dz = zi - Z[j], rs = ri + R[j];
        const double d2 = dx * dx + dz * dz;
        if (d2 >= rs * rs || d2 == 0.0) continue;
        const double dist = std::sqrt(d2), nx = dx / dist, nz = dz / dist, delta = rs - dist;
        const PairForce f =
            contact_force(nx, nz, delta, vxi - VX[j], vzi - VZ[j], spin_i, R[j] * W[j], k, list_gamma[n], mu);
        add_contact(in, me, s, g.carried, n, j, f.fx, f.fz, f.torque_arm_force, f.normal, delta);
    }
    g.sums = s;
}

// The slab (contact_force_slab): the cross-wind coordinates and spins, and one grain's extra sums.
struct SlabInputs {
    const double *y, *vy, *spin_x, *spin_z;
};
struct SlabGrain {
    double yi = 0, vyi = 0, wi[3] = {0, 0, 0};  // wi right-handed: (spin_x, -spin, spin_z)
    double fy = 0, torque_x = 0, torque_z = 0;  // sums; the y torque goes to ContactSums::torque as -tau_y
};

// One grain's contacts in the slab. Each list entry j is a partner grain; it touches i through
// its nearest periodic image in y and, where r_i + r_j exceeds the rest of the period, through
// the next image as well (both are evaluated, nearest first). A grain never touches its own images.
[[gnu::always_inline]] inline void contacts_slab(const ContactInputs& in, const SlabInputs& sin,
                                                 const int* list, const double* list_gamma, int count,
                                                 GrainContacts& g, SlabGrain& sg) {
    const Grain me{g.zi, g.ri, g.wake_force, g.fast, g.near_planes};
    const double L = in.length, half = in.half_length, k = in.stiffness, mu = in.friction, W = kSlabWidth;
    ContactSums s = g.sums;
    double fy = sg.fy, tx = sg.torque_x, tz = sg.torque_z;
    for (int n = 0; n < count; ++n) {
        const int j = list[n];
        double dx = g.xi - in.x[j];
        if (dx > half)
            dx -= L;
        else if (dx < -half)
            dx += L;
        double dy = sg.yi - sin.y[j];  // both in [0, W)
        if (dy > 0.5 * W)
            dy -= W;
        else if (dy < -0.5 * W)
            dy += W;
        const double dz = g.zi - in.z[j], rs = g.ri + in.radius[j];
        const double vr[3] = {g.vxi - in.vx[j], sg.vyi - sin.vy[j], g.vzi - in.vz[j]};
        const double wj[3] = {sin.spin_x[j], -in.spin[j], sin.spin_z[j]};
        for (int image = 0; image < 2; ++image, dy -= std::copysign(W, dy)) {
            const double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 >= rs * rs || d2 == 0.0) continue;
            const double dist = std::sqrt(d2), delta = rs - dist;
            const double nv[3] = {dx / dist, dy / dist, dz / dist};
            const SlabPairForce f =
                contact_force_slab(nv, delta, vr, g.ri, sg.wi, in.radius[j], wj, k, list_gamma[n], mu);
            s.fx += f.f[0];
            fy += f.f[1];
            s.fz += f.f[2];
            s.torque -= f.torque[1];
            tx += f.torque[0];
            tz += f.torque[2];
            record_partner(in, me, s, g.carried, n, j, f.f[0], f.normal, delta);
        }
    }
    g.sums = s;
    sg.fy = fy;
    sg.torque_x = tx;
    sg.torque_z = tz;
}

}  // namespace

// The build of the time step's passes in use: the widest vector build (step_kernel_simd.cpp) the
// CPU runs, at most the one asked for (RIPPLES_DEM_ISA=portable, avx2 or avx512 in the
// environment, or request_isa; tests compare them), else the portable loops.
using Isa = SimdIsa;
Isa step_isa();
void request_isa(Isa widest);

}  // namespace ripples::dem::kernel
