// Automaton against the linear theory, in standard errors: a measured value passes within 3 of
// its standard errors (the theory is exact, so the measurement's error is the combined one);
// each test also asks for errors small enough that a 3 % bias would show. Seconds each in
// Release; kept out of the sanitizer pass (label "physics").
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
    return dispersion::DispersionRelation(laws, {.lag = dispersion::LagModel::exponential})
        .at_wavelength(lambda);
}
}  // namespace

// The sharpest test of the rules: on a frozen sinusoidal bed the measured impact and ejection
// flux modulations equal SI eqs. Fup and Omega(k) (exponential lag).
TEST(SplashPhysics, FrozenBedFluxModulationsMatchTheory) {
    for (const char* name : {"earth.toml", "venus.toml", "mars.toml"}) {
        const TransportLaws laws = planet(name);
        splash::Settings s;
        s.length = 1000;
        const auto f = splash::measure_flux_modulation(laws, s, 250, 0.04, 40'000'000);
        const auto m = theory(laws, 250);
        EXPECT_LT(f.flux_down_err, 0.01 * std::abs(m.flux_down))
            << name << ": the test must resolve 3 % at 3 standard errors";
        EXPECT_LT(f.flux_up_err, 0.01 * std::abs(m.flux_up)) << name;
        EXPECT_LT(std::abs(f.flux_down - m.flux_down), 3 * f.flux_down_err) << name;
        EXPECT_LT(std::abs(f.flux_up - m.flux_up), 3 * f.flux_up_err) << name;
        std::printf("%s: |dF_down| = %.2f, |dF_up| = %.2f standard errors\n", name,
                    std::abs(f.flux_down - m.flux_down) / f.flux_down_err,
                    std::abs(f.flux_up - m.flux_up) / f.flux_up_err);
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
    std::printf("Omega default %.4f%+.4fi, dense %.4f%+.4fi, combined standard error %.4f\n", omega_a.real(),
                omega_a.imag(), omega_b.real(), omega_b.imag(), se);
    EXPECT_LT(std::abs(omega_a - omega_b), 3 * se);
    // and both agree with SI eq. Omega(k)
    const auto m = theory(laws, 500);
    EXPECT_LT(std::abs(omega_a - m.omega_over_kphi), 3 * a.omega_err);
    // Omega is a small difference of fluxes: at 3e7 events its error is ~5 % of |Omega|.
    EXPECT_LT(a.omega_err, 0.06 * std::abs(m.omega_over_kphi));
}

// Growth of a sinusoidal bed at lambda = 400 d, where c = -0.043 phi0: sigma and c within 3 standard
// errors, and errors small enough that c = 0 or sigma off by 10 % could not pass.
TEST(SplashPhysics, GrowthRateAndSpeedMatchTheory) {
    const TransportLaws laws = planet("earth.toml");
    splash::GrowthOptions o;
    o.lambda = 400;
    o.members = 8;
    o.target_error = 0;  // one round: a fixed cost
    o.threads = 2;
    o.duration = 250;
    const auto r = splash::measure_growth(laws, o);
    const auto m = theory(laws, 400);
    std::printf("sigma %.4e +- %.1e (theory %.4e), c %+.4f +- %.4f (theory %+.4f)\n", r.sigma, r.sigma_err,
                m.sigma, r.c, r.c_err, m.c);
    EXPECT_LT(r.sigma_err, 0.1 / 3 * std::abs(m.sigma));
    EXPECT_LT(r.c_err, 0.3 / 3 * std::abs(m.c));
    EXPECT_LT(std::abs(r.sigma - m.sigma), 3 * r.sigma_err) << r.sigma << " vs " << m.sigma;
    EXPECT_LT(std::abs(r.c - m.c), 3 * r.c_err) << r.c << " vs " << m.c;
}
