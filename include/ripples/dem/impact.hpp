// Single-grain impacts on a settled bed without wind: the splash function of the contact law,
// separated from the wind. A bed settles once; each shot starts from that bed with one grain
// aimed at a random place at speed v_in and angle theta_in below the horizontal, and is followed
// for a fixed time. Incoming and outgoing velocities are those where grains cross the plane just
// out of the bed's reach (the settled bed's highest grain centre plus the impactor's radius and the
// largest grain's): the impactor's next upward crossing is its rebound, other grains' first upward
// crossings are ejecta.
#pragma once

#include "ripples/dem/simulation.hpp"

#include <cstdint>
#include <vector>

namespace ripples::dem {

struct ImpactOptions {
    SimulationConfig config;  // bed and contacts; the wind is switched off
    double speed = 20;        // launch speed, 1.5 d above the plane, sqrt(g d)
    double angle = 12;        // impact angle below the horizontal, degrees
    int shots = 100;          // impacts, each at its own random place on the same settled bed
    double settle_time = 20;  // settling of the bed before the first shot, sqrt(d/g)
    double follow_time = 3;   // each shot is followed this long after its impact, sqrt(d/g)
    int threads = 1;          // shots in parallel (results do not depend on it)
    std::uint64_t seed = 1;
    void validate() const;
};

struct ImpactShot {
    double x = 0;                   // aimed at (d)
    double v_in = 0, angle_in = 0;  // at the crossing plane: speed (sqrt(g d)), angle (degrees)
    bool rebound = false;
    double v_out = 0, angle_out = 0;  // the rebound's speed and angle above the horizontal (degrees)
    int ejecta = 0;
    double ejecta_speed = 0;               // mean speed of this shot's ejecta (sqrt(g d)); 0 if none
    double energy_in = 0, energy_out = 0;  // kinetic energy through the plane, in and out (rho_p d^4 g)
};

// A mean over shots and its standard error.
struct Estimate {
    double mean = 0, err = 0;
    int count = 0;
};

struct ImpactResult {
    std::vector<ImpactShot> shots;
    Estimate impact_speed;  // measured at the plane (drag and gravity act on the way there)
    Estimate rebound_probability, restitution, rebound_angle, ejecta_mean, ejecta_speed_mean;
    std::size_t bed_grains = 0;
    double dt = 0, stiffness = 0;
    double surface = 0;  // coarse-grained surface of the settled bed (mean, d)
    double top = 0;      // its highest grain centre (d)
    double plane = 0;    // the crossing plane: top + the impactor's radius + the largest grain's (d)
};

ImpactResult run_impacts(const ImpactOptions& options);

}  // namespace ripples::dem
