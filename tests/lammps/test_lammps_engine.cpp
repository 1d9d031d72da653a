// The LAMMPS engine's contact law (lammps_engine.hpp) in LAMMPS itself: collisions of two grains
// and of a grain on the frozen bottom layer, at a time step that resolves the contact (t_c / 400),
// against the law's restitution and the same collision in our own time step.
#include "ripples/dem/lammps_engine.hpp"
#include "ripples/dem/simulation.hpp"
#include "ripples/io/output.hpp"

#define LAMMPS_LIB_MPI
#include <library.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

using namespace ripples::dem;

namespace {

SimulationConfig collision_config(double restitution) {
    SimulationConfig c;
    c.contact.stiffness = 2e5;
    c.contact.restitution = restitution;
    c.conditions.density_ratio = 1e12;  // no fluid: our still fluid's drag vanishes, as LAMMPS has none
    c.wind = false;
    c.bed.length = 50;
    c.bed.depth = 2;
    return c;
}

struct Grain {
    double x, z, radius, vx, vz;
    int type;  // 1 mobile, 2 frozen bottom layer
};

// Velocities of the grains after they have touched and parted, in LAMMPS (no fluid; gravity reduced
// by buoyancy as in our time step, or none).
std::vector<Grain> collide_in_lammps(const SimulationConfig& c, std::vector<Grain> grains, double dt,
                                     bool gravity) {
    const char* args[] = {"test", "-log", "none", "-screen", "none", "-nocite"};
    void* lmp = lammps_open(6, const_cast<char**>(args), MPI_COMM_WORLD, nullptr);
    std::vector<std::string> commands{"units lj", "dimension 2", "atom_style sphere", "atom_modify map array",
                                      "boundary p p p", "comm_modify vel yes",
                                      "region box block 0 50 0 50 -0.5 0.5", "create_box 2 box"};
    char line[256];
    for (const Grain& g : grains) {
        std::snprintf(line, sizeof line, "create_atoms %d single %.17g %.17g 0", g.type, g.x, g.z);
        commands.emplace_back(line);
    }
    for (std::size_t i = 0; i < grains.size(); ++i) {
        std::snprintf(line, sizeof line, "set atom %zu diameter %.17g density 1", i + 1, 2 * grains[i].radius);
        commands.emplace_back(line);
        std::snprintf(line, sizeof line, "group g%zu id %zu", i + 1, i + 1);
        commands.emplace_back(line);
        std::snprintf(line, sizeof line, "velocity g%zu set %.17g %.17g 0", i + 1, grains[i].vx, grains[i].vz);
        commands.emplace_back(line);
    }
    commands.insert(commands.end(), std::initializer_list<std::string>{"pair_style granular", lammps::contact_command(c), "neighbor 0.3 bin",
                                     "group mobile type 1", "group bottom type 2", "fix freeze bottom freeze",
                                     "fix integrate mobile nve/sphere",
                                     gravity ? "fix gravity mobile gravity " + ripples::io::format_exact(c.conditions.reduced_gravity()) +
                                                   " vector 0 -1 0"
                                             : "",
                                     "fix plane all enforce2d",
                                     "timestep " + ripples::io::format_exact(dt), "thermo 0", "run 0"});
    for (const std::string& s : commands)
        if (!s.empty()) lammps_command(lmp, s.c_str());
    // run until the pair has touched and parted
    bool touched = false;
    for (int chunk = 0; chunk < 20000; ++chunk) {
        lammps_command(lmp, "run 10 pre no post no");
        std::vector<double> x(3 * grains.size());
        lammps_gather_atoms(lmp, const_cast<char*>("x"), 1, 3, x.data());
        const double gap = std::hypot(x[0] - x[3], x[1] - x[4]) - grains[0].radius - grains[1].radius;
        if (gap < 0) touched = true;
        if (touched && gap > 0) break;
    }
    EXPECT_TRUE(touched);
    std::vector<double> v(3 * grains.size());
    lammps_gather_atoms(lmp, const_cast<char*>("v"), 1, 3, v.data());
    for (std::size_t i = 0; i < grains.size(); ++i) {
        grains[i].vx = v[3 * i];
        grains[i].vz = v[3 * i + 1];
    }
    lammps_close(lmp);
    return grains;
}

// The same collision in our time step (with gravity).
std::vector<Grain> collide_here(SimulationConfig c, std::vector<Grain> grains, double dt) {
    Grains g;
    for (const Grain& a : grains) {
        g.add(a.x, a.z, a.radius, a.type == 2 ? Motion::fixed : Motion::awake);
        g.vx.back() = a.vx;
        g.vz.back() = a.vz;
    }
    c.time_step = dt;
    Simulation sim(c, g);
    bool touched = false;
    for (int s = 0; s < 400000; ++s) {
        sim.step();
        const Grains& now = sim.grains();
        const double gap = std::hypot(now.x[0] - now.x[1], now.z[0] - now.z[1]) - now.radius[0] - now.radius[1];
        if (gap < 0) touched = true;
        if (touched && gap > 0) break;
    }
    for (std::size_t i = 0; i < grains.size(); ++i) {
        grains[i].vx = sim.grains().vx[i];
        grains[i].vz = sim.grains().vz[i];
    }
    return grains;
}

double reduced_mass(double r0, double r1) {
    const double m0 = M_PI / 6 * std::pow(2 * r0, 3), m1 = M_PI / 6 * std::pow(2 * r1, 3);
    return m0 * m1 / (m0 + m1);
}

}  // namespace

TEST(LammpsEngine, BinaryCollisionRestitution) {
    for (double e : {0.9, 0.5}) {
        const SimulationConfig c = collision_config(e);
        ContactLaw law = c.contact;
        const double dt = law.contact_time(reduced_mass(0.5, 0.45)) / 400;
        const std::vector<Grain> start{{20.0, 30.0, 0.5, 1.0, 0.0, 1}, {21.2, 30.0, 0.45, -1.0, 0.0, 1}};
        const std::vector<Grain> after = collide_in_lammps(c, start, dt, false);
        // Unequal grains: the pair's dashpot from its reduced mass. With the dashpot allowed to pull
        // (no limit_damping), e = 0.5 would come out 0.44.
        EXPECT_NEAR((after[1].vx - after[0].vx) / 2.0, e, 0.005 * e) << "e_n = " << e;
        const std::vector<Grain> ours = collide_here(c, start, dt);  // gravity: the same in both, vertical
        EXPECT_NEAR(after[0].vx, ours[0].vx, 2e-3) << "e_n = " << e;
        EXPECT_NEAR(after[1].vx, ours[1].vx, 2e-3) << "e_n = " << e;
    }
}

TEST(LammpsEngine, GrainOnFrozenGrainRestitution) {
    // Against the frozen bottom layer the reduced mass is the moving grain's: unfrozen, LAMMPS would
    // take half of it and restitute 0.93.
    const SimulationConfig c = collision_config(0.9);
    const double dt = ContactLaw{c.contact}.contact_time(M_PI / 6) / 400;
    const std::vector<Grain> start{{25.0, 0.5, 0.5, 0.0, 0.0, 2}, {25.0, 1.6, 0.5, 0.0, -5.0, 1}};
    const std::vector<Grain> after = collide_in_lammps(c, start, dt, false);
    EXPECT_NEAR(after[1].vz / 5.0, 0.9, 0.0045);
    // with gravity in both: velocity Verlet against symplectic Euler
    EXPECT_NEAR(collide_in_lammps(c, start, dt, true)[1].vz, collide_here(c, start, dt)[1].vz, 2e-3);
}

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    const int status = RUN_ALL_TESTS();
    MPI_Finalize();
    return status;
}
