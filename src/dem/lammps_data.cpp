#include "ripples/dem/lammps_data.hpp"

#include "ripples/io/output.hpp"

#include <cstdio>
#include <sstream>

namespace ripples::dem {
namespace {
// 17 digits: LAMMPS' period is our double
std::string exact(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}
}  // namespace

void write_lammps_data(const std::string& path, const Grains& g, double length, double height) {
    std::ostringstream out;
    out << "ripples " << io::version() << " settled bed (lengths in d; our z is y here)\n\n"
        << g.size() << " atoms\n2 atom types\n\n"
        << "0 " << exact(length) << " xlo xhi\n-1 " << exact(height)
        << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
    char line[160];
    for (std::size_t i = 0; i < g.size(); ++i) {
        // Our mass is pi/6 D^3 (rho_p = 1); LAMMPS' sphere mass is density * pi/6 D^3 too.
        std::snprintf(line, sizeof line, "%zu %d %.17g 1 %.17g %.17g 0\n", i + 1,
                      g.motion[i] == Motion::fixed ? 2 : 1, 2.0 * g.radius[i], g.x[i], g.z[i]);
        out << line;
    }
    io::write_atomically(path, out.str());
}

}  // namespace ripples::dem
