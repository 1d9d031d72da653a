#include "ripples/dispersion/closed_form.hpp"

#include <gsl/gsl_sf_gamma.h>

#include <cmath>

namespace ripples::dispersion {

namespace {
double real_moment(double a, double mu, double l0) { return math::power_moment(a, 1.0 / mu, l0).real(); }
}  // namespace

ClosedFormIntegrator::Difference::Difference(double a, double mu, double l0)
    : moment_(a, l0), a_(a), s0_(1.0 / mu), l0_(l0) {
    if (l0 > 0)
        at_s0_ = moment_.at(s0_);
    else if (a > -1)
        gamma_a1_s0_ = gsl_sf_gamma(a + 1.0) * std::pow(s0_, -a);
}

complex ClosedFormIntegrator::Difference::at(complex s) const {
    if (l0_ > 0) return moment_.at(s) - at_s0_;
    const complex log_ratio = std::log(s / s0_);
    return -gamma_a1_s0_ * log_ratio * math::expm1_over(-a_ * log_ratio);
}

// Exponents (P0 ~ l^{alpha-1}, n~ = n_up (1 - i k eps), L = cot theta (e^{-ikl} - 1)):
//   P0~ : alpha;  <L> : alpha + g_t;  J : alpha + g_n (+ g_e);  I1 : alpha + g_n + g_t (+ g_e);
//   I2  : alpha + g_n + g_t - 1 (+ g_e), from n~' = n_up' - i k (n_up eps)'.
ClosedFormIntegrator::ClosedFormIntegrator(const PowerLawTransport& p)
    : p_(p),
      P0_(p.alpha, p.l_min),
      J_(p.alpha + p.gamma_n, p.l_min),
      J_eps_(p.alpha + p.gamma_n + p.gamma_eps, p.l_min),
      L_(p.alpha + p.gamma_theta, p.mu, p.l_min),
      I1_(p.alpha + p.gamma_n + p.gamma_theta, p.mu, p.l_min),
      I1_eps_(p.alpha + p.gamma_n + p.gamma_eps + p.gamma_theta, p.mu, p.l_min),
      I2_(p.alpha + p.gamma_n + p.gamma_theta - 1, p.mu, p.l_min),
      I2_eps_(p.alpha + p.gamma_n + p.gamma_eps + p.gamma_theta - 1, p.mu, p.l_min) {
    const double norm = real_moment(p.alpha, p.mu, p.l_min);
    to_P0_ = 1.0 / norm;
    to_nP0_ = 1.0 / real_moment(p.alpha + p.gamma_n, p.mu, p.l_min);
}

ModeIntegrals ClosedFormIntegrator::at(double k) const {
    const complex s(1.0 / p_.mu, k);
    const complex ik_eps(0.0, k * p_.eps_1d);
    const double c1 = p_.cot_theta_1d;
    ModeIntegrals I;
    I.P0_tilde = to_P0_ * P0_.at(s);
    I.L_mean = to_P0_ * c1 * L_.at(s);
    I.J = to_nP0_ * J_.at(s);
    I.I1 = to_nP0_ * c1 * I1_.at(s);
    I.I2 = p_.gamma_n != 0.0 ? to_nP0_ * c1 * p_.gamma_n * I2_.at(s) : complex(0.0);
    if (p_.eps_1d != 0.0) {
        I.J -= ik_eps * to_nP0_ * J_eps_.at(s);
        I.I1 -= ik_eps * to_nP0_ * c1 * I1_eps_.at(s);
        if (p_.gamma_n + p_.gamma_eps != 0.0)
            I.I2 -= ik_eps * to_nP0_ * c1 * (p_.gamma_n + p_.gamma_eps) * I2_eps_.at(s);
    }
    return I;
}

}  // namespace ripples::dispersion
