// Filon-type quadrature of oscillatory integrals on a panel:
//
//   \int_a^b f(l) e^{-i k l} dl  ~=  h e^{-i k m} sum_q f(l_q) W_q(k h),   m = (a+b)/2, h = (b-a)/2,
//
// where f is replaced by its degree-(n-1) Legendre interpolant through the n Gauss-Legendre
// nodes, and each Legendre polynomial is integrated exactly against the oscillation,
// \int_{-1}^{1} P_j(t) e^{-i w t} dt = 2 (-i)^j j_j(w) (spherical Bessel functions, GSL).
// The error is that of interpolating the smooth amplitude f and does not grow with k h,
// which is what makes long hops at short wavelengths cheap. For w <= 5 the same weights come
// from their Taylor series, W_q = sum_m (-i w)^m / m! \int l_q(t) t^m dt (l_q: Lagrange basis),
// which is several times cheaper than the Bessel functions there.
#pragma once

#include <complex>
#include <vector>

namespace ripples::math {

class FilonLegendre {
public:
    explicit FilonLegendre(int nodes);

    int nodes() const { return nodes_; }
    // Nodes t_q and weights w_q of the Gauss-Legendre rule on [-1, 1].
    const std::vector<double>& abscissae() const { return t_; }
    const std::vector<double>& weights() const { return w_; }

    // W_q(w) such that \int_{-1}^{1} f(t) e^{-i w t} dt ~= sum_q f(t_q) W_q(w); W_q(0) = w_q.
    void oscillatory_weights(double w, std::complex<double>* out) const;
    // The Bessel-function form alone, for tests of the series branch.
    void bessel_weights(double w, std::complex<double>* out) const;

private:
    int nodes_;
    std::vector<double> t_, w_;
    // basis_[j * nodes_ + q] = (2j+1) w_q P_j(t_q) (-1)^{floor(j/2)}
    std::vector<double> basis_;
    // taylor_[m * nodes_ + q] = (-1)^{floor(m/2)} \int l_q(t) t^m dt / m!
    std::vector<double> taylor_;
    static constexpr int kTaylorTerms = 56;
    static constexpr double kTaylorReach =
        5.0;  // largest w for the series: terms up to 5^5/5! ~ 26, so ~1e-14
};

}  // namespace ripples::math
