// Automaton against the linear theory (issue 3, items 1, 3, 4). Seconds each in Release;
// kept out of the sanitizer pass (label "physics").
#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/dispersion/summary.hpp"
#include "ripples/io/params.hpp"
#include "ripples/splash/fluxes.hpp"
#include "ripples/splash/growth.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace ripples;

namespace {
TransportLaws planet(const std::string& name) {
    return io::load_params(std::string(RIPPLES_SOURCE_DIR) + "/params/" + name).laws();
}
dispersion::Mode theory(const TransportLaws& laws, double lambda) {
    return dispersion::DispersionRelation(laws, {.lag = dispersion::LagModel::exponential}).at_wavelength(lambda);
}
}  // namespace

// The sharpest test of the rules: on a frozen sinusoidal bed the measured impact and ejection
// flux modulations equal SI eqs. Fup and Omega(k) (exponential lag) within 3 %.
TEST(SplashPhysics, FrozenBedFluxModulationsMatchTheory) {
    for (const char* name : {"earth.toml", "venus.toml", "mars.toml"}) {
        const TransportLaws laws = planet(name);
        splash::Settings s;
        s.length = 1000;
        const auto f = splash::measure_flux_modulation(laws, s, 250, 0.04, 40'000'000);
        const auto m = theory(laws, 250);
        EXPECT_LT(f.flux_down_err, 0.01 * std::abs(m.flux_down)) << name << ": the test must resolve 1 %";
        EXPECT_LT(std::abs(f.flux_down - m.flux_down), 0.03 * std::abs(m.flux_down)) << name;
        EXPECT_LT(std::abs(f.flux_up - m.flux_up), 0.03 * std::abs(m.flux_up)) << name;
        std::printf("%s: |dF_down|/|F| = %.4f, |dF_up|/|F| = %.4f (standard errors %.4f, %.4f)\n", name,
                    std::abs(f.flux_down - m.flux_down) / std::abs(m.flux_down),
                    std::abs(f.flux_up - m.flux_up) / std::abs(m.flux_up), f.flux_down_err / std::abs(m.flux_down),
                    f.flux_up_err / std::abs(m.flux_up));
    }
}

// The homogeneous regulation of the grains in flight does not bias the modes k != 0 at the default
// number in flight: Omega = F_down - F_up (the sensitive difference; Venus, where rho_n is small)
// does not change when the number in flight grows four-fold beyond the default.
TEST(SplashPhysics, RegulationDoesNotBiasTheModes) {
    const TransportLaws laws = planet("venus.toml");
    splash::Settings normal, dense;
    normal.length = dense.length = 1000;
    dense.flight_density = 4 * normal.flight_density;
    const auto a = splash::measure_flux_modulation(laws, normal, 500, 0.02, 30'000'000);
    const auto b = splash::measure_flux_modulation(laws, dense, 500, 0.02, 30'000'000);
    const double se = std::hypot(a.omega_err, b.omega_err);
    const auto omega_a = a.omega, omega_b = b.omega;
    std::printf("Omega default %.4f%+.4fi, dense %.4f%+.4fi, combined standard error %.4f\n", omega_a.real(), omega_a.imag(),
                omega_b.real(), omega_b.imag(), se);
    EXPECT_LT(std::abs(omega_a - omega_b), 4 * se);
    // and both agree with SI eq. Omega(k)
    const auto m = theory(laws, 500);
    EXPECT_LT(std::abs(omega_a - m.omega_over_kphi), 4 * a.omega_err + 0.03 * std::abs(m.omega_over_kphi));
}

// Growth of a sinusoidal bed: sigma and c within the agreement bounds.
TEST(SplashPhysics, GrowthRateAndSpeedMatchTheory) {
    const TransportLaws laws = planet("earth.toml");
    const auto rel = dispersion::DispersionRelation(laws, {.lag = dispersion::LagModel::exponential});
    const double sigma_max = *dispersion::summarize(rel).sigma_max;
    splash::GrowthOptions o;
    o.lambda = 400;
    o.members = 6;
    o.target_error = 0;  // one round: a fixed cost
    o.threads = 2;
    o.duration = 250;
    const auto r = splash::measure_growth(laws, o);
    const auto m = theory(laws, 400);
    EXPECT_LT(std::abs(r.sigma - m.sigma), 0.15 * sigma_max) << r.sigma << " vs " << m.sigma;
    EXPECT_LT(std::abs(r.c - m.c), 0.05) << r.c << " vs " << m.c;
    EXPECT_LT(r.sigma_err, 0.1 * sigma_max);
}
