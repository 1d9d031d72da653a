// The calibration's tables: measured means where the bins measure them, the fitted law elsewhere.
#include "ripples/calibrate/fit.hpp"
#include "ripples/error.hpp"
#include "ripples/math/power_moment.hpp"
#include "ripples/calibrate/mean_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace ripples;

namespace {

// Hops log-uniform on [0.1, 1000] d (P0 ~ 1/l: alpha = 0, mu large), each with ejecta n = 0.5 l^0.3 and
// lag 2 l^0.1 up to a +-20 % alternation (a finite standard error), cot theta = 1.2 l^0.2 alike; hop k
// of N. Deterministic: the tests compare with known values, not with noise.
calibrate::Measurement power_law_hops(int N) {
    calibrate::Measurement m;
    for (int k = 0; k < N; ++k) {
        calibrate::Impact i;
        i.l = 0.1 * std::pow(1e4, (k + 0.5) / N);
        i.t = k;
        const double wiggle = k % 2 ? 1.2 : 0.8;
        i.cot = 1.2 * std::pow(i.l, 0.2) * wiggle;
        i.linked = 0.5 * std::pow(i.l, 0.3) * wiggle;
        i.lag_weight = 1;
        i.lag_sum = 2 * std::pow(i.l, 0.1) * wiggle;
        m.impacts.push_back(i);
    }
    m.phi0 = 1;
    return m;
}

calibrate::FitOptions options(double max_error) {
    calibrate::FitOptions o;
    o.bins = 20;
    o.bootstrap = 0;
    o.bin_max_error = max_error;
    return o;
}

std::size_t bin_of(const calibrate::Calibration& c, double l) {
    std::size_t best = 0;
    for (std::size_t b = 0; b < c.table.l.size(); ++b)
        if (std::abs(std::log(c.table.l[b] / l)) < std::abs(std::log(c.table.l[best] / l))) best = b;
    return best;
}

}  // namespace

// One grazing crossing (cot theta 2e4 in a bin of 1000 hops; the DEM's Earth run holds one of about
// 8000 in its bin of 21 at l = 1929 d) in the top bin:
// without the rule it sets that bin's mean; with it the bin takes the fitted law, and the bins
// that measure cot theta to 25 % keep their means.
TEST(CalibrateTable, GrazingCrossingGivesWayToTheFit) {
    calibrate::Measurement m = power_law_hops(20000);
    auto& grazing = m.impacts[m.impacts.size() - 300];
    grazing.cot = 2e4;
    const calibrate::Calibration raw = calibrate::calibrate(m, options(0));
    const calibrate::Calibration robust = calibrate::calibrate(m, options(0.25));
    const std::size_t b = bin_of(robust, grazing.l);
    const double law = robust.fit.cot_theta_1d * std::pow(robust.table.l[b], robust.fit.gamma_theta);
    EXPECT_GT(raw.table.cot_theta[b], 3 * law) << "the outlier must show in the raw table";
    EXPECT_DOUBLE_EQ(robust.table.cot_theta[b], law);
    EXPECT_EQ(robust.fitted_bins.cot_theta, 1u);
    // every other bin and column keeps the measured mean, the same as without the rule
    for (std::size_t k = 0; k < robust.table.l.size(); ++k) {
        EXPECT_DOUBLE_EQ(robust.table.n_up[k], raw.table.n_up[k]);
        EXPECT_DOUBLE_EQ(robust.table.eps[k], raw.table.eps[k]);
        if (k != b) {
            EXPECT_DOUBLE_EQ(robust.table.cot_theta[k], raw.table.cot_theta[k]);
        }
    }
    // and the measured means are the laws' bin averages (within the +-20 % alternation's imbalance)
    const std::size_t mid = bin_of(robust, 10.0);
    EXPECT_NEAR(robust.table.n_up[mid], 0.5 * std::pow(robust.table.l[mid], 0.3), 0.05 * robust.table.n_up[mid]);
}

// A bin with fewer than min_count hops holds the fitted laws; P0 there is the fit's average over the
// bin, not the density at its centre.
TEST(CalibrateTable, SparseBinsHoldTheFittedLaws) {
    calibrate::Measurement m = power_law_hops(4000);
    calibrate::Impact lone = m.impacts.back();  // a far hop, alone in the top bins
    lone.l = 1e5;
    lone.cot = 50;
    lone.linked = 40;
    m.impacts.push_back(lone);
    const calibrate::Calibration c = calibrate::calibrate(m, options(0.25));
    const std::size_t top = c.table.l.size() - 1;
    ASSERT_EQ(c.table.count[top], 1);
    const PowerLawTransport& f = c.fit;
    EXPECT_DOUBLE_EQ(c.table.cot_theta[top], f.cot_theta_1d * std::pow(c.table.l[top], f.gamma_theta));
    EXPECT_LT(c.table.n_up[top], 40.0);
    // the bin's edges: log bins from the shortest hop to the longest
    const double lo = m.impacts.front().l, ratio = std::pow(1e5 / lo, 1.0 / 20);
    const double a = 1e5 / ratio, z = 1e5, s = 1 / f.mu;
    const double mass = (math::power_moment(f.alpha, s, a).real() - math::power_moment(f.alpha, s, z).real()) /
                        math::power_moment(f.alpha, s, f.l_min).real();
    EXPECT_NEAR(c.table.P0[top], mass / (z - a), 1e-9 * mass / (z - a));
    EXPECT_EQ(c.fitted_bins.P0, c.fitted_bins.cot_theta);
}

TEST(CalibrateTable, MaxErrorMustBeFiniteAndPositive) {
    const calibrate::Measurement m = power_law_hops(1000);
    EXPECT_THROW(calibrate::calibrate(m, options(-0.1)), InputError);
    EXPECT_THROW(calibrate::calibrate(m, options(NAN)), InputError);
}

// Means scattered about a l^gamma by factors 1 + delta_b with sum delta_b = sum delta_b ln l_b = 0 (equal
// counts) solve the quasi-likelihood equations exactly: the fit returns the law to 1e-7, where a
// straight line through ln m_b is pulled 13 % low by the mean of ln(1 +- 0.5).
TEST(CalibrateTable, MeanLawFitHasNoLogBias) {
    const double a = 1.3, gamma = 0.2;
    const std::vector<double> l = {1, std::exp(1.0), std::exp(2.0), std::exp(3.0)}, delta = {0.5, -0.5, -0.5, 0.5},
                              count(4, 100.0);
    std::vector<double> mean;
    for (std::size_t b = 0; b < l.size(); ++b) mean.push_back(a * std::pow(l[b], gamma) * (1 + delta[b]));
    const calibrate::MeanLaw law = calibrate::fit_mean_law(l, mean, count, 20);
    EXPECT_NEAR(law.prefactor, a, 1e-7);
    EXPECT_NEAR(law.exponent, gamma, 1e-7);
    // a bin of 20 events pulls the law; bins of fewer events or a mean <= 0 are left out
    std::vector<double> l5 = l, mean5 = mean, count5 = count;
    l5.push_back(std::exp(4.0));
    mean5.push_back(0.5);
    count5.push_back(20);
    EXPECT_LT(calibrate::fit_mean_law(l5, mean5, count5, 20).exponent, gamma - 0.05);
    count5.back() = 19;
    EXPECT_NEAR(calibrate::fit_mean_law(l5, mean5, count5, 20).exponent, gamma, 1e-7);
    count5.back() = 100;
    mean5.back() = -0.5;
    EXPECT_NEAR(calibrate::fit_mean_law(l5, mean5, count5, 20).exponent, gamma, 1e-7);
    EXPECT_THROW(calibrate::fit_mean_law({1, 2}, {1, -1}, {100, 100}, 20), InputError);
}
