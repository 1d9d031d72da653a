#include "ripples/dispersion/closed_form.hpp"

#include "ripples/math/power_moment.hpp"


#include <cmath>

namespace ripples::dispersion {

namespace {
double real_moment(double a, double mu, double l0) { return math::power_moment(a, 1.0 / mu, l0).real(); }
}  // namespace

ClosedFormIntegrator::ClosedFormIntegrator(const PowerLawTransport& p) : p_(p) {
    norm_ = real_moment(p_.alpha, p_.mu, p_.l_min);
    n_norm_ = real_moment(p_.alpha + p_.gamma_n, p_.mu, p_.l_min) / norm_;
}

ModeIntegrals ClosedFormIntegrator::at(double k) const {
    using math::power_moment;
    using math::power_moment_difference;
    const complex i(0.0, 1.0);
    const double s0 = 1.0 / p_.mu, l0 = p_.l_min;
    const complex s1(s0, k);
    const double a = p_.alpha, gn = p_.gamma_n, ge = p_.gamma_eps, gt = p_.gamma_theta;
    const complex ik_eps = i * k * p_.eps_1d;  // first-order lag: n~ = n_up (1 - i k eps_1d l^gamma_eps)
    auto M = [&](double e) { return power_moment(e, s1, l0); };
    auto D = [&](double e) { return power_moment_difference(e, s1, s0, l0); };  // L-type: e^{-ikl} - 1

    const double to_P0 = 1.0 / norm_;
    const double to_nP0 = 1.0 / (norm_ * n_norm_);
    ModeIntegrals I;
    I.P0_tilde = to_P0 * M(a);
    I.L_mean = to_P0 * p_.cot_theta_1d * D(a + gt);
    I.J = to_nP0 * M(a + gn);
    I.I1 = to_nP0 * p_.cot_theta_1d * D(a + gn + gt);
    I.I2 = gn != 0.0 ? to_nP0 * p_.cot_theta_1d * gn * D(a + gn + gt - 1) : complex(0.0);
    if (p_.eps_1d != 0.0) {
        I.J -= ik_eps * to_nP0 * M(a + gn + ge);
        I.I1 -= ik_eps * to_nP0 * p_.cot_theta_1d * D(a + gn + ge + gt);
        if (gn + ge != 0.0) I.I2 -= ik_eps * to_nP0 * p_.cot_theta_1d * (gn + ge) * D(a + gn + ge + gt - 1);
    }
    return I;
}

}  // namespace ripples::dispersion
