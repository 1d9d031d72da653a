// `ripples-mpi dem --engine lammps`: the run of run.hpp with LAMMPS (GRANULAR package, MPI domain
// decomposition) integrating the grains. Built where liblammps is found (RIPPLES_HAVE_LAMMPS).
//   LAMMPS: the contacts (pair granular: hooke normal spring k_n; Tsuji damping alpha(e) sqrt(m_eff
//           k_n), with the e that makes alpha = 2 zeta, so that each pair's dashpot is ours for our
//           damping ratio zeta; limit_damping, so the
//           normal force never pulls; linear tangential force without history, capped by mu_c F_n,
//           its dashpot the normal one; the bottom layer frozen, so m_eff = m against it), gravity
//           reduced by buoyancy, velocity-Verlet integration (nve/sphere), the time step ours;
//   ripples (coupling.hpp, through fix external on every rank): drag, the wind column, crossings
//           and stress planes; the analyzers on rank 0 read a mirror of the run (mirror.hpp), so the
//           outputs are those of run_dem. Checkpoints hold LAMMPS' restart file with our state, so a
//           killed run resumes, on any number of ranks. Both geometries (the slab: LAMMPS in 3-D, y
//           periodic over kSlabWidth). Not available: the resting rule, the contacts' part of the
//           grain-borne stress (stress.csv then holds the transport part only), the largest overlap
//           (null).
#pragma once

#include "ripples/dem/run.hpp"

#include <mpi.h>

#include <string>
#include <vector>

namespace ripples::dem::lammps {

// The restitution to give pair granular's `damping tsuji` for the dashpot of our damping ratio zeta
// (contact_law.hpp): alpha(e) = 2 zeta.
double restitution_for_damping_ratio(double zeta);

// The pair_coeff command of our contact law (contact_law.hpp) for pair_style granular.
std::string contact_command(const SimulationConfig& c);

// The input commands that set up the run in LAMMPS: the bed from `bed_file` (a data file,
// lammps_data.hpp, or with `restart` a LAMMPS restart file), contacts, gravity, integration and the
// fix external `wind`.
std::vector<std::string> setup_commands(const SimulationConfig& c, const std::string& bed_file, bool restart);

// The whole run on the ranks of comm (collective); outputs and the returned summary on rank 0.
RunSummary run(const RunOptions& options, MPI_Comm comm);

}  // namespace ripples::dem::lammps
