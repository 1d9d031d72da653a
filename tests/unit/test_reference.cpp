// The dispersion relation against reference files, one per planet and lag model (LAMMPS
// force-style tests): sigma and c at fixed wavelengths, evaluated independently of libripples by
// tests/reference/dispersion_reference.py (QUADPACK quadrature of the SI formula, written out
// from the paper). Rerun that script, not this test, to regenerate them.
#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/io/params.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace ripples;

namespace {
const double kLambdas[] = {10, 20, 50, 100, 150, 200, 300, 500, 1000, 3000, 10000, 1e5};
// The closed form (first-order lag) agrees with the independent quadrature to 1e-8 at every
// wavelength; the Filon-Legendre path (exact lag transforms) to its own accuracy, ~3e-8 at 10 d.
double tolerance(dispersion::LagModel lag) { return lag == dispersion::LagModel::first_order ? 1e-8 : 2e-7; }

void check_reference(const std::string& planet, dispersion::LagModel lag) {
    const std::string file = std::string(RIPPLES_SOURCE_DIR) + "/tests/reference/dispersion_" + planet + "_" +
                             dispersion::to_string(lag) + ".csv";
    const dispersion::DispersionRelation rel(io::load_params(test::params_path(planet + ".toml")).laws(),
                                             {.lag = lag});
    std::ifstream in(file);
    ASSERT_TRUE(in) << "missing reference file " << file;
    std::string line;
    int rows = 0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line.rfind("lambda", 0) == 0) continue;
        std::istringstream row(line);
        double lambda, sigma, c;
        char comma;
        row >> lambda >> comma >> sigma >> comma >> c;
        const auto m = rel.at_wavelength(lambda);
        const double scale = std::hypot(sigma / m.k, c);
        EXPECT_NEAR(m.sigma / m.k, sigma / m.k, tolerance(lag) * scale) << planet << " lambda=" << lambda;
        EXPECT_NEAR(m.c, c, tolerance(lag) * scale) << planet << " lambda=" << lambda;
        ++rows;
    }
    EXPECT_EQ(rows, static_cast<int>(std::size(kLambdas)));
}
}  // namespace

TEST(Reference, Mars) { check_reference("mars", dispersion::LagModel::first_order); }
TEST(Reference, Earth) { check_reference("earth", dispersion::LagModel::first_order); }
TEST(Reference, Titan) { check_reference("titan", dispersion::LagModel::first_order); }
TEST(Reference, Venus) { check_reference("venus", dispersion::LagModel::first_order); }
TEST(Reference, EarthExponentialLag) { check_reference("earth", dispersion::LagModel::exponential); }
TEST(Reference, VenusExponentialLag) { check_reference("venus", dispersion::LagModel::exponential); }
