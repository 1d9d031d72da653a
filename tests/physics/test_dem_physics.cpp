// DEM in steady transport: the stress balance and the threshold; the bed mode of a frozen bed.
// Minutes in Release; kept out of the sanitizer pass (label "physics").
#include "ripples/dem/mode_growth.hpp"
#include "ripples/dem/run.hpp"
#include "ripples/io/netcdf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

using namespace ripples::dem;

namespace {
RunOptions options(const Conditions& c, double length, double time, const std::string& name) {
    RunOptions o;
    o.config.conditions = c;
    o.config.bed.length = length;
    o.config.stress_planes = {2, 5, 10, 20};
    o.config.sleep.enabled = true;  // the resting rule (--sleep) keeps these runs short enough for CI
    o.time = time;
    o.progress = false;
    o.out = ::testing::TempDir() + "ripples_dem_" + name;
    std::filesystem::remove_all(o.out);
    return o;
}
}  // namespace

// Venus conditions (Table M1), the run of validation/dem_transport: tau_fluid + tau_grains + the
// storage (the x-momentum gained by the fluid and grains above the plane over the window) =
// rho_f u*^2 within 2 % at every plane 2-20 d above the surface, averaged over 750 sqrt(d/g)
// while the wind is still adjusting (without the storage 3 %: the column above decelerates; with
// it 4e-7 at 20 d, 1.5 % at 2 d); transport is sustained.
TEST(DemSteadyTransport, StressBalanceVenus) {
    RunOptions o = options({50, 40, 0.036}, 300, 1500, "venus");
    o.average_after = 750;
    const RunSummary s = run_dem(o);
    EXPECT_GT(s.moving_grains_per_area, 0.005);
    EXPECT_LT(s.stress_balance_max_deviation, 0.02);
    EXPECT_LT(s.max_overlap, 0.05);
    EXPECT_LT(s.momentum_imbalance, 1e-9);
}

// Far below threshold (Theta = 0.006 at Earth's density ratio) the launched grains stop and
// transport dies: nothing above the crossing plane in the second half of the run.
TEST(DemSteadyTransport, TransportDiesBelowThreshold) {
    RunOptions o = options({2000, 10, 0.006}, 100, 150, "below");
    o.config.wind_start = 1.0;
    const RunSummary s = run_dem(o);
    EXPECT_EQ(s.moving_grains_per_area, 0.0);
    EXPECT_LT(s.mass_flux, 1e-6);
}

namespace {
// The rows of mode.csv (comment lines and the column line skipped).
std::vector<std::vector<double>> read_mode_rows(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#' || line[0] == 't') continue;
        std::vector<double> row;
        std::stringstream fields(line);
        for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
        rows.push_back(row);
    }
    return rows;
}
}  // namespace

// A settled bed without wind keeps the sinusoid it was built with: the mode that mode.csv reports
// is A e^{0i} (cos k x, phase 0 at x = 0) times the coarse-graining's sinc(k bin / 2), within 3
// noise units of the settled bed's roughness (the rms |Z^| of the neighbouring modes, which the
// random packing sets). The same Z^ as `ripples growth` computes from surface.nc. Fails if the
// bed's amplitude is not the settled one (the lattice compacts by 0.72: 11 noise units) or the
// cells' phase reference is off by half a bin (0.52 rad: 9 noise units at this bed).
TEST(DemMode, FrozenBedGivesTheImposedMode) {
    RunOptions o = options({50, 40, 0.036}, 480, 2, "frozen");
    o.config.bed.depth = 5;
    o.config.sleep.enabled = false;
    o.config.wind = false;
    o.config.bed.wavelength = 120;
    o.config.bed.amplitude = 2;
    o.snapshot_interval = 0.5;
    run_dem(o);
    const auto rows = read_mode_rows(o.out + "/mode.csv");
    ASSERT_GE(rows.size(), 3u);
    const std::complex<double> zk(rows.back()[1], rows.back()[2]);
    const ripples::io::SpaceTime surface = ripples::io::read_spacetime(o.out + "/surface.nc");
    const int n = 4;
    const auto series = mode_series(surface, n);
    EXPECT_NEAR(std::abs(series.mode.back() - zk), 0.0, 1e-5 * std::abs(zk))
        << "mode.csv and surface.nc disagree";
    double noise = 0;
    int count = 0;
    for (int m : {1, 2, 3, 5, 6, 7, 9, 10, 11}) {
        noise += std::norm(mode_series(surface, m).mode.back());
        ++count;
    }
    noise = std::sqrt(noise / count);
    const double k = 2 * std::numbers::pi / 120, bin = o.config.surface_bin;
    const double expected = 2.0 * std::sin(0.5 * k * bin) / (0.5 * k * bin);
    std::printf("Z^ = %.4f%+.4fi, expected %.4f, noise %.4f d\n", zk.real(), zk.imag(), expected, noise);
    EXPECT_LT(noise, 0.1) << "the settled bed's roughness must leave the test able to see 5 %";
    EXPECT_NEAR(zk.real(), expected, 3 * noise);
    EXPECT_NEAR(zk.imag(), 0.0, 3 * noise);
    EXPECT_EQ(rows.back()[5], 0.0) << "no impacts without wind";
}
