#include "ripples/dem/run.hpp"

#include "run_outputs.hpp"

#include "ripples/io/output.hpp"

#include "ripples/calibrate/events.hpp"
#include "ripples/error.hpp"
#include "ripples/io/binary.hpp"
#include "ripples/io/netcdf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace ripples::dem {
namespace {

// The loop's own state beyond the simulation's and the analyzers': the phase and the kernel timing.
struct Loop {
    bool settled = false;
    analysis::LoopTiming timing;
    template <class IO>
    void fields(IO& io) {
        io.scalar(settled);
        timing.fields(io);
    }
};
using analysis::Analyzers;

// Checkpoints on the wall clock, at the end of each phase, and (tests) as if killed after
// --stop-after steps. The tag names the layout (8: the analyzers' sections, with the mode's and the wind at
// the averaging start); a file of another layout or command is refused unless --force.
class Checkpointer {
public:
    Checkpointer(const RunOptions& o)
        : path_(o.out + "/checkpoint.bin"), print_(analysis::run_fingerprint(o)), options_(o) {}
    void save(Loop& loop, Analyzers& a, const Simulation& sim) {
        io::BinaryWriter w;
        loop.fields(w);
        a.fields(w);
        w.array(sim.save());
        io::write_checkpoint(path_, kTag, print_, w.bytes());
        last_ = std::chrono::steady_clock::now();
    }
    bool load(Loop& loop, Analyzers& a, Simulation& sim) {
        const auto payload = io::read_checkpoint(path_, kTag, print_, options_.force);
        if (!payload) return false;
        io::BinaryReader in(*payload, path_);
        loop.fields(in);
        a.fields(in);
        std::vector<char> state;
        in.array(state);
        sim.restore(state);
        return true;
    }
    // After `done` steps of this session: save when due; exit (status 3) when --stop-after says so.
    void tick(Loop& loop, Analyzers& a, const Simulation& sim, std::uint64_t done) {
        if (std::chrono::steady_clock::now() - last_ >
            std::chrono::duration<double>(options_.checkpoint_seconds))
            save(loop, a, sim);
        if (options_.stop_after_steps && done >= options_.stop_after_steps) {
            save(loop, a, sim);
            std::_Exit(3);
        }
        if (analysis::past_wall_limit(
                options_,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count())) {
            save(loop, a, sim);
            analysis::report_wall_limit_stop(options_, sim.time());
            std::_Exit(3);
        }
    }

private:
    static constexpr const char* kTag = "RIPPLES-DEM8";
    std::string path_, print_;
    const RunOptions& options_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now(), started_ = last_;
};

// Settling without wind, until at most 1 % of the grains are awake (with the resting rule) or
// settle_time has passed; then transport begins. The settling steps are the simulation's first,
// so a resumed run continues from sim.steps().
void settle(Simulation& sim, const RunOptions& o, Loop& loop, Analyzers& a, Checkpointer& checkpoints) {
    sim.set_wind(false);
    const auto settle_steps = static_cast<std::uint64_t>(std::ceil(o.settle_time / sim.dt()));
    const auto chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.5 / sim.dt()));
    if (o.progress)
        std::fprintf(stderr, "dem: %zu grains settling (at most %.1f sqrt(d/g))\n", sim.grains().size(),
                     o.settle_time);
    const std::uint64_t resumed_at = sim.steps();
    analysis::ProgressReport progress(o.progress, o.settle_time, resumed_at,
                                      analysis::ProgressReport::Phase::settling);
    for (std::uint64_t done = sim.steps(); done < settle_steps;) {
        const std::uint64_t n = std::min(chunk, settle_steps - done);
        sim.run(n);
        done += n;
        progress.maybe_report(sim, settle_steps, 0);
        if (o.config.sleep.enabled &&
            static_cast<double>(sim.awake()) <= 0.01 * static_cast<double>(sim.grains().size()))
            break;
        checkpoints.tick(loop, a, sim, done - resumed_at);
    }
    if (o.progress)
        std::fprintf(stderr, "dem: settled at t = %.2f sqrt(d/g), %zu grains awake\n", sim.time(),
                     sim.awake());
    sim.crossings().clear();
    sim.set_wind(o.config.wind);
    sim.begin_transport();
    loop.settled = true;
    checkpoints.save(loop, a, sim);  // the end of a phase
}

// The transport phase: steps in chunks that end on the analyzers' triggers, each analyzer called
// when its trigger fires.
void transport(Simulation& sim, const RunOptions& o, Loop& loop, Analyzers& a, Checkpointer& checkpoints) {
    using clock = std::chrono::steady_clock;
    const auto total = static_cast<std::uint64_t>(std::ceil(o.time / sim.dt()));
    const std::uint64_t first = sim.steps();
    analysis::ProgressReport progress(o.progress, o.time, first);
    while (sim.steps() < total) {
        const auto t0 = clock::now();
        const std::uint64_t chunk = std::min(
            {a.transport.trigger().steps_to_next(sim.steps()), a.surface.trigger().steps_to_next(sim.steps()),
             a.mode.trigger().steps_to_next(sim.steps()), total - sim.steps()});
        for (std::uint64_t s = 0; s < chunk; ++s) {
            sim.step();
            loop.timing.awake_sum += static_cast<double>(sim.awake());
        }
        loop.timing.steps_counted += static_cast<double>(chunk);
        loop.timing.seconds += std::chrono::duration<double>(clock::now() - t0).count();
        const std::uint64_t step = sim.steps();
        a.mode.count(sim.crossings(), sim);
        a.crossings.collect(sim);
        if (a.surface.trigger()(step)) a.surface.sample(sim);
        if (a.mode.trigger()(step)) a.mode.sample(sim);
        if (a.transport.due(step)) a.transport.sample(sim, o);
        progress.maybe_report(sim, total, a.crossings.events().size());
        checkpoints.tick(loop, a, sim, step - first);
    }
    checkpoints.save(loop, a, sim);
}

}  // namespace

void RunOptions::validate() const {
    config.validate();
    if (!(time > 0 && time <= 1e7)) io::reject("time", time, "in (0, 1e7] sqrt(d/g)");
    if (!(settle_time >= 0 && settle_time <= 1e4))
        io::reject("settle-time", settle_time, "in [0, 1e4] sqrt(d/g)");
    if (!(average_after < time)) io::reject("average-after", average_after, "< --time (negative: time / 2)");
    if (!(snapshot_interval > 0)) io::reject("snapshot-interval", snapshot_interval, "> 0 sqrt(d/g)");
    if (!(checkpoint_seconds > 0)) io::reject("checkpoint-interval", checkpoint_seconds, "> 0 s");
    if (!(wall_limit_seconds >= 0 && wall_limit_seconds < 1e9))
        io::reject("wall-limit", wall_limit_seconds, "in [0, 1e9) s (0: no limit)");
    if (out.empty()) throw InputError("out", "--out DIR is required");
    if (!(time >= 100 * config.step_length()))
        io::reject("time", time,
                   ("at least 100 time steps (" + io::show_number(100 * config.step_length()) + " sqrt(d/g))")
                       .c_str());
    const double steps = (settle_time + time) / config.step_length();
    if (!(steps <= 1e12))
        throw InputError("dt", "--time " + io::show_number(time) +
                                   " at dt = " + io::show_number(config.step_length()) + " sqrt(d/g) is " +
                                   io::show_number(steps) +
                                   " steps: at most 1e12 (raise dt or the stiffness, or shorten --time)");
    // About 2 KiB per grain (state, Verlet lists, per-block layout), 1.15 grains per d^2 of bed.
    const double grains = 1.15 * config.bed.length * (config.bed.depth + 2.0);
    io::require_memory("length", 2048.0 * grains,
                       "a bed of " + io::show_number(config.bed.length) + " d x " +
                           io::show_number(config.bed.depth) + " d (" + io::show_number(std::round(grains)) +
                           " grains)");
}

RunSummary run_dem(const RunOptions& o) {
    o.validate();
    if (o.config.contact.tangential_spring > 0)
        throw InputError("--tangential-spring",
                         "--tangential-spring: our time step has the viscous tangential law only; the spring "
                         "runs with --engine lammps");
    const io::OutputLock lock = io::prepare_output_directory(o.out);
    Simulation sim(o.config);
    const double dt = sim.dt();
    Loop loop;
    Analyzers a = Analyzers::for_run(o, dt);
    Checkpointer checkpoints(o);
    const bool resumed = checkpoints.load(loop, a, sim);
    if (resumed && o.progress) std::fprintf(stderr, "dem: resumed at t = %.2f sqrt(d/g)\n", sim.time());
    if (!loop.settled) settle(sim, o, loop, a, checkpoints);
    transport(sim, o, loop, a, checkpoints);
    RunSummary summary = analysis::summarise(sim, loop.timing, a, o);
    summary.resumed = resumed;
    analysis::write_outputs(sim, a, o, summary);
    return summary;
}

io::JsonObject RunSummary::json(const RunOptions& o) const {
    io::JsonObject j;
    j.add("grains", static_cast<long long>(grains))
        .add("steps", static_cast<long long>(steps))
        .add("time", time)
        .add("dt", dt)
        .add("stiffness", stiffness)
        .add("particle_steps_per_second", particle_steps_per_second)
        .add("awake_particle_steps_per_second", awake_particle_steps_per_second)
        .add("loop_seconds", loop_seconds)
        .add("mean_awake", mean_awake)
        .add("max_overlap", max_overlap)
        .add("packing", packing)
        .add("moving_grains_per_area", moving_grains_per_area)
        .add("mass_flux", mass_flux)
        .add("mean_surface", mean_surface)
        .add("impacts", impacts)
        .add("lift_offs", lift_offs)
        .add("impact_flux", impact_flux)
        .add("impact_flux_err", impact_flux_err)
        .add("stress_balance_max_deviation", stress_balance_max_deviation)
        .add("momentum_imbalance", momentum_imbalance)
        .add("transport_layer_base", transport_layer_base)
        .add("transport_load", transport_load)
        .add("resumed", resumed)
        .add("finished", finished)
        .add("engine", o.engine)
        .add("ranks", static_cast<long long>(ranks))
        .add("shields", o.config.conditions.shields)
        .add("geometry", to_string(o.config.bed.geometry))
        .add("out", o.out);
    return j;
}

}  // namespace ripples::dem
