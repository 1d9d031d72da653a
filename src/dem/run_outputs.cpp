#include "run_outputs.hpp"

#include <filesystem>
#include <limits>

namespace ripples::dem::analysis {

double averaging_start(const RunOptions& o) { return o.average_after < 0 ? 0.5 * o.time : o.average_after; }

Analyzers Analyzers::for_run(const RunOptions& o, double dt) {
    return {{},
            SurfaceSnapshots(every(o.snapshot_interval, dt)),
            TransportSampler(every(o.config.surface_interval, dt),
                             static_cast<std::uint64_t>(std::llround(averaging_start(o) / dt)),
                             o.config.stress_planes.size()),
            ModeMeasurement(every(o.snapshot_interval, dt), o.config.bed.length, o.config.bed.wavelength)};
}

RunSummary summarise(const Simulation& sim, const LoopTiming& loop, const Analyzers& a, const RunOptions& o) {
    RunSummary s;
    s.finished = true;
    s.grains = sim.grains().size();
    s.steps = sim.steps();
    s.time = sim.time();
    s.dt = sim.dt();
    s.stiffness = sim.config().stiffness();
    s.loop_seconds = loop.seconds;
    s.mean_awake = loop.awake_sum / std::max(1.0, loop.steps_counted);
    s.particle_steps_per_second =
        static_cast<double>(s.grains) * loop.steps_counted / std::max(loop.seconds, 1e-12);
    s.awake_particle_steps_per_second = loop.awake_sum / std::max(loop.seconds, 1e-12);
    s.max_overlap = sim.max_overlap();
    s.packing = sim.packing();
    a.transport.summarise(s, o.config.bed.length);
    for (const auto& e : a.crossings.events()) (e.direction > 0 ? s.lift_offs : s.impacts) += 1;
    const ImpactFlux phi0 =
        impact_flux(a.crossings.events(), sim, averaging_start(o), sim.time());
    s.impact_flux = phi0.value;
    s.impact_flux_err = phi0.err;
    const MomentumBudget& b = sim.budget();
    s.momentum_imbalance = b.top > 0 ? std::abs(sim.momentum_imbalance()) / b.top : 0.0;
    return s;
}

void write_outputs(const Simulation& sim, const Analyzers& a, const RunOptions& o, RunSummary& summary) {
    const RunContext run{o, sim, o.out + "/.staging"};
    std::filesystem::create_directories(run.stage);
    a.crossings.write(run);
    a.surface.write(run);
    a.transport.write_wind(run);
    a.mode.write(run, {summary.impact_flux, summary.impact_flux_err}, averaging_start(o));
    summary.stress_balance_max_deviation = a.transport.write_stress(run);
    // another engine's contacts are not seen here: its grain-borne stress lacks their part
    if (o.engine != "ripples") summary.stress_balance_max_deviation = std::numeric_limits<double>::quiet_NaN();
    io::write_atomically(run.stage + "/summary.json", summary.json(o).str() + "\n");
    for (const auto& entry : std::filesystem::directory_iterator(run.stage))
        std::filesystem::rename(entry.path(), o.out + "/" + entry.path().filename().string());
    std::filesystem::remove(run.stage);
}

}  // namespace ripples::dem::analysis
