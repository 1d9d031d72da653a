#include "ripples/dem/wind.hpp"

#include "ripples/dem/surface.hpp"

#include "ripples/error.hpp"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ripples::dem {
namespace {

// d sqrt(l)/dz of the mixing-length equation, finite at l = 0 (the non-trivial branch):
// with s = sqrt(l), q = s sqrt(u/(R_c nu)): ds/dz = (kappa/2) sqrt(u/(R_c nu)) (1 - e^-q)/q.
double mixing_slope(double s, double u, double nu) {
    const double a = std::sqrt(std::max(u, 0.0) / (mixing_reynolds * nu));
    const double q = s * a;
    const double g = q < 1e-8 ? 1.0 - 0.5 * q : -std::expm1(-q) / q;
    return 0.5 * von_karman * a * g;
}

}  // namespace

MixingLength mixing_length_from_string(const std::string& s) {
    if (s == "local") return MixingLength::local;
    if (s == "van-driest") return MixingLength::van_driest;
    throw InputError("--mixing-length", "--mixing-length '" + s + "': allowed are local, van-driest");
}

std::string to_string(MixingLength m) { return m == MixingLength::local ? "local" : "van-driest"; }

const char* to_string(WindFrame f) { return f == WindFrame::surface ? "surface" : "level"; }

WindFrame wind_frame_from_string(const std::string& s) {
    if (s == "surface") return WindFrame::surface;
    if (s == "level") return WindFrame::level;
    throw InputError(
        "--wind-frame",
        "--wind-frame '" + s +
            "': allowed are surface (heights above the local surface), level (above the mean surface)");
}

WindColumn::WindColumn(const Conditions& c, double height, double dz, WindClosure closure)
    : c_(c), closure_(closure), dz_(dz) {
    if (!(dz > 0 && height > 10 * dz))
        throw InputError("wind-dz", "wind column: height must exceed 10 cells");
    if (!(closure.van_driest_constant > 0 && closure.van_driest_constant < 1e4))
        throw InputError("van-driest-constant", "wind column: the van Driest constant must be in (0, 1e4)");
    if (!(closure.origin_depth >= 0 && closure.origin_depth <= 10))
        throw InputError("mixing-origin",
                         "wind column: the mixing-length origin must lie 0 to 10 d below the surface");
    u_.assign(static_cast<std::size_t>(std::ceil(height / dz)), 0.0);
}

double WindColumn::van_driest_length(double h) const {
    if (h <= 0) return 0;
    return von_karman * h *
           -std::expm1(-h * c_.shear_velocity() / (closure_.van_driest_constant * c_.viscosity()));
}

double WindColumn::at(double z) const {
    const double s = z / dz_ - 0.5;
    if (s <= 0) return std::max(0.0, u_[0] * (z / (0.5 * dz_)));  // linear to u = 0 at the wall
    const std::size_t k = static_cast<std::size_t>(s);
    if (k + 1 >= u_.size()) return u_.back();
    const double w = s - static_cast<double>(k);
    return u_[k] + w * (u_[k + 1] - u_[k]);
}

std::vector<double> WindColumn::mixing_length(double surface) const {
    const std::size_t n = u_.size();
    std::vector<double> l(n + 1, 0.0);
    if (closure_.form == MixingLength::van_driest) {
        for (std::size_t k = 0; k <= n; ++k)
            l[k] = van_driest_length(static_cast<double>(k) * dz_ - surface + closure_.origin_depth);
        return l;
    }
    const double nu = c_.viscosity();
    double s = 0, z = surface;
    for (std::size_t k = 0; k <= n; ++k) {
        const double face = static_cast<double>(k) * dz_;
        if (face <= surface) continue;
        // Midpoint steps from z to the face, u interpolated from the cell centres.
        const int sub = 4;
        const double h = (face - z) / sub;
        for (int i = 0; i < sub; ++i) {
            const double k1 = mixing_slope(s, at(z), nu);
            const double k2 = mixing_slope(s + 0.5 * h * k1, at(z + 0.5 * h), nu);
            s += h * k2;
            z += h;
        }
        l[k] = s * s;
    }
    return l;
}

std::vector<double> WindColumn::fluid_stress(double surface) const {
    const std::size_t n = u_.size();
    const std::vector<double> l = mixing_length(surface);
    const double rho = c_.fluid_density(), nu = c_.viscosity();
    std::vector<double> tau(n + 1);
    for (std::size_t k = 0; k < n; ++k) {
        const double grad = k == 0 ? u_[0] / (0.5 * dz_) : (u_[k] - u_[k - 1]) / dz_;
        tau[k] = rho * (nu + l[k] * l[k] * std::abs(grad)) * grad;
    }
    tau[n] = c_.top_stress();
    return tau;
}

double WindColumn::wall_stress() const { return c_.fluid_density() * c_.viscosity() * u_[0] / (0.5 * dz_); }

void WindColumn::set_clear_fluid_profile(double surface, double fraction) {
    // (nu + l^2 u') u' = u*^2  =>  u' = 2 u*^2 / (nu + sqrt(nu^2 + 4 l^2 u*^2)); RK4 in (u, s = sqrt l).
    const double nu = c_.viscosity(), us2 = std::pow(fraction * c_.shear_velocity(), 2);
    // With the van Driest form l is a function of z alone (s is then unused) and the profile
    // starts at its origin z_o below the surface.
    const bool local = closure_.form == MixingLength::local;
    const double origin = local ? surface : surface - closure_.origin_depth;
    auto rhs = [&](double z, double u, double s, double& du, double& ds) {
        const double l = local ? s * s : van_driest_length(z - origin);
        du = 2.0 * us2 / (nu + std::sqrt(nu * nu + 4.0 * l * l * us2));
        ds = local ? mixing_slope(s, u, nu) : 0.0;
    };
    double z = std::max(origin, 0.0), u = 0, s = 0;
    for (std::size_t k = 0; k < u_.size(); ++k) {
        const double centre = (static_cast<double>(k) + 0.5) * dz_;
        if (centre <= z) {
            u_[k] = 0;
            continue;
        }
        const int sub = 16;
        const double h = (centre - z) / sub;
        for (int i = 0; i < sub; ++i) {
            double a1, b1, a2, b2, a3, b3, a4, b4;
            rhs(z, u, s, a1, b1);
            rhs(z + 0.5 * h, u + 0.5 * h * a1, s + 0.5 * h * b1, a2, b2);
            rhs(z + 0.5 * h, u + 0.5 * h * a2, s + 0.5 * h * b2, a3, b3);
            rhs(z + h, u + h * a3, s + h * b3, a4, b4);
            u += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
            s += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4);
            z += h;
        }
        u_[k] = u;
    }
}

WindStepBudget WindColumn::step(double dt, double surface, const std::vector<double>& phi,
                                const std::vector<double>& force, const std::vector<double>& resting) {
    const std::size_t n = u_.size();
    if (phi.size() != n || force.size() != n || resting.size() != n)
        throw std::logic_error("WindColumn::step: size mismatch");
    const std::vector<double> l = mixing_length(surface);
    const double rho = c_.fluid_density(), nu = c_.viscosity();
    std::vector<double> coupling(n);  // D_k = rho nu_eff(face k) / (dz * distance between the nodes)
    for (std::size_t k = 0; k < n; ++k) {
        const double gap = k == 0 ? 0.5 * dz_ : dz_;
        const double grad = (u_[k] - (k == 0 ? 0.0 : u_[k - 1])) / gap;
        coupling[k] = rho * (nu + l[k] * l[k] * std::abs(grad)) / (dz_ * gap);
    }
    gsl_vector* diag = gsl_vector_alloc(n);
    gsl_vector* off = gsl_vector_alloc(n - 1);
    gsl_vector* rhs = gsl_vector_alloc(n);
    gsl_vector* x = gsl_vector_alloc(n);
    std::vector<double> inertia(n);
    for (std::size_t k = 0; k < n; ++k) {
        inertia[k] = rho * std::max(0.1, 1.0 - phi[k]) / dt;
        double d = inertia[k] + resting[k] + coupling[k];
        if (k + 1 < n) {
            d += coupling[k + 1];
            gsl_vector_set(off, k, -coupling[k + 1]);
        }
        gsl_vector_set(diag, k, d);
        double r = inertia[k] * u_[k] - force[k];
        if (k + 1 == n) r += c_.top_stress() / dz_;
        gsl_vector_set(rhs, k, r);
    }
    const int status = gsl_linalg_solve_symm_tridiag(diag, off, rhs, x);
    WindStepBudget b;
    if (status == 0) {
        for (std::size_t k = 0; k < n; ++k) {
            const double un = gsl_vector_get(x, k);
            b.change += inertia[k] * dt * (un - u_[k]) * dz_;
            b.resting += resting[k] * un * dz_ * dt;
            b.moving += force[k] * dz_ * dt;
            u_[k] = un;
        }
        b.wall = coupling[0] * dz_ * u_[0] * dt;  // tau_0 = rho nu_eff u_0 / (dz/2)
        b.top = c_.top_stress() * dt;
    }
    gsl_vector_free(diag);
    gsl_vector_free(off);
    gsl_vector_free(rhs);
    gsl_vector_free(x);
    if (status != 0) throw std::runtime_error("wind: tridiagonal solve failed");
    return b;
}

void spread_over_column(std::vector<double>& cells, double zc, double r, double amount, double dz) {
    const auto n = static_cast<long>(cells.size());
    const double lo = zc - r > 0 ? zc - r : 0.0;
    long k = static_cast<long>(lo / dz);
    if (k >= n) {
        cells[static_cast<std::size_t>(n - 1)] += amount;
        return;
    }
    // Fraction of the volume below height a: F(s) = (2 + 3s/r - (s/r)^3)/4, s = a - zc.
    auto below = [zc, r](double a) {
        const double s = a - zc;
        if (s <= -r) return 0.0;
        if (s >= r) return 1.0;
        const double q = s / r;
        return 0.25 * (2.0 + 3.0 * q - q * q * q);
    };
    double prev = k == 0 ? 0.0 : below(static_cast<double>(k) * dz);  // any part below z = 0 goes to cell 0
    for (; k < n; ++k) {
        const double top = k == n - 1 ? 1.0 : below(static_cast<double>(k + 1) * dz);
        cells[static_cast<std::size_t>(k)] += amount * (top - prev);
        if (top >= 1.0) break;
        prev = top;
    }
}

void add_to_column(double zc, double r, double beta, double dz, double area, std::vector<double>& phi,
                   std::vector<double>& beta_cells) {
    const std::size_t n = phi.size();
    const auto k0 = static_cast<std::size_t>(std::max(0.0, std::floor((zc - r) / dz)));
    if (k0 >= n) return;
    const auto k1 = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, std::floor((zc + r) / dz))));
    const double vol = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    for (std::size_t k = k0; k <= k1; ++k) {
        const double v = sphere_slice_volume(zc, r, k * dz, (k + 1) * dz);
        phi[k] += v / (area * dz);
        beta_cells[k] += beta * v / vol / (area * dz);
    }
}

}  // namespace ripples::dem
