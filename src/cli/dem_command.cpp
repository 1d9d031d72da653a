// ripples dem: the discrete element model with two-way wind coupling (dem/run.hpp).
#include "commands.hpp"

#include "ripples/dem/run.hpp"
#include "ripples/error.hpp"
#include "ripples/io/params.hpp"

#include <iostream>
#include <memory>
#include <optional>

namespace ripples::cli {
namespace {

struct DemArgs {
    std::string params;
    dem::RunOptions run;
    std::optional<double> shields, galileo;
    bool sleep = false, no_wind = false, summary = false;
    // The defaults are the paper's model (validation/dem_model): its quasi-3-D slab, and the mixing
    // length of Duran et al. (2012), the model its Methods cite, damped by the local Reynolds number
    // (van Driest's damping, the first author's continuum form, stops Venus' transport at Table M1's
    // Theta: validation/dem_model/planets.txt).
    std::string mixing_length = "local", geometry = "slab", wind_frame = "surface", engine = "ripples";
    std::vector<double> planes{1, 2, 5, 10, 20, 50};
};

void run(DemArgs& a) {
    const io::Params p = io::load_params(a.params);
    dem::RunOptions& o = a.run;
    o.config.conditions = dem::conditions_from_params(p);
    if (a.shields) o.config.conditions.shields = *a.shields;
    if (a.galileo) o.config.conditions.galileo = *a.galileo;
    o.config.sleep.enabled = a.sleep;
    o.config.wind = !a.no_wind;
    o.config.wind_closure.form = dem::mixing_length_from_string(a.mixing_length);
    o.config.wind_frame = dem::wind_frame_from_string(a.wind_frame);
    o.config.bed.geometry = dem::parse_geometry(a.geometry);
    o.config.stress_planes = a.planes;
    o.params_source = a.params;
    const Distribution& d = distribution();
    if (a.engine == "lammps") {
        if (!d.lammps_dem)
            throw InputError("--engine",
                             d.mpi ? "--engine lammps: this ripples-mpi was built without LAMMPS; install it "
                                     "with `bash scripts/install-deps.sh --with-lammps` and build again"
                                   : "--engine lammps runs over MPI ranks: mpirun -np N ripples-mpi dem "
                                     "--engine lammps ...");
        o.engine = "lammps";
        const dem::RunSummary s = d.lammps_dem(o);
        if (a.summary && d.rank == 0) std::cout << s.json(o).str() << "\n";
        return;
    }
    if (d.size > 1)
        throw InputError("--engine", "--engine ripples runs in one process (threads: --threads); over " +
                                         std::to_string(d.size) + " ranks give --engine lammps");
    const dem::RunSummary s = dem::run_dem(o);
    if (a.summary) std::cout << s.json(o).str() << "\n";
}

void add_bed_options(CLI::App* cmd, DemArgs& a) {
    dem::RunOptions& o = a.run;
    dem::SimulationConfig& c = o.config;
    cmd->add_option("--params", a.params, "params TOML with a [planet] table")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", o.out, "output directory")->required();
    cmd->add_option("--length", c.bed.length, "periodic length L (d)")->capture_default_str();
    cmd->add_option(
           "--geometry", a.geometry,
           "slab: quasi-3-D, periodic in y over 1 d, 3-D translation and rotation (the paper's DEM; "
           "every grain integrated); plane: sphere centres in the x-z plane, spin about y only (cheaper; "
           "allows --sleep)")
        ->check(CLI::IsMember({"plane", "slab"}))
        ->capture_default_str();
    cmd->add_option("--engine", a.engine,
                    "ripples: our time step (threads of one process); lammps: LAMMPS integrates the grains "
                    "over MPI ranks (`mpirun -np N ripples-mpi dem --engine lammps`; either geometry, every "
                    "grain integrated, resumes when rerun; stress.csv without the contacts' part)")
        ->check(CLI::IsMember({"ripples", "lammps"}))
        ->capture_default_str();
    cmd->add_option("--time", o.time, "transport time after the wind starts (sqrt(d/g))")
        ->capture_default_str();
    cmd->add_option("--bed-depth", c.bed.depth, "thickness of the loose bed (d)")->capture_default_str();
    cmd->add_option("--polydispersity", c.bed.polydispersity, "diameters uniform in [1-p, 1+p] d")
        ->capture_default_str();
    cmd->add_option("--wavelength", c.bed.wavelength,
                    "sinusoidal initial bed: wavelength (d, a divisor of L; 0 = flat)")
        ->capture_default_str();
    cmd->add_option("--amplitude", c.bed.amplitude,
                    "sinusoidal initial bed: amplitude of the settled bed (d); settling relaxes short modes "
                    "(about 20 % at 60 d, 3 % at 150 d): mode.csv gives the actual one")
        ->capture_default_str();
    add_seed_option(cmd, c.bed.seed, "seed of the bed's sizes and roughness");
}

void add_contact_options(CLI::App* cmd, DemArgs& a) {
    dem::SimulationConfig& c = a.run.config;
    cmd->add_option("--shields", a.shields,
                    "override [planet] shields, Theta = u*^2 / ((rho_p/rho_f - 1) g d) (in (0, 10); default: "
                    "the params file's)");
    cmd->add_option("--galileo", a.galileo,
                    "override [planet] galileo, Ga = sqrt((rho_p/rho_f - 1) g d^3) / nu (dimensionless: the "
                    "grain size in viscous units; in (0, 1e7]; default: the params file's)");
    cmd->add_option("--stiffness", c.contact.stiffness,
                    "k_n (rho_p d^2 g); 0 = automatic: overlap <= --max-overlap at 6 u*")
        ->capture_default_str();
    cmd->add_option("--max-overlap", c.max_overlap, "target largest overlap for the automatic stiffness (d)")
        ->capture_default_str();
    cmd->add_option("--restitution", c.contact.restitution, "normal restitution e_n")->capture_default_str();
    cmd->add_option("--friction", c.contact.friction, "Coulomb friction mu_c")->capture_default_str();
    cmd->add_option("--tangential-spring", c.contact.tangential_spring,
                    "k_t / k_n of a tangential spring with history, Coulomb-capped, in place of the viscous "
                    "tangential law (--engine lammps only; 0 = viscous)")
        ->check(CLI::Range(0.0, 10.0))
        ->capture_default_str();
    cmd->add_option("--dt", c.time_step, "time step (sqrt(d/g)); 0 = contact time / 20")
        ->capture_default_str();
}

void add_wind_options(CLI::App* cmd, DemArgs& a) {
    dem::SimulationConfig& c = a.run.config;
    cmd->add_option("--wind-height", c.wind_height,
                    "height of the wind column (d); 0 = 100 d (300 d if Ga < 5); grains above see u(top)")
        ->capture_default_str();
    cmd->add_option(
           "--wind-start", c.wind_start,
           "initial wind: clear-fluid profile at this fraction of u* (transport that dies is not restarted: "
           "surface grains are not lifted by the fluid)")
        ->capture_default_str();
    cmd->add_option(
           "--mixing-length", a.mixing_length,
           "mixing-length closure of the wind: local (Duran et al. 2012: dl/dz = kappa [1 - exp(-sqrt(u l / "
           "(R_c nu)))], R_c = 7, l = 0 at the surface) or van-driest (l = kappa h [1 - exp(-h u*/(26 nu))], "
           "h from 1 d below the surface: the wind reaches into the bed)")
        ->capture_default_str();
    cmd->add_option("--wind-frame", a.wind_frame,
                    "heights in the wind column: surface (above the local surface coarse-grained over "
                    "--surface-bin: the column "
                    "follows a wavy bed, as in the linear theory) or level (above the mean surface: crests "
                    "reach into the near-bed wind)")
        ->check(CLI::IsMember({"surface", "level"}))
        ->capture_default_str();
    cmd->add_option("--wind-dz", c.wind_dz, "wind cell size (d)")->capture_default_str();
    cmd->add_option("--wind-interval", c.wind_interval,
                    "longest time between wind updates (sqrt(d/g)); shortened automatically while many awake "
                    "grains in the bed make the explicit drag coupling stiff")
        ->capture_default_str();
    cmd->add_flag("--no-wind", a.no_wind, "no wind (settling, collisions)");
}

void add_resting_options(CLI::App* cmd, DemArgs& a) {
    dem::SimulationConfig& c = a.run.config;
    cmd->add_flag("--sleep,!--no-sleep", a.sleep,
                  "let calm grains rest (not integrated until woken): faster (bench/RESULTS.md), but Earth's "
                  "short hops come out flatter "
                  "(cot theta at 1 d -18 %, <n_up> -4 %) than with every grain integrated (the default, "
                  "--no-sleep); see validation/dem_resting. Plane geometry only")
        ->capture_default_str();
    cmd->add_option("--sleep-speed", c.sleep.sleep_speed,
                    "a supported grain slower than this (sqrt(g d)) ...")
        ->capture_default_str()
        ->group("Resting grains");
    cmd->add_option("--sleep-time", c.sleep.sleep_time, "... for this long (sqrt(d/g)) falls asleep")
        ->capture_default_str()
        ->group("Resting grains");
    cmd->add_option("--wake-speed", c.sleep.wake_speed,
                    "a resting grain wakes when touched faster than this (sqrt(g d)) ...")
        ->capture_default_str()
        ->group("Resting grains");
    cmd->add_option("--wake-force", c.sleep.wake_force,
                    "... or pressed harder than this (weights of the pressing grain) ...")
        ->capture_default_str()
        ->group("Resting grains");
    cmd->add_option("--wake-drag", c.sleep.wake_drag,
                    "... or when the wind's drag on it exceeds this (its weights)")
        ->capture_default_str()
        ->group("Resting grains");
    cmd->add_option("--wake-depth", c.sleep.wake_depth,
                    "touches and pushes wake resting grains only this close below the coarse-grained surface "
                    "(d; 0 = no limit). Faster, but the rigid deep bed biases the splash (Earth: mean hop "
                    "-28 %, impacts +23 % even with --sleep-depth 3): see validation/dem_resting")
        ->capture_default_str()
        ->group("Resting grains");
    cmd->add_option("--sleep-depth", c.sleep.sleep_depth,
                    "only grains deeper than this below the coarse-grained surface fall asleep (d; 0 = any "
                    "depth): the grains impacts hit and eject are always integrated. Earth with --sleep "
                    "--sleep-depth 3: transport and splash statistics as with every grain integrated (within "
                    "1.3 standard errors, validation/dem_resting); speed in bench/RESULTS.md")
        ->capture_default_str()
        ->group("Resting grains");
}

void add_run_options(CLI::App* cmd, DemArgs& a) {
    dem::RunOptions& o = a.run;
    dem::SimulationConfig& c = o.config;
    cmd->add_option("--launch-spacing", c.launch_spacing,
                    "at t = 0 one surface grain per this length is thrown to start transport (d; 0 = none)")
        ->capture_default_str();
    cmd->add_option("--settle-time", o.settle_time, "settling without wind before transport (sqrt(d/g))")
        ->capture_default_str();
    cmd->add_option("--average-after", o.average_after,
                    "start of the time averages (sqrt(d/g); negative = time/2)")
        ->capture_default_str();
    cmd->add_option("--snapshot-interval", o.snapshot_interval,
                    "surface snapshots for surface.nc (sqrt(d/g))")
        ->capture_default_str();
    cmd->add_option("--surface-bin", c.surface_bin, "coarse-graining length of the surface (d)")
        ->capture_default_str();
    cmd->add_option("--stress-planes", a.planes, "heights above the mean surface for the stress balance (d)")
        ->capture_default_str();
    cmd->add_option("--threads", c.threads,
                    "threads of the force loop (results do not depend on it); keep them within the free "
                    "cores: its threads meet at every step, and one sharing a core with another job "
                    "stalls the others many-fold")
        ->capture_default_str();
    cmd->add_option("--checkpoint-interval", o.checkpoint_seconds, "wall-clock seconds between checkpoints")
        ->capture_default_str();
    cmd->add_flag("--force", o.force,
                  "discard a checkpoint in --out left by another command (otherwise refused)");
    cmd->add_option("--wall-limit", o.wall_limit_seconds,
                    "wall-clock seconds after which the run checkpoints and exits with status 3 (0: none); "
                    "rerunning the same command resumes with the same result")
        ->capture_default_str();
    cmd->add_option("--stop-after", o.stop_after_steps, "testing: stop after this many steps as if killed")
        ->group("");
    cmd->add_flag(
        "--summary", a.summary,
        "JSON on stdout: grains, steps, particle_steps_per_second (loop only), max_overlap (d), "
        "moving_grains_per_area (1/d^2), mean_surface (d), "
        "mass_flux (rho_p d sqrt(g d)), impact_flux and impact_flux_err (phi0: impacts' bed height "
        "per d per sqrt(d/g), "
        "over the averaging window), stress balance, momentum bookkeeping, transport_layer_base (d) "
        "and transport_load (rho_p d per d^2: the mass above the height where the grains' friction "
        "tau_grains / (M g~) reaches 0.63, Pahtz & Duran's measure of the grains in transport; null "
        "where the stress planes miss it)");
}

}  // namespace

void add_dem_command(CLI::App& app, int argc, char** argv) {
    auto a = std::make_shared<DemArgs>();
    for (int i = 0; i < argc; ++i) a->run.command += (i ? " " : "") + std::string(argv[i]);
    CLI::App* cmd = app.add_subcommand(
        "dem",
        "Discrete element model of wind-blown grains with two-way wind coupling (periodic in x; grains in "
        "the paper's quasi-3-D slab 1 d wide, or in the x-z plane with --geometry plane). Units: lengths in "
        "d, time in sqrt(d/g), velocities in sqrt(g d), mass in rho_p d^3. Conditions from the params file's "
        "[planet] "
        "(density_ratio, galileo, shields). Writes events.csv (crossings for `ripples calibrate`), "
        "surface.nc, wind.csv, "
        "stress.csv, summary.json, with --wavelength mode.csv (the bed mode and the fluxes' components at k "
        "per snapshot, for "
        "`ripples growth`), and checkpoint.bin in --out; rerunning the same command resumes.");
    add_bed_options(cmd, *a);
    add_contact_options(cmd, *a);
    add_wind_options(cmd, *a);
    add_resting_options(cmd, *a);
    add_run_options(cmd, *a);
    cmd->callback([a] { run(*a); });
}

}  // namespace ripples::cli
