// The Filon-Legendre panel rule: exact for polynomial amplitudes at any frequency.
#include "ripples/math/filon_legendre.hpp"

#include <gsl/gsl_sf_bessel.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

using cd = std::complex<double>;

namespace {
// \int_{-1}^{1} t^2 e^{-iwt} dt in closed form.
cd t_squared(double w) {
    if (w < 1) {  // sum_n (-1)^n w^{2n} / (2n)! * 2 / (2n + 3)
        double term = 1, sum = 0;
        for (int n = 0; n < 30; ++n) {
            sum += term * 2.0 / (2 * n + 3);
            term *= -w * w / ((2 * n + 1) * (2 * n + 2));
        }
        return sum;
    }
    return 2.0 * std::sin(w) / w + 4.0 * std::cos(w) / (w * w) - 4.0 * std::sin(w) / (w * w * w);
}
}  // namespace

TEST(FilonLegendre, ZeroFrequencyGivesGaussWeights) {
    ripples::math::FilonLegendre rule(10);
    std::vector<cd> W(10);
    rule.oscillatory_weights(0.0, W.data());
    for (int q = 0; q < 10; ++q) EXPECT_DOUBLE_EQ(W[q].real(), rule.weights()[q]);
}

TEST(FilonLegendre, ExactForPolynomialsAtAnyFrequency) {
    ripples::math::FilonLegendre rule(10);
    std::vector<cd> W(10);
    for (double w : {1e-6, 0.3, 3.0, 40.0, 1e3, 1e5}) {
        rule.oscillatory_weights(w, W.data());
        cd sum = 0;
        for (int q = 0; q < 10; ++q) sum += rule.abscissae()[q] * rule.abscissae()[q] * W[q];
        EXPECT_LT(std::abs(sum - t_squared(w)), 1e-12 * std::max(1.0, std::abs(t_squared(w)))) << "w=" << w;
    }
}

TEST(FilonLegendre, BesselArrayAgreesWithSingleOrders) {
    for (double x : {1e-4, 0.5, 7.0, 300.0, 3e3, 1e5}) {
        double arr[10];
        gsl_sf_bessel_jl_array(9, x, arr);
        for (int l = 0; l < 10; ++l)
            EXPECT_NEAR(arr[l], gsl_sf_bessel_jl(l, x), 1e-10 * std::max(1e-30, std::abs(gsl_sf_bessel_jl(1, x)))) << x;
    }
}
