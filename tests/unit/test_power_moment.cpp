// Complex incomplete-gamma moments against GSL (real argument) and against direct quadrature
// of \int l^{a-1} e^{-sl} dl (complex argument), including exponents at the poles of Gamma.
#include "ripples/math/power_moment.hpp"
#include "test_helpers.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_gamma.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using ripples::math::complex;
using ripples::math::power_moment;
using ripples::math::power_moment_difference;

namespace {

complex by_quadrature(double a, complex s, double l0) {
    // GSL QAWO (finite part) and QAWF (tail): oscillatory quadrature with cos/sin weights.
    gsl_set_error_handler_off();
    const double k = s.imag(), mid = l0 + 40.0;
    struct P {
        double a, decay;
    } par{a, s.real()};
    gsl_function F;
    F.function = [](double l, void* p) {
        const auto* q = static_cast<P*>(p);
        return std::pow(l, q->a - 1) * std::exp(-q->decay * l);
    };
    F.params = &par;
    std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
        gsl_integration_workspace_alloc(4000), &gsl_integration_workspace_free),
        cyc(gsl_integration_workspace_alloc(4000), &gsl_integration_workspace_free);
    double part[4], err;
    for (int w = 0; w < 2; ++w) {
        const auto kind = w == 0 ? GSL_INTEG_COSINE : GSL_INTEG_SINE;
        std::unique_ptr<gsl_integration_qawo_table, decltype(&gsl_integration_qawo_table_free)> t(
            gsl_integration_qawo_table_alloc(k, mid - l0, kind, 50), &gsl_integration_qawo_table_free);
        gsl_integration_qawo(&F, l0, 0.0, 1e-12, 4000, ws.get(), t.get(), &part[w], &err);
        std::unique_ptr<gsl_integration_qawo_table, decltype(&gsl_integration_qawo_table_free)> tail(
            gsl_integration_qawo_table_alloc(k, 1.0, kind, 50), &gsl_integration_qawo_table_free);
        gsl_integration_qawf(&F, mid, 1e-12, 4000, ws.get(), cyc.get(), tail.get(), &part[2 + w], &err);
    }
    return {part[0] + part[2], -(part[1] + part[3])};
}

}  // namespace

// GSL's gsl_sf_gamma_inc is the reference for a > 0 only: for a < 0 it is off by up to ~4e-4
// relative (a = -0.36: 3e-5 at x = 0.0016, 4e-4 at x = 2e-5), which the quadrature test below exposes.
TEST(PowerMoment, RealArgumentMatchesGslForPositiveExponents) {
    for (double a : {1e-7, 0.38, 1.0, 1.64, 3.5})
        for (double l0 : {0.1, 0.5, 3.0})
            for (double s : {1.0 / 4800, 1.0 / 63, 0.7, 5.0}) {
                const double expected = std::pow(s, -a) * gsl_sf_gamma_inc(a, s * l0);
                const complex got = power_moment(a, complex(s, 0.0), l0);
                EXPECT_NEAR(got.real(), expected, 1e-11 * std::abs(expected))
                    << "a=" << a << " l0=" << l0 << " s=" << s;
                EXPECT_NEAR(got.imag(), 0.0, 1e-11 * std::abs(expected));
            }
}

TEST(PowerMoment, RealArgumentMatchesQuadratureForAnyExponent) {
    for (double a : {-2.0, -1.3, -1.0, -0.36, -0.15, -1e-7, 0.0, 1e-7, 0.38})
        for (double l0 : {0.1, 0.5, 3.0})
            for (double s : {1.0 / 4800, 1.0 / 63, 0.7, 5.0}) {
                const double expected = by_quadrature(a, complex(s, 0.0), l0).real();
                const complex got = power_moment(a, complex(s, 0.0), l0);
                EXPECT_NEAR(got.real(), expected, 1e-10 * std::abs(expected))
                    << "a=" << a << " l0=" << l0 << " s=" << s;
            }
}

TEST(PowerMoment, ComplexArgumentMatchesQuadrature) {
    for (double a : {-1.0, -0.36, 0.0, 0.24, 0.38, 1.0, 1.75})
        for (double k : {1e-3, 0.05, 0.3, 2.0, 30.0})
            for (double l0 : {0.1, 1.0}) {
                const complex s(1.0 / 75, k);
                const complex expected = by_quadrature(a, s, l0);
                const complex got = power_moment(a, s, l0);
                EXPECT_LT(std::abs(got - expected), 1e-8 * std::abs(expected))
                    << "a=" << a << " k=" << k << " l0=" << l0;
            }
}

TEST(PowerMoment, ZeroLowerLimitJoinsTheTruncatedBranch) {
    // Gamma(a) s^{-a} = M(a, s; l0) + \int_0^{l0} l^{a-1} e^{-sl} dl, the last ~ l0^a/a - s l0^{a+1}/(a+1).
    const complex s(0.02, 0.4);
    const double l0 = 1e-6;
    for (double a : {0.38, 1.0, 2.5}) {
        const complex head = std::pow(l0, a) / a - s * std::pow(l0, a + 1) / (a + 1);
        EXPECT_LT(std::abs(power_moment(a, s, 0.0) - power_moment(a, s, l0) - head),
                  1e-12 * std::abs(power_moment(a, s, 0.0)));
    }
}

TEST(PowerMoment, DifferenceConvergesBelowZeroExponent) {
    // With l0 = 0 each term diverges for a <= 0, the difference does not (a > -1).
    const double s0 = 1.0 / 63;
    for (double a : {-0.37, -1e-9, 0.0, 0.25}) {
        const complex s1(s0, 0.1);
        auto re = [&](double l) { return std::pow(l, a - 1) * std::exp(-s0 * l) * (std::cos(0.1 * l) - 1); };
        auto im = [&](double l) { return -std::pow(l, a - 1) * std::exp(-s0 * l) * std::sin(0.1 * l); };
        const complex expected(
            ripples::test::integrate(re, 0, 50) + ripples::test::integrate(re, 50, INFINITY),
            ripples::test::integrate(im, 0, 50) + ripples::test::integrate(im, 50, INFINITY));
        const complex got = power_moment_difference(a, s1, s0, 0.0);
        EXPECT_LT(std::abs(got - expected), 1e-8 * std::abs(expected)) << "a=" << a;
    }
}

TEST(PowerMoment, ExpansionOfExpm1OverW) {
    for (complex w : {complex(1e-12, 0), complex(0.3, -0.2), complex(2.0, 1.0), complex(-1e-5, 1e-5)}) {
        const complex expected = std::abs(w) > 1e-3 ? (std::exp(w) - 1.0) / w : 1.0 + w / 2.0 + w * w / 6.0;
        EXPECT_LT(std::abs(ripples::math::expm1_over(w) - expected), 1e-13);
    }
}
