// The LAMMPS engine's per-step coupling, called by `fix external` on every rank for its own grains
// after LAMMPS has moved them: the drag of the wind column on each grain (wind.hpp's law, the
// column's heights in the run's WindFrame, from the surface at this step where Simulation holds each
// grain's height shift from one wind update to the next), the drag fed back to the column (spread at
// each step's height where Simulation spreads the sum at the update's), the crossings of the
// plane crossing_height above the coarse-grained surface and the grain-borne momentum carried
// through the stress planes. The wind update is collective: the column's loads are summed on rank
// 0, which steps the column and broadcasts it. The previous position of each grain, which the
// crossing tests need, travels with the grain as a LAMMPS per-atom property (d_xprev, d_zprev).
#pragma once

#include "ripples/calibrate/events.hpp"
#include "ripples/dem/run.hpp"

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace ripples::dem::lammps {

class Coupling {
public:
    Coupling(void* lammps, MPI_Comm comm, Simulation& mirror, const RunOptions& o);
    // The callback of `fix external` (LAMMPS_SMALLBIG: tags are int).
    // LAMMPS also calls it once while setting up each run (announced by expect_setup before the run
    // command): then only the drag forces are laid down again (LAMMPS recomputed the others), nothing
    // is counted.
    static void callback(void* self, std::int64_t step, int nlocal, int* ids, double** x, double** f);
    void expect_setup() { setup_next_ = true; }
    // Transport begins: the wind on, crossings recorded from the next step, the clock at zero.
    void begin_transport();
    double time() const { return time_; }
    std::uint64_t steps() const { return steps_; }
    // Collective: the crossings since the last call, on rank 0 in (time, grain) order (empty elsewhere).
    std::vector<calibrate::Crossing> drain_crossings();
    // Collective: the grain-borne x-momentum carried down through each stress plane so far, on rank 0.
    std::vector<double> plane_momentum() const;
    // Collective: the sums the ranks keep (drag fed back since the last wind update, plane momenta)
    // moved to rank 0, so that rank 0's state is the whole and can be checkpointed and resumed on
    // any number of ranks.
    void gather_on_root();
    void clear_sums();
    // Runs on every rank at the end of each transport step (the run's measurements).
    void set_after_step(std::function<void()> after_step) { after_step_ = std::move(after_step); }
    template <class IO>
    void fields(IO& io) {
        io.scalar(transport_);
        io.scalar(primed_);
        io.scalar(time_);
        io.scalar(steps_);
        io.scalar(next_wind_);
        io.scalar(samples_);
        io.array(fluid_force_);
        io.array(plane_momentum_);
    }

private:
    void step(int nlocal, int* ids, double** x, double** f, bool setup);
    void update_wind(int nlocal, double** x);
    double column_height(double x, double z, double r) const;  // the grain's height in the wind column

    void* lmp_;
    MPI_Comm comm_;
    int rank_ = 0;
    Simulation& mirror_;
    const RunOptions& o_;
    double dt_, length_, rho_f_, nu_;
    bool slab_;  // 3-D, y periodic; else the plane, in LAMMPS' 2-D x-y
    int up_;     // the vertical axis in LAMMPS: y in the plane, z in the slab
    bool transport_ = false, primed_ = false;
    double time_ = 0;
    bool setup_next_ = false;
    std::uint64_t steps_ = 0, next_wind_ = 0, samples_ = 0;
    std::vector<double> fluid_force_;  // drag given to the grains since the last wind update, per cell
    std::vector<calibrate::Crossing> crossings_;
    std::vector<double> plane_momentum_;
    std::function<void()> after_step_;
};

}  // namespace ripples::dem::lammps
