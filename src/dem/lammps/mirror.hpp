// The LAMMPS engine keeps a Simulation as a mirror of the run: the state LAMMPS integrated is
// copied in after each chunk of steps, so that the analyzers (analyzers.hpp) measure it exactly as
// they measure our own time step, and the mirror's wind column and surface are the ones the ranks'
// drag and crossings use.
#pragma once

#include "ripples/dem/simulation.hpp"

#include <cstdint>
#include <vector>

namespace ripples::dem {

struct ExternalEngineAccess {
    static Grains& grains(Simulation& s) { return s.g_; }
    static void set_clock(Simulation& s, double time, std::uint64_t steps) {
        s.time_ = time;
        s.steps_ = steps;
    }
    static std::vector<double>& phi(Simulation& s) { return s.coupling_.phi; }
    static std::vector<double>& plane_momentum(Simulation& s) { return s.plane_momentum_; }
    static void set_max_overlap(Simulation& s, double overlap) { s.max_overlap_ = overlap; }
    static std::uint64_t surface_every(const Simulation& s) { return s.surface_every_; }
    // Steps to the next wind update (Simulation::stable_wind_interval), from phi and the awake grains' beta.
    static std::uint64_t stable_wind_interval(const Simulation& s, const std::vector<double>& awake_beta) {
        return s.stable_wind_interval(awake_beta);
    }
    static std::uint64_t first_wind_interval(const Simulation& s) { return s.wind_every_; }
};

}  // namespace ripples::dem
