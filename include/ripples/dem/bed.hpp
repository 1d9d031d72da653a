// Initial beds: a fixed rough bottom layer under `depth` loose layers of grains with
// diameters uniform in [1 - polydispersity, 1 + polydispersity] d, optionally with a
// sinusoidal top (wavelength, amplitude) for growth-rate runs. Grains are placed on a
// staggered lattice without overlaps; the simulation then lets them settle. In the slab each
// lattice site gets a random y. The lattice is filled higher by the ratio of a settled bed's
// grains per d^2 (volume fraction kSlabPacking in the slab's random packing, kPlanePacking for
// discs in the plane, per 1 d of width) to the lattice's, so that the settled bed is `depth`
// thick and its sinusoid has the amplitude asked for (the lattice compacts by about 0.72).
#pragma once

#include "ripples/dem/grains.hpp"

#include <cstdint>

namespace ripples::dem {

struct BedSpec {
    double length = 1000;         // periodic length L, d
    double depth = 8;             // mean thickness of the loose bed, d
    double polydispersity = 0.2;  // half-width of the uniform diameter distribution, d
    double wavelength = 0;        // sinusoidal top: wavelength (d); 0 = flat
    double amplitude = 0;         // and amplitude (d)
    std::uint64_t seed = 1;
    Geometry geometry = Geometry::plane;  // the library's; `ripples dem` defaults to the paper's slab
    void validate() const;
};

// Grains come out ordered by columns of kBedColumn (d) along x, bottom to top within each.
inline constexpr double kBedColumn = 4.0;
inline constexpr double kSlabPacking = 0.58;
inline constexpr double kPlanePacking = 0.57;  // Surface::measure_packing of settled plane beds: 0.567-0.574
Grains make_bed(const BedSpec& spec);

// Height of the lattice bed's top at x before settling (for the surface's first estimate).
double bed_top(const BedSpec& spec, double x);

}  // namespace ripples::dem
