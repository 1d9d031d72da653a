// Subcommands of the ripples CLI; each registers its options and a callback on the app.
#pragma once

#include <CLI/CLI.hpp>

namespace ripples::cli {

void add_dispersion_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_splash_command(CLI::App& app);

}  // namespace ripples::cli
