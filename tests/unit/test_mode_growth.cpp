#include "ripples/dem/mode_growth.hpp"
#include "ripples/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ripples::dem {
namespace {

// A bed Z = A e^{sigma t} cos(k (x - c t)) on 10 d bins, with white noise of rms `noise` per bin and
// snapshot and a decaying start-up disturbance of the mode (the transient the fit must skip).
io::SpaceTime synthetic_bed(double sigma, double c, double noise, std::uint64_t seed) {
    const double length = 400, lambda = 200, k = 2 * M_PI / lambda, bin = 10;
    io::SpaceTime s;
    for (int i = 0; i < 40; ++i) s.x.push_back((i + 0.5) * bin);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise);
    for (int j = 0; j <= 300; ++j) {
        const double t = j;
        s.t.push_back(t);
        for (double x : s.x) {
            const double transient = 1.5 * std::exp(-t / 5) * std::sin(k * x);
            s.z.push_back(
                static_cast<float>(std::exp(sigma * t) * std::cos(k * (x - c * t)) + transient + gauss(rng)));
        }
    }
    (void)length;
    return s;
}

TEST(ModeGrowth, RecoversSigmaAndSpeedWithHonestErrors) {
    const double sigma = 0.003, c = -0.3, k = 2 * M_PI / 200;
    std::vector<ModeFit> fits;
    double pull_sigma = 0, pull_c = 0;
    const int runs = 24;
    for (int r = 0; r < runs; ++r) {
        const ModeFit f = fit_mode(mode_series(synthetic_bed(sigma, c, 0.3, 100 + r), 2), k);
        EXPECT_GE(f.t_begin, 30.0);  // default skip: max(20, 10 % of 300)
        pull_sigma += std::pow((f.sigma - sigma) / f.sigma_err, 2) / runs;
        pull_c += std::pow((f.c - c) / f.c_err, 2) / runs;
        fits.push_back(f);
    }
    const EnsembleFit e = combine(fits);
    ASSERT_TRUE(e.errors_from_runs);
    EXPECT_LT(std::abs(e.sigma - sigma), 3 * e.sigma_err);
    EXPECT_LT(std::abs(e.c - c), 3 * e.c_err);
    // Resolution: a 3 % bias of sigma or c would stand out at 3 standard errors.
    EXPECT_LT(3 * e.sigma_err, 0.03 * sigma);
    EXPECT_LT(3 * e.c_err, 0.03 * std::abs(c));
    // Each run's own error describes its scatter (mean squared pull ~ 1; 24 runs: +-0.3 at 1 s.d.).
    EXPECT_GT(pull_sigma, 0.4);
    EXPECT_LT(pull_sigma, 2.0);
    EXPECT_GT(pull_c, 0.4);
    EXPECT_LT(pull_c, 2.0);
}

TEST(ModeGrowth, SkipsTheTransientAndStopsAtTheLinearRegime) {
    const double k = 2 * M_PI / 200;
    const io::SpaceTime s = synthetic_bed(0.003, -0.3, 0.0, 1);
    FitWindow none;
    none.skip_time = 0;
    const ModeFit biased = fit_mode(mode_series(s, 2), k, none);
    const ModeFit f = fit_mode(mode_series(s, 2), k);
    EXPECT_NEAR(f.sigma, 0.003, 1e-5);
    EXPECT_NEAR(f.c, -0.3, 1e-4);
    EXPECT_GT(std::abs(biased.sigma - 0.003), 1e-4)
        << biased.sigma;  // the start-up disturbance, left in, biases the fit
    FitWindow tight;
    tight.max_slope = 0.05;  // k A e^{sigma t} = 0.05 at t = 154
    EXPECT_LT(fit_mode(mode_series(s, 2), k, tight).t_end, 155.0);
    EXPECT_THROW(mode_series(s, 21), InputError);
    tight.skip_time = 200;
    EXPECT_THROW(fit_mode(mode_series(s, 2), k, tight), InputError);
}

}  // namespace
}  // namespace ripples::dem

namespace ripples::dem {
namespace {

// Impacts and lift-offs drawn with densities phi0 [1 + Re(F k Z^(t) e^{ikx})] for known F: the
// estimator returns F within its standard errors, and A(l) = F_down in every hop bin when the hop
// lengths do not depend on the bed.
TEST(ModeGrowth, FluxModulationsRecoverKnownRates) {
    const double L = 400, k = 2 * M_PI / 200, sigma = 0.002, c = -0.3;
    const std::complex<double> F_down(1.2, 0.8), F_up(-0.5, 1.5);
    ModeSeries s;
    for (int j = 0; j <= 300; ++j) {
        s.t.push_back(j);
        s.mode.push_back(1.5 * std::exp(std::complex<double>(sigma, -k * c) * double(j)));
    }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(0, 1);
    calibrate::EventLog log;
    log.length = L;
    auto draw_x = [&](double t, std::complex<double> F) {
        const std::complex<double> m = F * k * 1.5 * std::exp(std::complex<double>(sigma, -k * c) * t);
        for (;;) {
            const double x = U(rng) * L;
            if (U(rng) * (1 + std::abs(m)) < 1 + std::real(m * std::polar(1.0, k * x))) return x;
        }
    };
    // Impacts ending hops of lengths drawn independently of the bed (so every hop length is
    // modulated alike: A(l) = F_down); in a second log, lift-offs alone.
    calibrate::EventLog ups;
    ups.length = L;
    for (std::uint64_t g = 0; g < 60000; ++g) {
        const double t = 5 + U(rng) * 290;
        const double x_down = draw_x(t, F_down), l = std::exp(U(rng) * std::log(300.0));
        log.crossings.push_back({g, t - 1, x_down - l, 0.7, 1, 1, +1});
        log.crossings.push_back({g, t, x_down, 0.7, 1, -1, -1});
        ups.crossings.push_back({g, t, draw_x(t, F_up), 0.7, 1, 1, +1});
    }
    const FluxModulations f = flux_modulations(log, s, k, 10, 290, 4);
    EXPECT_NEAR(f.impacts.value.real(), F_down.real(), 3 * f.impacts.err);
    EXPECT_NEAR(f.impacts.value.imag(), F_down.imag(), 3 * f.impacts.err);
    const FluxModulations u = flux_modulations(ups, s, k, 10, 290, 4);
    EXPECT_NEAR(u.liftoffs.value.real(), F_up.real(), 3 * u.liftoffs.err);
    EXPECT_NEAR(u.liftoffs.value.imag(), F_up.imag(), 3 * u.liftoffs.err);
    EXPECT_LT(f.impacts.err, 0.1);  // resolves 10 % of |F|
    ASSERT_EQ(f.by_hop.size(), 4u);
    for (const Modulation& a : f.by_hop) {
        ASSERT_GT(a.events, 5000u);
        EXPECT_NEAR(a.value.real(), F_down.real(), 3 * a.err);
        EXPECT_NEAR(a.value.imag(), F_down.imag(), 3 * a.err);
    }
}

}  // namespace
}  // namespace ripples::dem
