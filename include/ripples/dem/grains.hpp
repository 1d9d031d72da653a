// The grains of a DEM run, structure-of-arrays: spheres of diameter 2 radius with centres at
// (x, y, z), x periodic on [0, length), z up. Two geometries (Geometry):
//   plane: centres in the vertical x-z plane (y = 0), rotation about the cross-wind axis y only;
//   slab:  the paper's quasi-3-D bed, periodic in y on [0, kSlabWidth) (1 d), 3-D translation and
//          rotation (spin about y, spin_x, spin_z).
// A grain is fixed (the rough bottom layer), awake (integrated) or asleep: resting in the bed,
// not integrated until a contact or the wind wakes it (see simulation.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ripples::dem {

enum class Motion : std::uint8_t { asleep = 0, awake = 1, fixed = 2 };

enum class Geometry : std::uint8_t { plane = 0, slab = 1 };
inline constexpr double kSlabWidth = 1.0;  // cross-wind period of the slab, d
const char* to_string(Geometry g);
Geometry parse_geometry(const std::string& name);  // "plane" or "slab"; InputError otherwise

struct Grains {
    std::vector<double> x, z, vx, vz, spin;  // spin: angular velocity about y (1/sqrt(d/g))
    std::vector<double> y, vy, spin_x,
        spin_z;  // cross-wind position and velocity, spin about x and z: 0 in the plane
    std::vector<double> radius, mass, inertia;
    std::vector<std::int32_t>
        image;  // periodic images crossed: x + image * length is continuous along the path
    std::vector<Motion> motion;
    std::vector<float> calm_time;  // how long the grain has been slow and supported

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);
    void add(double x0, double z0, double r, Motion m, double y0 = 0);
};

}  // namespace ripples::dem
