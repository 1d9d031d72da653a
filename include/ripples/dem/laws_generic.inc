// The DEM's pointwise laws, written once as templates on the value type: the contact force, the
// drag coefficient and the symplectic Euler step. M is the arithmetic of one value type V = M::V:
// + - * / as operators, and M::max, min, abs, neg, copysign, sqrt, if_positive, zero, set. laws.hpp
// instantiates them for double (ScalarMath); the SIMD time step (src/dem/step_kernel_simd.cpp,
// slab_kernel_simd.cpp) for each vector target's lanes of doubles, so that every build applies the same operations in
// the same order and rounds alike (no FMA: -ffp-contract=off where bit-identity is promised).
// M::max(a, b) and M::min(a, b) return b unless a is greater (smaller), as x86's MAXPD and MINPD do.
//
// This file has no include guard and no includes: it is included inside a namespace, once in each
// namespace that instantiates it (a SIMD target's code must be compiled inside its own target
// region, so its templates are defined there too).

// The contact force on grain i from j (contact_law.hpp's contact_force states the arguments).
template <class V>
struct PairForceOf {
    V fx, fz, torque_arm_force, normal;
};
template <class M, class V = typename M::V>
inline PairForceOf<V> contact_force_of(V nx, V nz, V delta, V vrx, V vrz, V spin_i, V spin_j, V k, V gamma,
                                       V mu) {
    const V spring_dashpot = k * delta - gamma * (vrx * nx + vrz * nz);
    const V fn = M::max(spring_dashpot, M::zero());  // never pulls: +0 for -0 and NaN as well
    const V vt = M::neg(vrx) * nz + vrz * nx - spin_i - spin_j;
    const V ft = M::neg(M::copysign(M::min(gamma * M::abs(vt), mu * fn), vt));  // Coulomb-capped
    return {fn * nx - ft * nz, fn * nz + ft * nx, ft, fn};
}

// The same law between spheres in 3-D (the slab; contact_law.hpp's contact_force_slab states the
// arguments). M::if_positive(c, a, b) is a where c > 0, else b.
template <class V>
struct SlabPairForceOf {
    V f[3], torque[3];  // on i
    V normal;           // F_n
};
template <class M, class V = typename M::V>
inline SlabPairForceOf<V> contact_force_slab_of(const V n[3], V delta, const V vr[3], V ri, const V wi[3], V rj,
                                                const V wj[3], V k, V gamma, V mu) {
    const V vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
    const V fn = M::max(k * delta - gamma * vn, M::zero());  // never pulls
    const V a[3] = {ri * wi[0] + rj * wj[0], ri * wi[1] + rj * wj[1], ri * wi[2] + rj * wj[2]};
    const V axn[3] = {a[1] * n[2] - a[2] * n[1], a[2] * n[0] - a[0] * n[2], a[0] * n[1] - a[1] * n[0]};
    const V vt[3] = {vr[0] - vn * n[0] - axn[0], vr[1] - vn * n[1] - axn[1], vr[2] - vn * n[2] - axn[2]};
    const V slip = M::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    // Coulomb-capped; without slip, no tangential force (and no division by zero)
    const V divisor = M::if_positive(slip, slip, M::set(1.0));
    const V scale = M::if_positive(slip, M::neg(M::min(gamma * slip, mu * fn)) / divisor, M::zero());
    const V ft[3] = {scale * vt[0], scale * vt[1], scale * vt[2]};
    const V arm = M::neg(ri);
    return {{fn * n[0] + ft[0], fn * n[1] + ft[1], fn * n[2] + ft[2]},
            {arm * (n[1] * ft[2] - n[2] * ft[1]), arm * (n[2] * ft[0] - n[0] * ft[2]),
             arm * (n[0] * ft[1] - n[1] * ft[0])},
            fn};
}

// C_d |u - v| = (sqrt(C_inf |u - v|) + sqrt(24 nu / D))^2 from the grain's constants
// (wind.hpp's DragConstants: area = (pi/8) rho_f D^2, root = sqrt(24 nu / D)), C_inf = 1/2.
template <class M, class V = typename M::V>
inline V drag_of(V area, V root, V relative_speed) {
    const V a = M::sqrt(M::set(0.5) * relative_speed) + root;
    return area * a * a;
}

// Symplectic Euler: the velocity (or spin) kicked by its force (torque) over dt, then the position
// drifted with the new velocity.
template <class V>
inline V kicked(V v, V force, V mass, V dt) {
    return v + force / mass * dt;
}
template <class V>
inline V drifted(V x, V v, V dt) {
    return x + v * dt;
}
