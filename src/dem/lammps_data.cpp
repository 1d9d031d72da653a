#include "ripples/dem/lammps_data.hpp"

#include "ripples/io/output.hpp"

#include <cstdio>
#include <sstream>

namespace ripples::dem {

void write_lammps_data(const std::string& path, const Grains& g, double length, double height, Geometry geometry) {
    const bool slab = geometry == Geometry::slab;
    std::ostringstream out;
    out << "ripples " << io::version() << " settled bed (lengths in d" << (slab ? "" : "; our z is y here") << ")\n\n"
        << g.size() << " atoms\n2 atom types\n\n"
        << "0 " << io::format_exact(length) << " xlo xhi\n";
    if (slab)
        out << "0 " << io::format_exact(kSlabWidth) << " ylo yhi\n-1 " << io::format_exact(height) << " zlo zhi\n\nAtoms # sphere\n\n";
    else
        out << "-1 " << io::format_exact(height) << " ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
    char line[200];
    for (std::size_t i = 0; i < g.size(); ++i) {
        // Our mass is pi/6 D^3 (rho_p = 1); LAMMPS' sphere mass is density * pi/6 D^3 too.
        const int type = g.motion[i] == Motion::fixed ? 2 : 1;
        if (slab)
            std::snprintf(line, sizeof line, "%zu %d %.17g 1 %.17g %.17g %.17g\n", i + 1, type, 2.0 * g.radius[i],
                          g.x[i], g.y[i], g.z[i]);
        else
            std::snprintf(line, sizeof line, "%zu %d %.17g 1 %.17g %.17g 0\n", i + 1, type, 2.0 * g.radius[i], g.x[i],
                          g.z[i]);
        out << line;
    }
    io::write_atomically(path, out.str());
}

}  // namespace ripples::dem
