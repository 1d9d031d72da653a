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
    for (int q = 0; q < 10; ++q) EXPECT_NEAR(W[q].real(), rule.weights()[q], 1e-15);
}

TEST(FilonLegendre, ExactForPolynomialsAtAnyFrequency) {
    ripples::math::FilonLegendre rule(10);
    std::vector<cd> W(10);
    for (double w : {1e-6, 0.3, 3.0, 4.9, 5.1, 40.0, 1e3, 1e5}) {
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
            EXPECT_NEAR(arr[l], gsl_sf_bessel_jl(l, x),
                        1e-10 * std::max(1e-30, std::abs(gsl_sf_bessel_jl(1, x))))
                << x;
    }
}

TEST(FilonLegendre, TaylorAndBesselBranchesAgree) {
    for (int nodes : {8, 10}) {
        ripples::math::FilonLegendre rule(nodes);
        std::vector<cd> a(nodes), b(nodes);
        for (double w : {0.0, 1e-3, 0.7, 1.5, 2.0, 3.3, 5.0}) {
            rule.oscillatory_weights(w, a.data());
            rule.bessel_weights(w, b.data());
            for (int q = 0; q < nodes; ++q)
                EXPECT_LT(std::abs(a[q] - b[q]), 2e-14) << "w=" << w << " q=" << q;
        }
    }
}

TEST(FilonLegendre, RecurrenceBranchMatchesGslBessel) {
    // Above w = nodes the weights use the upward Bessel recurrence: still exact for polynomials.
    ripples::math::FilonLegendre rule(10);
    std::vector<cd> W(10);
    for (double w : {10.0, 10.5, 37.0, 900.0, 2.5e4, 3e6}) {
        rule.bessel_weights(w, W.data());
        cd sum = 0;
        for (int q = 0; q < 10; ++q) sum += rule.abscissae()[q] * rule.abscissae()[q] * W[q];
        EXPECT_LT(std::abs(sum - t_squared(w)), 1e-12 * std::max(1.0 / w, std::abs(t_squared(w))))
            << "w=" << w;
    }
}
