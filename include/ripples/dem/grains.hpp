// The grains of a DEM run, structure-of-arrays: centres in the vertical x-z plane (x periodic
// on [0, length)), spheres of diameter 2 radius, rotation about the cross-wind axis y.
// A grain is fixed (the rough bottom layer), awake (integrated) or asleep: resting in the bed,
// not integrated until a contact or the wind wakes it (see simulation.hpp).
#pragma once

#include <cstdint>
#include <vector>

namespace ripples::dem {

enum class Motion : std::uint8_t { asleep = 0, awake = 1, fixed = 2 };

struct Grains {
    std::vector<double> x, z, vx, vz, spin;  // spin: angular velocity about y (1/sqrt(d/g))
    std::vector<double> radius, mass, inertia;
    std::vector<std::int32_t> image;  // periodic images crossed: x + image * length is continuous along the path
    std::vector<Motion> motion;
    std::vector<float> calm_time;  // how long the grain has been slow and supported

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);
    void add(double x0, double z0, double r, Motion m);
};

}  // namespace ripples::dem
