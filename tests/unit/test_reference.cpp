// Regression against reference files, one per planet (LAMMPS force-style tests): sigma and c
// at fixed wavelengths, as computed when the file was made. Regenerate after an intended
// change with  RIPPLES_UPDATE_REFERENCE=1 ./ripples_unit_tests --gtest_filter='Reference*'
#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/io/params.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace ripples;

namespace {
const double kLambdas[] = {10, 20, 50, 100, 150, 200, 300, 500, 1000, 3000, 10000, 1e5};
// Within each method's own accuracy: the closed form is exact to rounding, the quadrature path
// (used for exact lag transforms) to ~1e-7, so a change of method details moves it at that level.
double tolerance(dispersion::LagModel lag) { return lag == dispersion::LagModel::first_order ? 1e-10 : 1e-6; }

void check_reference(const std::string& planet, dispersion::LagModel lag) {
    const std::string file = std::string(RIPPLES_SOURCE_DIR) + "/tests/reference/dispersion_" + planet + "_" +
                             dispersion::to_string(lag) + ".csv";
    const dispersion::DispersionRelation rel(io::load_params(test::params_path(planet + ".toml")).laws(), {.lag = lag});
    if (std::getenv("RIPPLES_UPDATE_REFERENCE")) {
        std::ofstream out(file);
        out << "# reference dispersion relation, params/" << planet << ".toml, lag " << dispersion::to_string(lag)
            << "; units: lambda d, sigma phi0/d, c phi0\nlambda,sigma,c\n";
        out.precision(17);
        for (double l : kLambdas) {
            const auto m = rel.at_wavelength(l);
            out << l << ',' << m.sigma << ',' << m.c << '\n';
        }
        return;
    }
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
