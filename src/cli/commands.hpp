// Subcommands of the ripples CLI; each registers its options and a callback on the app.
#pragma once

#include "ripples/dem/run.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ripples::cli {

// How a sweep is spread over processes: one process by default; ripples-mpi sets its rank,
// size and a gather that brings every rank's rows to rank 0.
struct Distribution {
    int rank = 0, size = 1;
    bool mpi = false;  // ripples-mpi
    std::function<void(std::vector<std::string>& rows)> gather;
    // `dem --engine lammps` on the ranks (ripples-mpi built with LAMMPS); unset elsewhere.
    std::function<dem::RunSummary(const dem::RunOptions&)> lammps_dem;
};
Distribution& distribution();

void add_dispersion_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_splash_command(CLI::App& app);
void add_calibrate_command(CLI::App& app, int argc, char** argv);
void add_dem_command(CLI::App& app, int argc, char** argv);
void add_impact_command(CLI::App& app, int argc, char** argv);
void add_growth_command(CLI::App& app, int argc, char** argv);

// --seed: a whole number in [0, 2^63), refused otherwise (no wrap-around of negative or larger values).
CLI::Option* add_seed_option(CLI::App* app, std::uint64_t& seed, const std::string& help);

}  // namespace ripples::cli
