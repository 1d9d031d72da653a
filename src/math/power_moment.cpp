#include "ripples/math/power_moment.hpp"

#include <gsl/gsl_sf_gamma.h>
#include <gsl/gsl_sf_psi.h>
#include <gsl/gsl_sf_zeta.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace ripples::math {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Distance below which a is treated as "near the pole" -m of Gamma(a); there the n = m
// term of the series and Gamma(a) are combined analytically to avoid cancellation.
constexpr double kPoleWindow = 0.05;

// Sum_{n>=0, n != skip} (-z)^n / (n! (a + n)); converges for every z, used for |z| <= 2.
complex lower_series(double a, complex z, int skip) {
    complex term = 1.0;  // (-z)^n / n!
    complex sum = 0.0;
    for (int n = 0; n < 200; ++n) {
        if (n > 0) term *= -z / static_cast<double>(n);
        if (n == skip) continue;
        const complex add = term / (a + n);
        sum += add;
        if (n > 3 && std::abs(add) < kEps * std::abs(sum)) break;
    }
    return sum;
}

// Gamma(a, z) e^{z} z^{-a} by the Legendre continued fraction (modified Lentz), |z| > 2.
complex continued_fraction(double a, complex z) {
    const double tiny = 1e-300;
    complex b = z + 1.0 - a;
    complex c = 1.0 / tiny;
    complex d = 1.0 / (std::abs(b) < tiny ? complex(tiny) : b);
    complex h = d;
    for (int i = 1; i < 10000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const complex del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < 4 * kEps) return h;
    }
    throw std::runtime_error("power_moment: continued fraction did not converge");
}

// (g(delta) - g(0)) / delta with g(delta) = delta Gamma(delta - m) = Gamma(1+delta) / prod_{j=1}^m (delta -
// j).
double regular_part_slope(double delta, int m) {
    double g0 = (m % 2 == 0) ? 1.0 : -1.0;
    double harmonic = 0.0;
    for (int j = 1; j <= m; ++j) {
        g0 /= j;
        harmonic += 1.0 / j;
    }
    if (delta == 0.0) return g0 * (gsl_sf_psi(1.0) + harmonic);
    // ln Gamma(1 + delta) = -gamma_E delta + sum_{j>=2} (-delta)^j zeta(j) / j, to full relative
    // precision for |delta| <= 0.05 (GSL's lngamma near 1 is good to ~1e-9 relative only).
    double log_ratio = -std::numbers::egamma * delta, power = -delta;
    for (int j = 2; j < 40; ++j) {
        power *= -delta;
        const double term = power * gsl_sf_zeta_int(j) / j;
        log_ratio += term;
        if (std::abs(term) < 1e-18 * std::abs(log_ratio)) break;
    }
    for (int j = 1; j <= m; ++j) log_ratio -= std::log1p(-delta / j);
    return g0 * std::expm1(log_ratio) / delta;
}

}  // namespace

complex expm1_over(complex w) {
    if (std::abs(w) > 0.5) return (std::exp(w) - 1.0) / w;
    complex term = 1.0, sum = 1.0;
    for (int n = 2; n < 40; ++n) {
        term *= w / static_cast<double>(n);
        sum += term;
        if (std::abs(term) < kEps) break;
    }
    return sum;
}

PowerMoment::PowerMoment(double a, double l0) : a_(a), l0_(l0) {
    if (l0 == 0.0) {
        gamma_a_ = gsl_sf_gamma(a);
        return;
    }
    l0a_ = std::pow(l0, a);
    const double nearest = std::round(-a);
    delta_ = a + nearest;
    if (nearest < 0.0 || std::abs(delta_) > kPoleWindow) {
        gamma_a_ = gsl_sf_gamma(a);
        return;
    }
    pole_ = static_cast<int>(nearest);
    g0_ = (pole_ % 2 == 0) ? 1.0 : -1.0;
    for (int j = 1; j <= pole_; ++j) g0_ /= j;
    slope_ = regular_part_slope(delta_, pole_);
    l0_delta_ = std::pow(l0, delta_);
    log_l0_ = std::log(l0);
}

complex PowerMoment::at(complex s) const {
    if (l0_ == 0.0) return gamma_a_ * std::pow(s, -a_);
    const complex z = s * l0_;
    if (std::abs(z) > 2.0) return l0a_ * std::exp(-z) * continued_fraction(a_, z);
    // Gamma(a, z) = Gamma(a) - sum_n (-1)^n z^{a+n} / (n! (a+n)); with s^{-a} z^a = l0^a:
    // M = Gamma(a) s^{-a} - l0^a sum_n (-z)^n / (n! (a+n)).
    if (pole_ < 0) return gamma_a_ * std::pow(s, -a_) - l0a_ * lower_series(a_, z, -1);
    // a = -m + delta: pair Gamma(a) s^{-a} with the n = m term (both ~ 1/delta):
    // s^m [ (g(delta) - g(0))/delta s^{-delta} + g(0) l0^delta (z^{-delta} - 1)/delta ].
    const complex log_z = std::log(z);
    const complex s_m = pole_ == 0 ? complex(1.0) : std::pow(s, static_cast<double>(pole_));
    const complex s_delta = delta_ == 0.0 ? complex(1.0) : std::exp(-delta_ * (log_z - log_l0_));
    const complex pole_pair =
        s_m * (slope_ * s_delta - g0_ * l0_delta_ * log_z * expm1_over(-delta_ * log_z));
    return pole_pair - l0a_ * lower_series(a_, z, pole_);
}

complex power_moment(double a, complex s, double l0) { return PowerMoment(a, l0).at(s); }

complex power_moment_difference(double a, complex s1, complex s0, double l0) {
    if (l0 > 0.0) {
        const PowerMoment m(a, l0);
        return m.at(s1) - m.at(s0);
    }
    const complex log_ratio = std::log(s1 / s0);
    return -gsl_sf_gamma(a + 1.0) * std::pow(s0, -a) * log_ratio * expm1_over(-a * log_ratio);
}

}  // namespace ripples::math
