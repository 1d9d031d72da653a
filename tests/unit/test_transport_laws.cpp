// TransportLaws: normalisation, moments, tabulated interpolation, and rejection of bad laws.
#include "ripples/error.hpp"
#include "ripples/io/params.hpp"
#include "ripples/transport_laws.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace ripples;

namespace {
PowerLawTransport earth() { return {750, 0.0, 0.1, 0.4, 0.25, 1.0, 0.24, 0.95}; }
PowerLawTransport venus() { return {63, 0.38, 0.0, 0.18, 0.15, 1.0, 0.07, 3.0}; }

TransportTable sample(const TransportLaws& laws, double lo, double hi, int n) {
    TransportTable t;
    for (int i = 0; i < n; ++i) {
        const double l = lo * std::pow(hi / lo, double(i) / (n - 1));
        t.l.push_back(l);
        t.P0.push_back(3.0 * laws.hop_length_pdf(l));  // unnormalised on purpose
        t.n_up.push_back(1.1 * laws.replacement_capacity(l));
        t.eps.push_back(laws.mean_lag(l));
        t.cot_theta.push_back(laws.cot_impact_angle(l));
    }
    return t;
}
}  // namespace

TEST(TransportLaws, PowerLawsAreNormalised) {
    for (const auto& p : {earth(), venus()}) {
        const TransportLaws laws = TransportLaws::power_law(p);
        EXPECT_NEAR(test::average(laws, [](double) { return 1.0; }), 1.0, 1e-9);
        EXPECT_NEAR(test::average(laws, [&](double l) { return laws.replacement_capacity(l); }), 1.0, 1e-9);
    }
}

TEST(TransportLaws, PowerLawMomentsMatchQuadrature) {
    for (const auto& p : {earth(), venus()}) {
        const TransportLaws laws = TransportLaws::power_law(p);
        const FlatBedMoments& m = laws.moments();
        EXPECT_NEAR(m.mean_hop, test::average(laws, [](double l) { return l; }), 1e-8 * m.mean_hop);
        EXPECT_NEAR(m.mean_lag, test::average(laws, [&](double l) { return laws.mean_lag(l); }),
                    1e-8 * m.mean_lag);
        const double cn = test::average(
            laws, [&](double l) { return laws.cot_impact_angle(l) * laws.replacement_capacity(l); });
        const double ecn = test::average(laws, [&](double l) {
            return laws.mean_lag(l) * laws.cot_impact_angle(l) * laws.replacement_capacity(l);
        });
        EXPECT_NEAR(m.mean_cot_theta_n, cn, 1e-8 * cn);
        EXPECT_NEAR(m.eps_theta, ecn / cn, 1e-8 * m.eps_theta);
    }
}

TEST(TransportLaws, EarthMeanHopIsAboutOneHundredGrains) {
    // Methods: mu is chosen so that <l> matches the DEM (Earth ~ 100 d), mean lag ~ 2 d (Fig. 3).
    const TransportLaws laws = TransportLaws::power_law(earth());
    const FlatBedMoments& m = laws.moments();
    EXPECT_GT(m.mean_hop, 80);
    EXPECT_LT(m.mean_hop, 110);
    EXPECT_NEAR(m.mean_lag, 2.0, 0.2);
}

TEST(TransportLaws, SlopesAreDerivatives) {
    const TransportLaws laws = TransportLaws::power_law(earth());
    for (double l : {0.3, 5.0, 400.0}) {
        const double h = 1e-6 * l;
        EXPECT_NEAR(laws.replacement_capacity_slope(l),
                    (laws.replacement_capacity(l + h) - laws.replacement_capacity(l - h)) / (2 * h), 1e-6);
        EXPECT_NEAR(laws.mean_lag_slope(l), (laws.mean_lag(l + h) - laws.mean_lag(l - h)) / (2 * h), 1e-6);
    }
}

TEST(TransportLaws, TablesReproduceTheLawsTheyWereSampledFrom) {
    const TransportLaws laws = TransportLaws::power_law(earth());
    const TransportLaws tab = TransportLaws::tabulated(sample(laws, 0.1, 30000, 120));
    EXPECT_NEAR(tab.moments().raw_mean_replacement, 1.1, 1e-3);
    for (double l : {0.13, 2.7, 95.0, 1234.0}) {
        EXPECT_NEAR(tab.hop_length_pdf(l), laws.hop_length_pdf(l), 1e-4 * laws.hop_length_pdf(l)) << l;
        EXPECT_NEAR(tab.replacement_capacity(l), laws.replacement_capacity(l),
                    1e-4 * laws.replacement_capacity(l));
        EXPECT_NEAR(tab.mean_lag(l), laws.mean_lag(l),
                    1e-9 * laws.mean_lag(l));  // exact power law in log-log
        EXPECT_NEAR(tab.replacement_capacity_slope(l), laws.replacement_capacity_slope(l),
                    1e-3 * std::abs(laws.replacement_capacity_slope(l)));
    }
    EXPECT_NEAR(tab.moments().mean_hop, laws.moments().mean_hop, 1e-4 * laws.moments().mean_hop);
    EXPECT_EQ(tab.hop_length_pdf(0.05), 0.0);
    EXPECT_EQ(tab.hop_length_pdf(40000), 0.0);
}

TEST(TransportLaws, ColumnsWithZerosInterpolateLinearly) {
    TransportTable t{{1, 2, 4, 8}, {1, 0.5, 0, 0.1}, {0.5, 1, 1.5, 2}, {1, 1, 1, 1}, {1, 1, 1, 1}, {}};
    const TransportLaws laws = TransportLaws::tabulated(t);
    EXPECT_GE(laws.hop_length_pdf(3.0), 0.0);
    EXPECT_TRUE(std::isfinite(laws.moments().mean_hop));
}

namespace {
void expect_rejected(PowerLawTransport p, const std::string& key, const std::string& fragment) {
    try {
        TransportLaws::power_law(p);
        FAIL() << "accepted " << key;
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), key);
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}
}  // namespace

TEST(TransportLaws, RejectsBadPowerLaws) {
    auto p = earth();
    p.mu = -3;
    expect_rejected(p, "transport.mu", "> 0");
    p = earth();
    p.mu = NAN;
    expect_rejected(p, "transport.mu", "finite");
    p = earth();
    p.mu = INFINITY;
    expect_rejected(p, "transport.mu", "finite");
    p = earth();
    p.l_min = 0;
    expect_rejected(p, "transport.l_min", "alpha <= 0");
    p = earth();
    p.cot_theta_1d = 0;
    expect_rejected(p, "transport.cot_theta_1d", "> 0");
    p = venus();
    p.gamma_n = -0.5;  // alpha + gamma_n < 0 with l_min = 0: <n_up> diverges
    expect_rejected(p, "transport.gamma_n", "diverges");
    p = venus();
    p.gamma_theta = -0.9;
    expect_rejected(p, "transport.gamma_theta", "diverges");
}

TEST(TransportLaws, RejectsBadTables) {
    TransportTable t{{1, 2, 4}, {1, 0.5, 0.2}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {}};
    auto bad = t;
    bad.l = {1, 1, 4};
    EXPECT_THROW(TransportLaws::tabulated(bad), InputError);
    bad = t;
    bad.P0 = {0, 0, 0};
    EXPECT_THROW(TransportLaws::tabulated(bad), InputError);
    bad = t;
    bad.cot_theta = {1, -1, 1};
    EXPECT_THROW(TransportLaws::tabulated(bad), InputError);
    bad = t;
    bad.eps = {1, NAN, 1};
    EXPECT_THROW(TransportLaws::tabulated(bad), InputError);
    bad = t;
    bad.n_up = {1, 1};
    EXPECT_THROW(TransportLaws::tabulated(bad), InputError);
}

TEST(TransportLaws, LagTransforms) {
    const auto e = lag_transform(LagShape::exponential, 0.1, 2.0, 0.5);
    EXPECT_NEAR(std::abs(e.value - 1.0 / std::complex<double>(1.0, 0.2)), 0.0, 1e-15);
    const auto f = lag_transform(LagShape::fixed, 0.1, 2.0, 0.5);
    EXPECT_NEAR(std::abs(f.value - std::polar(1.0, -0.2)), 0.0, 1e-15);
    // slope = d chi/d eps * d eps/dl
    const double h = 1e-6;
    const auto e2 = lag_transform(LagShape::exponential, 0.1, 2.0 + h * 0.5, 0.5);
    EXPECT_LT(std::abs((e2.value - e.value) / h - e.slope), 1e-6);
}
