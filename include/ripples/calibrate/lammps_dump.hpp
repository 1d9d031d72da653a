// Crossing events from a LAMMPS (or LIGGGHTS) text dump of grain positions and velocities, so
// that users of those engines can calibrate from their own runs (`ripples calibrate --format
// lammps`). Each snapshot's surface is coarse-grained as in ripples::dem (dem/surface.hpp);
// a crossing of the plane `crossing_height` above it between two snapshots is placed by
// linear interpolation, so snapshots must be closer than the shortest hops of interest
// (a hop that starts and ends between two snapshots is missed).
//
// Expected dump: `dump ID all custom N FILE id x y z vx vy vz [radius|diameter]` (any column
// order; extra columns ignored). x is the wind direction, periodic; the vertical is y (2-D
// runs) or z, chosen by `vertical`.
#pragma once

#include "ripples/calibrate/events.hpp"

#include <string>

namespace ripples::calibrate {

struct LammpsDumpOptions {
    double timestep = 1;            // LAMMPS time per timestep, LAMMPS time units
    double time_unit = 1;           // sqrt(d/g) in LAMMPS time units
    double diameter = 1;            // d in LAMMPS length units
    std::string vertical = "auto";  // "y", "z" or "auto" (y when the z extent is below one diameter)
    double crossing_height = 0.7;   // d
    double surface_bin = 10;        // d
};

EventLog read_lammps_dump(const std::string& path, const LammpsDumpOptions& options);

}  // namespace ripples::calibrate
