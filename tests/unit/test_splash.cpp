// The splash automaton: random streams, exact conservation, reproducibility, the landing
// search, and flat-bed statistics that must reproduce the input laws (fixed seeds; tolerances
// are multiples of the measured standard errors).
#include "ripples/error.hpp"
#include "ripples/io/params.hpp"
#include "ripples/splash/automaton.hpp"
#include "ripples/splash/growth.hpp"
#include "ripples/splash/rng.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace ripples;
using namespace ripples::splash;

namespace {
TransportLaws planet(const std::string& name) { return io::load_params(test::params_path(name)).laws(); }

std::vector<double> sine_bed(const Automaton& a, double lambda, double amplitude) {
    std::vector<double> bed(a.cells());
    for (int i = 0; i < a.cells(); ++i) bed[i] = amplitude * std::cos(2 * M_PI / lambda * (i + 0.5) * a.dx());
    return bed;
}
}  // namespace

TEST(SplashRng, PhiloxKnownAnswers) {
    // Random123's known-answer vectors for Philox4x32-10.
    EXPECT_EQ(philox4x32_10({0, 0, 0, 0}, {0, 0}), (Block{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
    EXPECT_EQ(philox4x32_10({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, {0xffffffff, 0xffffffff}),
              (Block{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
    EXPECT_EQ(philox4x32_10({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, {0xa4093822, 0x299f31d0}),
              (Block{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

TEST(SplashRng, LanesMatchScalar) {
    const Stream s(12345, 7);
    std::uint32_t out[4][16];
    s.blocks<16>(1000, 3, out);
    for (int i = 0; i < 16; ++i) {
        const Block b = s.block(1000 + i, 3);
        for (int w = 0; w < 4; ++w) EXPECT_EQ(out[w][i], b[w]);
    }
}

TEST(Splash, BedPlusGrainsInFlightIsConservedExactly) {
    Settings s;
    s.length = 500;
    Automaton a(planet("earth.toml"), s);
    a.set_bed(sine_bed(a, 250, 3.0));
    const std::int64_t before = a.conserved_grains();
    a.run(2'000'000);
    EXPECT_EQ(a.conserved_grains(), before);
    EXPECT_GT(a.in_flight(), 0u);
}

TEST(Splash, SameSeedSameBed) {
    Settings s;
    s.length = 300;
    s.seed = 99;
    Automaton a(planet("venus.toml"), s), b(planet("venus.toml"), s);
    a.run(300'000);
    b.run(300'000);
    EXPECT_EQ(a.heights(), b.heights());
    s.seed = 100;
    Automaton c(planet("venus.toml"), s);
    c.run(300'000);
    EXPECT_NE(a.heights(), c.heights());
}

TEST(Splash, RestoredStateContinuesExactly) {
    Settings s;
    s.length = 400;
    Automaton a(planet("earth.toml"), s), b(planet("earth.toml"), s);
    a.set_bed(sine_bed(a, 200, 1.0));
    b.set_bed(sine_bed(b, 200, 1.0));
    a.run(250'000);
    b.run(100'000);
    Automaton c(planet("earth.toml"), s);
    c.restore(b.save());
    c.run(150'000);
    EXPECT_EQ(a.heights(), c.heights());
    EXPECT_EQ(a.events(), c.events());
    EXPECT_DOUBLE_EQ(a.time(), c.time());
}

TEST(Splash, ChunkedRunsEqualOneRun) {
    // The staged loop works on bed-refresh intervals; runs that stop inside one must continue it
    // exactly, for the default interval and for the strictly sequential automaton.
    for (const int refresh : {64, 7, 1}) {
        Settings s;
        s.length = 300;
        s.bed_refresh = refresh;
        Automaton a(planet("mars.toml"), s), b(planet("mars.toml"), s);
        a.set_bed(sine_bed(a, 150, 1.0));
        b.set_bed(sine_bed(b, 150, 1.0));
        a.run(200'003);
        for (const std::uint64_t chunk : {1u, 63u, 65u, 1000u, 129u, 198'745u}) b.run(chunk);
        EXPECT_EQ(a.events(), b.events()) << "refresh " << refresh;
        EXPECT_EQ(a.heights(), b.heights()) << "refresh " << refresh;
        EXPECT_EQ(a.conserved_grains(), b.conserved_grains()) << "refresh " << refresh;
    }
}

namespace {
// The same events on each vector build of the stage (AVX2, AVX-512 landings) and on the portable
// one, from the same bed: (heights, mode, bed grains + grains in flight) at the end.
struct StageRun {
    std::vector<double> heights;
    std::complex<double> mode;
    std::int64_t grains;
    bool operator==(const StageRun&) const = default;
};
StageRun run_stage(const std::string& isa, const Settings& s, const std::vector<double>& bed, double k,
                   std::uint64_t events) {
    EXPECT_TRUE(Automaton::request_stage_isa(isa)) << isa;
    Automaton a(planet("venus.toml"), s);
    a.set_bed(bed);
    a.track_mode(k);
    a.run(events);
    Automaton::request_stage_isa("avx512");
    return {a.heights(), a.mode(), a.conserved_grains()};
}
// The vector builds this CPU runs.
std::vector<std::string> vector_stages() {
    std::vector<std::string> isas;
    for (const char* isa : {"avx2", "avx512"})
        if (Automaton::request_stage_isa(isa)) isas.emplace_back(isa);
    Automaton::request_stage_isa("avx512");
    return isas;
}
}  // namespace

TEST(Splash, VectorStagesGiveTheSameBits) {
    const auto isas = vector_stages();
    if (isas.empty()) GTEST_SKIP() << "no vector stage on this CPU or build";
    Settings s;
    s.length = 400;
    const std::vector<double> bed = sine_bed(Automaton(planet("venus.toml"), s), 200, 2.0);
    const StageRun portable = run_stage("portable", s, bed, 2 * M_PI / 200, 400'000);
    for (const auto& isa : isas) EXPECT_EQ(run_stage(isa, s, bed, 2 * M_PI / 200, 400'000), portable) << isa;
}

TEST(Splash, VectorStagesGiveTheSameBitsOnALatticeShorterThanItsImages) {
    // 6 cells, fewer than the kPad = 16 images on each side: they wrap around the lattice more
    // than once, and the windowed landing reads them.
    const auto isas = vector_stages();
    if (isas.empty()) GTEST_SKIP() << "no vector stage on this CPU or build";
    Settings s;
    s.length = 6;
    s.resolution.dx = 1;
    const std::vector<double> bed{0.0, 0.4, 0.9, 0.5, 0.1, -0.2};
    const StageRun portable = run_stage("portable", s, bed, 2 * M_PI / 6, 100'000);
    for (const auto& isa : isas) EXPECT_EQ(run_stage(isa, s, bed, 2 * M_PI / 6, 100'000), portable) << isa;
}

TEST(Splash, RejectsBadBedRefresh) {
    for (const int refresh : {0, 65, -3}) {
        Settings s;
        s.bed_refresh = refresh;
        EXPECT_THROW(Automaton(planet("earth.toml"), s), InputError) << refresh;
    }
}

TEST(Splash, FastLandingMatchesReferenceWalk) {
    Settings s;
    s.length = 500;
    Automaton a(planet("earth.toml"), s);
    a.set_bed(sine_bed(a, 100, 5.0));
    std::mt19937_64 g(3);
    std::uniform_real_distribution<double> U(0, 1);
    for (int n = 0; n < 200000; ++n) {
        const double x = U(g) * 500, l0 = std::exp(U(g) * 10 - 3), cot = 0.3 + 5 * U(g);
        ASSERT_NEAR(a.hop_on_bed(x, l0, cot), a.hop_on_bed_reference(x, l0, cot), 1e-9 * (1 + l0))
            << "x=" << x << " l0=" << l0 << " cot=" << cot;
    }
}

TEST(Splash, HopChangeIsGeometric) {
    // On a bed of slope 0.01 (lambda >> hop) dl = cot (Z_up - Z_down) = -cot Z' l / (1 + cot Z').
    Settings s;
    s.length = 20000;
    s.resolution.quantum = 1e-4;
    Automaton a(planet("earth.toml"), s);
    a.set_bed(sine_bed(a, 20000, 20000 * 0.01 / (2 * M_PI)));
    // near x = 3 lambda/4 the bed rises with slope ~ +0.01
    const double x = 0.75 * 20000, l0 = 40, cot = 2;
    const double slope = (a.height_at(x + 1) - a.height_at(x - 1)) / 2;
    const double expected = l0 / (1 + cot * slope);
    EXPECT_NEAR(a.hop_on_bed(x, l0, cot), expected, 2e-3 * l0);
    EXPECT_LT(a.hop_on_bed(x, l0, cot), l0);  // shortened on the upwind face
}

namespace {
// Flat-bed event statistics, binned in ln l, against the laws themselves: n_up(l) and eps(l) of
// each impact's actual hop come from TransportLaws, not from the automaton's lookup tables.
struct Stats {
    static constexpr int kBins = 8;
    const TransportLaws* laws = nullptr;
    double edges[kBins + 1];
    double hops = 0, hop_sum = 0, hop_sq = 0;
    double below[kBins + 1] = {};  // count of hops below each edge
    double n_sum[kBins] = {}, law_sum[kBins] = {}, impacts[kBins] = {};
    double eps_sum[kBins] = {}, eps_law_sum[kBins] = {}, eps_law_sq[kBins] = {}, ejecta_count[kBins] = {};
    std::vector<double> pending;  // lags of the impact whose landed() comes next
    int bin(double l) const {
        for (int b = 0; b < kBins; ++b)
            if (l < edges[b + 1]) return b;
        return kBins - 1;
    }
    void landed(double, double, double l, int ejecta, double) {
        hops += 1;
        hop_sum += l;
        hop_sq += l * l;
        for (int e = 0; e <= kBins; ++e) below[e] += l < edges[e];
        const int b = bin(l);
        n_sum[b] += ejecta;
        law_sum[b] += laws->replacement_capacity(l);
        impacts[b] += 1;
        const double eps = laws->mean_lag(l);
        for (double lag : pending) {
            eps_sum[b] += lag;
            eps_law_sum[b] += eps;
            eps_law_sq[b] += eps * eps;
            ejecta_count[b] += 1;
        }
        pending.clear();
    }
    // called for each ejection of an impact before that impact's landed()
    void ejected(double, double eps, double) { pending.push_back(eps); }
};
}  // namespace

// On a flat bed the hop lengths, replacement capacity and lags reproduce the inputs.
TEST(SplashFlatBed, StatisticsReproduceTheLaws) {
    for (const char* name : {"earth.toml", "venus.toml"}) {
        const TransportLaws laws = planet(name);
        Settings s;
        s.length = 2000;
        s.resolution.quantum = 1e-6;  // a flat bed stays flat: Z changes by 1e-6 d per grain
        Automaton a(laws, s);
        Stats st;
        st.laws = &laws;
        const double lo = std::max(laws.support_lower(), 0.05), hi = 20 * laws.moments().mean_hop;
        for (int e = 0; e <= Stats::kBins; ++e)
            st.edges[e] = lo * std::pow(hi / lo, double(e) / Stats::kBins);
        const double n = 2'000'000;
        a.run(static_cast<std::uint64_t>(n), st);

        // mean hop: the sample mean against <l>, within 5 standard errors
        const double mean = st.hop_sum / st.hops, sd = std::sqrt(st.hop_sq / st.hops - mean * mean);
        EXPECT_NEAR(mean, laws.moments().mean_hop, 5 * sd / std::sqrt(st.hops)) << name;
        // CDF at the bin edges against \int P0, binomial standard errors
        for (int e = 1; e < Stats::kBins; ++e) {
            const double p = test::integrate([&](double l) { return laws.hop_length_pdf(l); },
                                             laws.support_lower(), st.edges[e]);
            EXPECT_NEAR(st.below[e] / st.hops, p, 5 * std::sqrt(p * (1 - p) / st.hops) + 2e-4)
                << name << " edge " << st.edges[e];
        }
        // ejecta per impact against n_up(l) of the law, per bin of the actual hop: Poisson standard
        // errors, plus 1 % for the regulation factor f = M_target / M (mean 1, fluctuating by ~1/sqrt(M)).
        for (int b = 0; b < Stats::kBins; ++b) {
            if (st.impacts[b] < 1000) continue;
            EXPECT_NEAR(st.n_sum[b], st.law_sum[b], 5 * std::sqrt(st.law_sum[b]) + 0.01 * st.law_sum[b])
                << name << " bin " << b;
        }
        // <n_up> = 1 over all impacts (Methods: the steady-state constraint)
        double ejecta = 0, count = 0;
        for (int b = 0; b < Stats::kBins; ++b) {
            ejecta += st.n_sum[b];
            count += st.impacts[b];
        }
        EXPECT_NEAR(ejecta / count, 1.0, 0.01) << name;
        // lags against eps(l) of the law: exponential, so the standard error of a mean of m lags
        // of means eps_i is sqrt(sum eps_i^2) / m
        for (int b = 0; b < Stats::kBins; ++b) {
            if (st.ejecta_count[b] < 1000) continue;
            EXPECT_NEAR(st.eps_sum[b] / st.ejecta_count[b], st.eps_law_sum[b] / st.ejecta_count[b],
                        5 * std::sqrt(st.eps_law_sq[b]) / st.ejecta_count[b])
                << name << " lag bin " << b;
        }
    }
}

TEST(SplashEnsemble, ResultsDoNotDependOnThreads) {
    splash::GrowthOptions o;
    o.lambda = 300;
    o.members = 3;
    o.max_members = 6;
    o.target_error = 1e-9;  // out of reach: both rounds run
    o.duration = 20;
    o.samples = 16;
    o.settings.resolution.quantum = 0.05;
    o.threads = 1;
    const auto a = splash::measure_growth(planet("earth.toml"), o);
    o.threads = 3;
    const auto b = splash::measure_growth(planet("earth.toml"), o);
    EXPECT_EQ(a.members.size(), 6u);
    EXPECT_FALSE(a.target_reached);
    EXPECT_EQ(a.sigma, b.sigma);
    EXPECT_EQ(a.c, b.c);
    EXPECT_EQ(a.events, b.events);
    EXPECT_GT(a.sigma_err, 0);
}

TEST(SplashEnsemble, StopsAtTheTargetError) {
    splash::GrowthOptions o;
    o.lambda = 300;
    o.members = 3;
    o.max_members = 30;
    o.target_error = 100;  // reached after the first round
    o.duration = 20;
    o.samples = 16;
    o.settings.resolution.quantum = 0.05;
    const auto r = splash::measure_growth(planet("earth.toml"), o);
    EXPECT_EQ(r.members.size(), 3u);
    EXPECT_TRUE(r.target_reached);
    EXPECT_GT(r.target, 0);
    EXPECT_LE(r.sigma_err, r.target);
}

// A pair on one stream: the half difference of +A and -A starts at exactly A, and with the
// bed's shot noise largely common it is less noisy than a single run (measured: the spread of
// sigma over members is ~1.7x smaller for Venus at lambda = 200 d).
TEST(SplashEnsemble, AntitheticPairStartsAtTheAmplitude) {
    splash::GrowthOptions o;
    o.lambda = 250;
    o.slope = 0.02;
    o.samples = 10;
    o.settings.resolution.quantum = 0.05;
    std::vector<std::pair<double, std::complex<double>>> series;
    const auto m = splash::grow_member(planet("earth.toml"), o, 0, 10, &series);
    ASSERT_FALSE(series.empty());
    const double amplitude = o.slope * o.lambda / (2 * M_PI);
    // the bed is rounded to whole quanta: the mode differs from A by at most one quantum
    EXPECT_NEAR(std::abs(series.front().second), amplitude, o.settings.resolution.quantum);
    EXPECT_GT(m.events, 0u);
    EXPECT_TRUE(std::isfinite(m.sigma));
}

TEST(SplashRelaxation, AvalanchesCapTheSlopeAndConserveGrains) {
    Settings s;
    s.length = 200;
    s.repose_slope = 0.6;
    Automaton a(planet("earth.toml"), s);
    std::vector<double> bed(a.cells(), 0.0);
    bed[100] = -30.0;  // a pit far steeper than the angle of repose
    a.set_bed(bed);
    const std::int64_t before = a.conserved_grains();
    a.run(200'000);
    EXPECT_EQ(a.conserved_grains(), before);
    const auto h = a.heights();
    for (int i = 0; i < a.cells(); ++i)
        EXPECT_LE(std::abs(h[i] - h[(i + 1) % a.cells()]), 0.6 * a.dx() + 1e-9) << i;
    EXPECT_GT(a.avalanche_moves(), 0u);
}

// The hop sampler against the law's moments, over a stratified sweep of u: the tail beyond the
// last body quantile is where a sampler goes wrong (interpolated linearly in u up to 45 mu, it
// put Earth's <l> +1 % and <l^2> +37 % off).
TEST(SplashLawTables, SampledHopMomentsMatchTheLaw) {
    for (const char* name : {"earth.toml", "mars.toml", "venus.toml"}) {
        const TransportLaws laws = planet(name);
        const LawTables tables(laws);
        const std::size_t n = std::size_t(1) << 22;
        double m1 = 0, m2 = 0, cot = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const Hop h = tables.sample_hop((static_cast<double>(i) + 0.5) / static_cast<double>(n));
            m1 += h.length / static_cast<double>(n);
            m2 += h.length * h.length / static_cast<double>(n);
            cot += h.cot_theta / static_cast<double>(n);
        }
        const double l1 = test::average(laws, [](double l) { return l; });
        const double l2 = test::average(laws, [](double l) { return l * l; });
        const double c1 = test::average(laws, [&](double l) { return laws.cot_impact_angle(l); });
        EXPECT_NEAR(m1 / l1, 1.0, 1e-3) << name;
        EXPECT_NEAR(m2 / l2, 1.0, 5e-3) << name;
        EXPECT_NEAR(cot / c1, 1.0, 1e-3) << name;
    }
}
