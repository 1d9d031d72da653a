// A DEM simulation as a short loop over small operations (HOOMD-blue style): each step
//   forces (gravity, drag, contacts) -> integration (symplectic Euler) -> bookkeeping
//   (cells, drag fed back to the wind, crossings, sleep/wake)
// and, each on its own trigger, the wind update (wind.hpp) and the surface estimate.
//
// With the resting rule (SleepRule::enabled, `--sleep`; off by default) grains resting in the
// bed are not integrated: an awake grain that has stayed slower
// than sleep_speed while touching others for sleep_time falls asleep (velocity zeroed; it
// still pushes on its neighbours as an immovable grain); it wakes when an awake neighbour
// touches it faster than wake_speed or presses harder than wake_force weights (optionally only
// within wake_depth of the surface), or when the wind's drag on it exceeds wake_drag weights;
// with sleep_depth only grains that deep below the surface Z(x) rest (`--sleep-depth`).
// The rule is an approximation: validation/dem_resting measures what it does to the splash
// statistics against integrating every grain (SleepRule::enabled = false). Forces on a grain are
// summed over its own neighbour list in a fixed order, so results do not depend on the threads.
#pragma once

#include "ripples/calibrate/events.hpp"
#include "ripples/dem/bed.hpp"
#include "ripples/dem/cell_grid.hpp"
#include "ripples/dem/conditions.hpp"
#include "ripples/dem/contact_law.hpp"
#include "ripples/dem/grains.hpp"
#include "ripples/dem/surface.hpp"
#include "ripples/dem/wind.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ripples::dem {

namespace kernel {
struct ContactInputs;
struct ForcePass;
}

struct SleepRule {
    // Off by default: with resting grains Earth's short hops come out flatter (cot theta at 1 d
    // -18 %, <n_up> -4 %, 2-3 standard errors over three seeds; validation/dem_resting), so the
    // rule is not shown to leave the splash unchanged; on, Earth transport runs 1.6x faster.
    bool enabled = false;
    double sleep_speed = 0.05;  // sqrt(g d)
    double sleep_time = 0.5;    // sqrt(d/g)
    double wake_speed = 0.2;    // sqrt(g d)
    double wake_force = 50;     // weights of the pressing grain
    double wake_drag = 0.25;    // weights of the grain
    // Deeper than this below the coarse-grained surface Z(x) (d) contacts do not wake resting
    // grains; 0 = no limit. Faster, but the rigid deep bed biases the splash (validation/dem_resting).
    double wake_depth = 0;
    // Only grains deeper than this below Z(x) fall asleep (d); 0 = at any depth. Grains near the
    // surface, the ones impacts hit and eject, are then always integrated, and resting grains the
    // surface comes closer to than this (erosion) are woken at the next surface update. With 3 d
    // (and contacts still waking deep grains) Earth's transport and splash statistics match
    // integrating every grain within 1.3 standard errors (validation/dem_resting); with
    // wake_depth 3 as well the rigid substrate shortens the hops by 28 %.
    double sleep_depth = 0;
};

inline constexpr std::size_t kMaxStressPlanes = 16;

// Grains first .. first + 7 (first a multiple of 8) and which of them are awake (bit n: grain
// first + n): the unit the vector passes of the time step work on (src/dem/step_kernel.hpp).
struct AwakeBlock {
    std::int32_t first;
    std::uint32_t awake;
    std::int32_t entry_begin = 0,
                 entry_count = 0;  // their neighbour lists laid end to end (Simulation::lay_out_lists)
};

struct SimulationConfig {
    Conditions conditions;
    ContactLaw contact;
    BedSpec bed;
    SleepRule sleep;
    double max_overlap = 0.03;  // target for the automatic stiffness, d
    double time_step = 0;       // sqrt(d/g); 0 = contact time / 20
    bool wind = true;
    double wind_height = 0;  // d; 0 = automatic (100 d; 300 d if Ga < 5, Mars-like)
    // The wind starts from the clear-fluid profile at this fraction of u*. Surface grains are not
    // lifted by the fluid, so transport that dies never restarts; below u* the launched grains can
    // die before the wind has spun up (Venus 300 d at 0.7: no impact after t = 60 sqrt(d/g)).
    double wind_start = 1.0;
    double wind_dz = 0.5;      // d
    WindClosure wind_closure;  // mixing-length form (wind.hpp)
    // Heights in the wind column: above the local coarse-grained surface (the column draped over
    // the bed, as the linear theory's unperturbed wind) or above the mean surface (a horizontal
    // column: crests 2 d high stick into the near-bed wind and take ~20 % of Venus' transport).
    WindFrame wind_frame = WindFrame::surface;
    double wind_interval =
        0.02;  // longest time between wind updates, sqrt(d/g) (shortened for stability, see update_wind)
    double surface_bin = 10;            // coarse-graining of the surface Z(x), d
    double surface_interval = 0.1;      // sqrt(d/g)
    double crossing_height = 0.7;       // crossing plane above the local surface, d
    double launch_spacing = 20;         // at t = 0 one surface grain per this length is launched; 0 = none
    std::vector<double> stress_planes;  // heights above the mean surface where the grain-borne stress is
                                        // measured (increasing, at most 16)
    int threads = 1;

    double stiffness() const;    // contact.stiffness or the automatic choice
    double step_length() const;  // time_step or the automatic choice
    void validate() const;
    void check_derived() const;  // stiffness, time step, drag relaxation
};

// x-momentum (per unit cross-wind width 1 d) put in and taken out since t = 0, so that
// (grains + fluid momentum now) - (when the wind started) = top - wall - fixed - resting - slept.
struct MomentumBudget {
    double grains0 = 0;  // grain momentum when the wind started
    double top = 0;      // rho_f u*^2 L t
    double wall = 0;     // viscous stress at the bottom wall
    double fixed = 0;    // pushed into the fixed bottom layer by contacts
    double resting = 0;  // into resting (asleep) grains by contacts and by the wind's drag
    double slept = 0;    // carried by grains when they fell asleep
    double drag_on_fluid =
        0;  // the grains' drag fed back to the fluid (equals the drag impulse on the grains)
};

// The Verlet lists: per grain its partners within the skin, each entry with the pair's dashpot,
// the positions the lists were built at; and the awake blocks' lists end to end for the vector
// force pass, remade when a list or the blocks change.
struct NeighbourLists {
    std::vector<int> partner, count;
    std::vector<double> gamma;  // per entry: the pair's dashpot
    std::vector<double> ref_x, ref_y, ref_z;
    double skin = 0.3;  // d
    bool stale = true;
    std::vector<int> entry_partner;
    std::vector<std::uint8_t> entry_owner, entry_position;
    std::vector<double> entry_gamma;
    bool entries_stale = true;
};

// Which grains are integrated (SleepRule): the awake ones, in blocks of eight ids remade when they
// change; the grains the vector integration leaves to the portable tests; this step's wakings.
struct RestingState {
    std::vector<int> awake;
    std::vector<AwakeBlock> blocks;
    bool blocks_stale = true;
    std::vector<int> pending, woken;
    std::vector<std::uint32_t> wake_mask;  // per awake grain: list entries it wakes this step
    bool slept_any = false;
};

// The two-way coupling with the wind column: per grain its height shift in the column
// (WindFrame::surface: local surface minus mean surface, else 0; set at wind updates), the drag
// since the last wind update and the x-impulse from fixed and resting grains; per wind cell the
// grains' force, volume fraction and resting drag derivative; the momentum budget.
struct WindCoupling {
    std::vector<double> shift, drag_sum, fixed_sum, resting_sum;
    std::vector<double> fluid_force, phi, resting_beta;
    std::uint64_t fluid_samples = 0;
    double fluid_change = 0;
    MomentumBudget budget;
};

class Simulation {
public:
    explicit Simulation(const SimulationConfig& config);        // bed from config.bed
    Simulation(const SimulationConfig& config, Grains grains);  // given grains (tests)

    void step();
    void run(std::uint64_t steps) {
        for (std::uint64_t s = 0; s < steps; ++s) step();
    }
    void update_wind();
    void start_wind();  // clear-fluid profile over the current surface; zeroes the budget
    void set_wind(bool on) { config_.wind = on; }
    // After settling: the clock restarts at 0, one surface grain per launch_spacing is thrown
    // downwind (vx = u*, vz = 4 sqrt(g d)) to start transport, the wind starts.
    void begin_transport();
    void update_surface();

    double time() const { return time_; }
    std::uint64_t steps() const { return steps_; }
    double dt() const { return dt_; }
    const SimulationConfig& config() const { return config_; }
    const Grains& grains() const { return g_; }
    const WindColumn& wind() const { return wind_; }
    WindColumn& wind() { return wind_; }
    const Surface& surface() const { return surface_; }
    std::size_t awake() const { return resting_.awake.size(); }
    double max_overlap() const { return max_overlap_; }
    void reset_max_overlap() { max_overlap_ = 0; }
    double packing() const { return packing_; }
    const std::vector<double>& phi() const {
        return coupling_.phi;
    }  // grain volume fraction per wind cell (last wind update)
    MomentumBudget budget() const;
    double grain_momentum() const;
    double fluid_momentum_change() const { return coupling_.fluid_change; }
    // Change of grain + fluid momentum minus the budget's sum: zero up to rounding.
    double momentum_imbalance() const;

    // Crossings since the last drain (the caller logs them), x unwrapped along each grain's path.
    std::vector<calibrate::Crossing>& crossings() { return crossings_; }
    // Grain-borne shear stress: x-momentum carried down through each stress plane so far (per unit width):
    // grains crossing it (m vx down minus up) plus the x-forces of contacts straddling it, integrated over
    // time.
    std::vector<double> plane_momentum() const;
    std::vector<double> plane_contact_momentum() const;  // the contacts' part of it

    // The build of the time step's passes in use: "avx512" or "avx2" (vector builds, the same bits
    // as the portable loops) where the CPU has it, else "portable". RIPPLES_DEM_ISA (portable, avx2,
    // avx512) or request_step_isa caps it; request_step_isa returns whether the cap is now in use.
    static const char* step_isa();
    static bool request_step_isa(const std::string& widest);
    static void use_portable_contacts(bool portable);  // request_step_isa("portable" or "avx512")
    static constexpr int kListCapacity = 24;           // neighbour list entries per grain (a multiple of 8)

    std::vector<char> save() const;  // the complete state, for checkpoints
    void restore(const std::vector<char>& state);

private:
    friend struct SimulationAccess;
    friend struct ExternalEngineAccess;  // the LAMMPS engine's mirror (src/dem/lammps/mirror.hpp)
    void initialise();
    // The stress planes' heights for this step, and the band of grains whose contacts may straddle one.
    struct StressPlaneBand {
        std::size_t count = 0;
        double z[kMaxStressPlanes] = {};
        double lo = 0, hi = 0;
    };
    StressPlaneBand stress_plane_band() const;
    kernel::ContactInputs contact_inputs(const StressPlaneBand& band) const;
    void compute_forces();
    void compute_forces_slab();  // slab.cpp
    double grain_forces_slab(std::size_t i, const kernel::ContactInputs& in, const StressPlaneBand& band,
                             double overlap);
    kernel::ForcePass force_pass(const kernel::ContactInputs& in, const StressPlaneBand& band);
    void forces_simd(const kernel::ContactInputs& in, const StressPlaneBand& band);
    void forces_slab_simd(const kernel::ContactInputs& in, const StressPlaneBand& band);  // slab.cpp
    void forces_portable(const kernel::ContactInputs& in, const StressPlaneBand& band);
    double grain_forces(std::size_t i, const kernel::ContactInputs& in, const StressPlaneBand& band,
                        double overlap);
    struct StepBounds;
    StepBounds step_bounds() const;
    void integrate();
    void integrate_simd(const StepBounds& b, double& moved, long& bad);
    void finish_pending(std::size_t i, const StepBounds& b);
    void integrate_grain(std::size_t i, const StepBounds& b, double& moved, long& bad);
    double integrate_cross_wind(std::size_t i, const StepBounds& b, long& bad);
    std::uint8_t step_flags(std::size_t i, double x0, double z0, double vx, double vz, double w,
                            const StepBounds& b);
    void bookkeeping();
    void rebuild_awake();
    void allocate_work_arrays();
    void prepare_drag();
    void build_list(int grain);
    void rebuild_lists();
    void wake(int grain);
    void fall_asleep(int grain);
    void refresh_wind_shift();
    void load_wind_column(std::vector<double>& awake_beta);
    std::uint64_t stable_wind_interval(const std::vector<double>& awake_beta) const;
    void merge_awake();
    void remake_blocks();
    void lay_out_lists();

    SimulationConfig config_;
    Grains g_;
    CellGrid cells_;
    WindColumn wind_;
    Surface surface_;
    double stiffness_ = 0, dt_ = 0, zeta_ = 0, time_ = 0, max_overlap_ = 0;
    std::uint64_t steps_ = 0, wind_every_ = 1, surface_every_ = 1,
                  next_wind_ = 1;  // wind_every_: the longest wind interval
    NeighbourLists lists_;
    RestingState resting_;
    WindCoupling coupling_;
    double max_radius_ = 0.5;
    bool slab_ = false;  // config_.bed.geometry == Geometry::slab
    std::vector<double> fx_, fz_, torque_, old_x_, old_z_;
    std::vector<double> fy_, torque_x_, torque_z_;  // the slab's cross-wind force, torques about x and z
    std::vector<std::uint8_t> contacts_, flags_;
    std::vector<DragConstants> drag_;  // per grain, from its diameter (drag_constants)
    double packing_ = 0.55;
    std::vector<calibrate::Crossing> crossings_;
    std::vector<double> plane_momentum_;  // kinetic part, per plane
    std::vector<double> plane_contact_;   // contact part, per grain x plane (summed in grain order)
};

}  // namespace ripples::dem
