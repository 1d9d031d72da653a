// The LAMMPS side of the engine (lammps_engine.hpp): the input commands that set a run up, and the
// grains' state between LAMMPS and the mirror (mirror.hpp). Internal to src/dem/lammps.
#pragma once

#include "ripples/dem/simulation.hpp"

namespace ripples::dem::lammps {

// Collective: every grain's state from LAMMPS into the mirror (atom ids are grain index + 1).
void pull_state(void* lmp, Simulation& mirror);
// Collective: the velocities that differ between `before` and `after` (the launched grains) into LAMMPS.
void push_velocities(void* lmp, const Grains& before, const Grains& after, Geometry geometry);

}  // namespace ripples::dem::lammps
