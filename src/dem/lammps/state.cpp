#include "state.hpp"

#include "ripples/dem/lammps_engine.hpp"
#include "mirror.hpp"
#include "ripples/io/output.hpp"

#define LAMMPS_LIB_MPI
#include <library.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ripples::dem::lammps {

// Tsuji et al.'s damping factor alpha(e) of pair granular's `damping tsuji` (LAMMPS docs), which
// falls from 1.27 at e = 0 to 0 at e = 1; inverted by bisection for alpha = 2 zeta.
double restitution_for_damping_ratio(double zeta) {
    auto alpha = [](double e) {
        return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
               18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
    };
    double lo = 0, hi = 1;
    for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
        const double mid = 0.5 * (lo + hi);
        (alpha(mid) > 2.0 * zeta ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}


// hooke's damping slot holds the restitution for tsuji damping
std::string contact_command(const SimulationConfig& c) {
    ContactLaw law = c.contact;
    law.stiffness = c.stiffness();
    const std::string tangential =
        law.tangential_spring > 0 ? "linear_history " + io::format_exact(law.tangential_spring * law.stiffness) + " 1.0 "
                                  : std::string("linear_nohistory 1.0 ");
    return "pair_coeff * * hooke " + io::format_exact(law.stiffness) + " " +
           io::format_exact(restitution_for_damping_ratio(law.damping_ratio())) + " tangential " + tangential +
           io::format_exact(law.friction) + " damping tsuji limit_damping";
}

std::vector<std::string> setup_commands(const SimulationConfig& c, const std::string& bed_file, bool restart) {
    const bool slab = c.bed.geometry == Geometry::slab;
    // a restart file holds the units, dimension, atom style, box and groups; x periodic, the vertical
    // (plane: LAMMPS' y; slab: z) fixed below and open above, the slab's y periodic
    std::vector<std::string> lines =
        restart ? std::vector<std::string>{"atom_modify map array sort 0 0", "processors * 1 1", "read_restart " + bed_file}
                : std::vector<std::string>{"units lj", slab ? "dimension 3" : "dimension 2", "atom_style sphere",
                                           "atom_modify map array sort 0 0", slab ? "boundary p p fm" : "boundary p fm p",
                                           "processors * 1 1", "read_data " + bed_file};
    for (std::string line :
         {std::string("comm_modify vel yes"), std::string("pair_style granular"), contact_command(c),
          std::string("neighbor 0.3 bin"), std::string("neigh_modify delay 0 every 1 check yes"),
          std::string("group mobile type 1"), std::string("group bottom type 2"),
          std::string("fix freeze bottom freeze"), std::string("fix integrate mobile nve/sphere"),
          "fix gravity mobile gravity " + io::format_exact(c.conditions.reduced_gravity()) +
              (slab ? " vector 0 0 -1" : " vector 0 -1 0"),
          std::string("fix previous all property/atom d_xprev d_zprev"),
          std::string("fix wind mobile external pf/callback 1 1"),
          std::string(slab ? "" : "fix plane all enforce2d"), "timestep " + io::format_exact(c.step_length()),
          std::string("thermo 0")})
        if (!line.empty()) lines.push_back(line);
    return lines;
}

void pull_state(void* lmp, Simulation& mirror) {
    Grains& g = ExternalEngineAccess::grains(mirror);
    const std::size_t n = g.size();
    std::vector<double> x(3 * n), v(3 * n), w(3 * n);
    std::vector<int> image(n);
    lammps_gather_atoms(lmp, const_cast<char*>("x"), 1, 3, x.data());
    lammps_gather_atoms(lmp, const_cast<char*>("v"), 1, 3, v.data());
    lammps_gather_atoms(lmp, const_cast<char*>("omega"), 1, 3, w.data());
    lammps_gather_atoms(lmp, const_cast<char*>("image"), 0, 1, image.data());
    const double L = mirror.config().bed.length;
    const bool slab = mirror.config().bed.geometry == Geometry::slab;
    const std::size_t up = slab ? 2 : 1;  // the vertical axis
    for (std::size_t i = 0; i < n; ++i) {
        double xi = x[3 * i] - L * std::floor(x[3 * i] / L);
        if (!(xi < L)) xi = 0;
        g.x[i] = xi;
        // LAMMPS counts images in 10 bits: the count nearest the mirror's previous one
        const int raw = (image[i] & 1023) - 512 + static_cast<int>(std::floor(x[3 * i] / L));
        g.image[i] += ((raw - g.image[i]) % 1024 + 1536) % 1024 - 512;
        g.z[i] = x[3 * i + up];
        g.vx[i] = v[3 * i];
        g.vz[i] = v[3 * i + up];
        if (slab) {
            double y = x[3 * i + 1] - kSlabWidth * std::floor(x[3 * i + 1] / kSlabWidth);
            g.y[i] = y < kSlabWidth ? y : 0.0;
            g.vy[i] = v[3 * i + 1];
            g.spin_x[i] = w[3 * i];
            g.spin[i] = -w[3 * i + 1];  // ours about y is minus the right-handed component (contact_law.hpp)
            g.spin_z[i] = w[3 * i + 2];
        } else {
            g.spin[i] = w[3 * i + 2];  // minus the right-handed y component; LAMMPS' 2-D z is our -y
        }
    }
}

void push_velocities(void* lmp, const Grains& before, const Grains& after, Geometry geometry) {
    std::vector<int> ids;
    std::vector<double> v;
    for (std::size_t i = 0; i < after.size(); ++i)
        if (after.vx[i] != before.vx[i] || after.vz[i] != before.vz[i]) {
            ids.push_back(static_cast<int>(i) + 1);
            if (geometry == Geometry::slab)
                v.insert(v.end(), {after.vx[i], after.vy[i], after.vz[i]});
            else
                v.insert(v.end(), {after.vx[i], after.vz[i], 0.0});
        }
    if (!ids.empty())
        lammps_scatter_atoms_subset(lmp, const_cast<char*>("v"), 1, 3, static_cast<int>(ids.size()), ids.data(),
                                    v.data());
}

}  // namespace ripples::dem::lammps
