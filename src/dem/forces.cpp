// The force kernel: gravity, drag and contacts on every awake grain (contact_law.hpp).
// Each grain sums its own contacts (no Newton's-third-law sharing between grains), so the
// loop runs in parallel without races and the sums' order is that of the cell lists.
#include "ripples/dem/simulation.hpp"

#include <atomic>
#include <cmath>

namespace ripples::dem {

void Simulation::compute_forces() {
    const double k = stiffness_, two_zeta_sqrt_k = 2.0 * zeta_ * std::sqrt(stiffness_), mu = config_.contact.friction;
    const double gr = config_.conditions.reduced_gravity(), rho_f = config_.conditions.fluid_density();
    const double nu = config_.conditions.viscosity();
    const bool wind = config_.wind;
    const double wake_speed2 = config_.sleep.wake_speed * config_.sleep.wake_speed, wake_force = config_.sleep.wake_force * gr;
    const auto n_awake = static_cast<long>(awake_.size());
    const double* X = g_.x.data(); const double* Z = g_.z.data();
    const double* VX = g_.vx.data(); const double* VZ = g_.vz.data(); const double* W = g_.spin.data();
    const double* R = g_.radius.data(); const double* M = g_.mass.data(); const Motion* MO = g_.motion.data();
    double overlap = max_overlap_;
#pragma omp parallel for schedule(static) num_threads(config_.threads) reduction(max : overlap) if (n_awake > 512)
    for (long a = 0; a < n_awake; ++a) {
        const int i = awake_[static_cast<std::size_t>(a)];
        const double xi = X[i], zi = Z[i], vxi = VX[i], vzi = VZ[i], wi = W[i], ri = R[i], mi = M[i];
        double fx = 0, fz = -mi * gr, tq = 0, fixed_x = 0, resting_x = 0;
        {  // drag; without wind the fluid is at rest
            const double rx = (wind ? wind_.at(zi) : 0.0) - vxi, rz = -vzi;
            const double c = drag_coefficient(rho_f, nu, 2.0 * ri, std::sqrt(rx * rx + rz * rz));
            fx += c * rx;
            fz += c * rz;
            drag_x_[static_cast<std::size_t>(i)] = c * rx;
        }
        const bool fast = vxi * vxi + vzi * vzi > wake_speed2;
        int contacts = 0;
        CellGrid::Neighbour nb[9];
        const int nn = cells_.neighbours(cells_.cell(i), nb);
        for (int c = 0; c < nn; ++c) {
            for (int j = cells_.head(nb[c].cell); j >= 0; j = cells_.next(j)) {
                if (j == i) continue;
                const double dx = xi - (X[j] + nb[c].shift), dz = zi - Z[j], rs = ri + R[j];
                const double d2 = dx * dx + dz * dz;
                if (d2 >= rs * rs || d2 == 0.0) continue;
                const double dist = std::sqrt(d2), nx = dx / dist, nz = dz / dist, delta = rs - dist;
                const Motion mj = MO[j];
                const double meff = mj == Motion::fixed ? mi : mi * M[j] / (mi + M[j]);
                const double gamma = two_zeta_sqrt_k * std::sqrt(meff);
                const double vrx = vxi - VX[j], vrz = vzi - VZ[j];
                const double fn = k * delta - gamma * (vrx * nx + vrz * nz);
                const double vt = -vrx * nz + vrz * nx - ri * wi - R[j] * W[j];  // tangent t = (-n_z, n_x)
                const double ft = -std::copysign(std::fmin(gamma * std::fabs(vt), mu * std::fabs(fn)), vt);
                const double Fx = fn * nx - ft * nz, Fz = fn * nz + ft * nx;
                fx += Fx;
                fz += Fz;
                tq -= ri * ft;
                ++contacts;
                overlap = std::fmax(overlap, delta);
                if (mj == Motion::fixed) fixed_x += Fx;
                else if (mj == Motion::asleep) {
                    resting_x += Fx;
                    if (fast || fn > wake_force * mi) std::atomic_ref<std::uint8_t>(wake_[static_cast<std::size_t>(j)]).store(1, std::memory_order_relaxed);
                }
            }
        }
        const auto si = static_cast<std::size_t>(i);
        fx_[si] = fx;
        fz_[si] = fz;
        torque_[si] = tq;
        fixed_x_[si] = fixed_x;
        resting_x_[si] = resting_x;
        contacts_[si] = static_cast<std::uint8_t>(contacts > 255 ? 255 : contacts);
    }
    max_overlap_ = overlap;
}

void Simulation::integrate() {
    const double dt = dt_, L = config_.bed.length;
    const auto n_awake = static_cast<long>(awake_.size());
#pragma omp parallel for schedule(static) num_threads(config_.threads) if (n_awake > 512)
    for (long a = 0; a < n_awake; ++a) {
        const auto i = static_cast<std::size_t>(awake_[static_cast<std::size_t>(a)]);
        old_x_[i] = g_.x[i];
        old_z_[i] = g_.z[i];
        g_.vx[i] += fx_[i] / g_.mass[i] * dt;
        g_.vz[i] += fz_[i] / g_.mass[i] * dt;
        g_.spin[i] += torque_[i] / g_.inertia[i] * dt;
        double x = g_.x[i] + g_.vx[i] * dt;
        if (x >= L) x -= L;
        if (x < 0) x += L;
        g_.x[i] = x;
        g_.z[i] += g_.vz[i] * dt;
    }
}

}  // namespace ripples::dem
