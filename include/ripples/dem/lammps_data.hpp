// Export of a bed as a LAMMPS data file (atom_style sphere; a plane bed in 2-D with our z as LAMMPS'
// y, a slab bed in 3-D with y periodic over kSlabWidth), so that
// the same settled bed can be run in LAMMPS' GRANULAR package (bench/lammps/settled_bed.in).
// Types: 1 mobile grains, 2 the fixed bottom layer; density 1, so that LAMMPS' sphere mass
// (density pi/6 D^3, also in 2-D) is ours.
#pragma once

#include "ripples/dem/grains.hpp"

#include <string>

namespace ripples::dem {

void write_lammps_data(const std::string& path, const Grains& grains, double length, double height,
                       Geometry geometry = Geometry::plane);

}  // namespace ripples::dem
