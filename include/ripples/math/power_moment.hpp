// Laplace transforms of truncated power laws: the closed form behind every
// power-law integral of the dispersion relation (issue: "Two independent evaluations").
//
//   M(a, s; l0) = \int_{l0}^\infty l^{a-1} e^{-s l} dl = s^{-a} Gamma(a, s l0)      (Re s > 0)
//
// Gamma(a, z) is the upper incomplete gamma function of complex argument, which GSL
// only provides for real z; it is built here from its series (small |z|) and its
// Legendre continued fraction (large |z|).
#pragma once

#include <complex>

namespace ripples::math {

using complex = std::complex<double>;

// (e^w - 1) / w, accurate for small |w| as well.
complex expm1_over(complex w);

// M(a, s; l0) for one exponent and lower limit, with the s-independent work done once.
class PowerMoment {
public:
    PowerMoment(double a, double l0);
    complex at(complex s) const;

private:
    double a_, l0_, l0a_ = 0, gamma_a_ = 0;
    int pole_ = -1;  // m >= 0 where a = -m + delta lies within the pole window of Gamma
    double delta_ = 0, g0_ = 0, slope_ = 0, l0_delta_ = 0, log_l0_ = 0;
};

// M(a, s; l0). Requires Re s > 0 and l0 >= 0; for l0 == 0 the integral exists for a > 0 only.
complex power_moment(double a, complex s, double l0);

// D(a; s1, s0, l0) = \int_{l0}^\infty l^{a-1} (e^{-s1 l} - e^{-s0 l}) dl.
// For l0 == 0 the difference converges for a > -1 even where each term diverges; it is
// then evaluated as -Gamma(a+1) s0^{-a} ln(s1/s0) expm1_over(-a ln(s1/s0)).
complex power_moment_difference(double a, complex s1, complex s0, double l0);

}  // namespace ripples::math
