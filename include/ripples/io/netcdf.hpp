// Space-time bed heights as NetCDF (CF-1.8 metadata), written atomically.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace ripples::io {

struct SpaceTime {
    std::vector<double> x;  // cell centres (d)
    std::vector<double> t;  // snapshot times (d/phi0 for the automaton, sqrt(d/g) for the DEM)
    std::string time_long_name = "time in units of d/phi0 (surface-model time)";
    std::vector<float> z;                           // bed heights (d), t.size() rows of x.size()
    std::map<std::string, std::string> attributes;  // global attributes (units, parameters, seed, ...)
};

void write_spacetime(const std::string& path, const SpaceTime& data);  // throws InputError on I/O errors
SpaceTime read_spacetime(const std::string& path);

}  // namespace ripples::io
