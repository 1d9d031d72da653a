#include "trapezoid_baseline.hpp"

#include <cmath>

namespace ripples::bench {

TrapezoidIntegrator::TrapezoidIntegrator(const TransportLaws& laws, double shortest_wavelength) {
    double lo = laws.support_lower();
    double hi = laws.support_upper();
    if (!std::isfinite(hi)) hi = lo + 45 * laws.decay_length();
    if (lo == 0) lo = 1e-6;
    for (double l = lo; l < std::min(10.0, hi); l *= 1.01) l_.push_back(l);
    for (double l = std::max(lo, 10.0); l <= hi; l += shortest_wavelength / 16) l_.push_back(l);
    weight_.assign(l_.size(), 0.0);
    for (std::size_t i = 0; i + 1 < l_.size(); ++i) {
        const double h = l_[i + 1] - l_[i];
        weight_[i] += 0.5 * h;
        weight_[i + 1] += 0.5 * h;
    }
    for (double l : l_) {
        P0_.push_back(laws.hop_length_pdf(l));
        tP0_.push_back(laws.cot_impact_angle(l) * P0_.back());
        n_.push_back(laws.replacement_capacity(l));
        n_slope_.push_back(laws.replacement_capacity_slope(l));
        eps_.push_back(laws.mean_lag(l));
        eps_slope_.push_back(laws.mean_lag_slope(l));
    }
}

dispersion::ModeIntegrals TrapezoidIntegrator::at(double k) const {
    using C = std::complex<double>;
    dispersion::ModeIntegrals I{};
    for (std::size_t i = 0; i < l_.size(); ++i) {
        const C E = std::polar(1.0, -k * l_[i]);
        const C nt = n_[i] * C(1.0, -k * eps_[i]);
        const C nts = n_slope_[i] * C(1.0, -k * eps_[i]) + n_[i] * C(0.0, -k * eps_slope_[i]);
        const double w = weight_[i];
        I.P0_tilde += w * P0_[i] * E;
        I.L_mean += w * tP0_[i] * (E - 1.0);
        I.J += w * nt * P0_[i] * E;
        I.I1 += w * nt * tP0_[i] * (E - 1.0);
        I.I2 += w * nts * tP0_[i] * (E - 1.0);
    }
    return I;
}

}  // namespace ripples::bench
