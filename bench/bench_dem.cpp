// DEM kernel throughput: particle-steps per second
//   SettledBed/threads/sleep  the same settled 11,000-grain bed that bench/compare_lammps.sh
//                             runs in LAMMPS (written to bench_dem_bed.data): sleep = 0 integrates
//                             every grain every step (kernel against kernel), sleep = 1 lets
//                             resting grains rest (the specialised path), sleep = 2 lets only
//                             grains deeper than 3 d below the surface rest (--sleep-depth 3),
//                             sleep = 3 also keeps contacts from waking them (--wake-depth 3: a
//                             rigid substrate 3 d down), sleep = 4 lets grains deeper than 2 d
//                             rest (--sleep-depth 2); only sleep = 2 leaves the splash unchanged
//                             (validation/dem_resting); columns = 1 keeps
//                             make_bed's memory order (columns along x), 0 re-sorts the same
//                             grains into rows (the order before columns: the baseline);
//                             isa: the build of the time step's passes, 0 the widest vector
//                             build the CPU runs (AVX-512 or AVX2), 1 the portable loops (the
//                             same bits; the baseline for it), 2 the AVX2 build
//   Transport/threads/sleep   Earth saltation on a 300 d bed after a 50 sqrt(d/g) spin-up (wind
//                             started at the full u*), every grain integrated (sleep = 0, the
//                             default of `ripples dem`), with the resting rule (sleep = 1), with
//                             resting grains only deeper than 3 d (sleep = 2), and with them
//                             not woken by contacts (sleep = 3), or deeper than 2 d (sleep = 4);
//                             isa as above
//   SlabTransport/threads     the same transport in the quasi-3-D slab (--geometry slab: every
//                             grain integrated, portable loops); compare per particle-step with
//                             Transport/threads/0/isa:1 of the same run (more grains per d
//                             of bed: about 9 against 7)
#include "ripples/dem/lammps_data.hpp"
#include "ripples/dem/simulation.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

using namespace ripples::dem;

namespace {

constexpr double kBedLength = 1600;  // with 8 d of bed: about 11,000 grains

void use_isa(long isa) { Simulation::request_step_isa(isa == 1 ? "portable" : isa == 2 ? "avx2" : "avx512"); }

SimulationConfig earth(double length) {
    SimulationConfig c;
    c.conditions = {2000, 10, 0.017};
    c.bed.length = length;
    c.bed.depth = 8;
    c.launch_spacing = 0;
    c.sleep.enabled = true;
    return c;
}

// Settled with a soft spring (fast), then for 2 sqrt(d/g) with the stiff Earth contact law, so
// that the grains sit at the stiff law's overlaps (about 3.5 contacts per grain; right after the
// switch the bed first expands and has far fewer), and left at rest: both codes start from these
// positions with zero velocities.
const Grains& settled_bed() {
    static const Grains bed = [] {
        SimulationConfig soft = earth(kBedLength);
        soft.wind = false;
        soft.contact.stiffness = 2e4;
        Simulation sim(soft);
        while (sim.time() < 40 && sim.awake() > sim.grains().size() / 100) sim.run(1000);
        Grains g = sim.grains();
        for (auto& m : g.motion)
            if (m == Motion::asleep) m = Motion::awake;
        SimulationConfig stiff = earth(kBedLength);
        {
            SimulationConfig every = stiff;
            every.wind = false;
            every.sleep.enabled = false;
            Simulation settle(every, g);
            settle.run(static_cast<std::uint64_t>(2.0 / settle.dt()));
            g = settle.grains();
            std::fill(g.vx.begin(), g.vx.end(), 0.0);
            std::fill(g.vz.begin(), g.vz.end(), 0.0);
            std::fill(g.spin.begin(), g.spin.end(), 0.0);
        }
        double top = 0;
        for (double z : g.z) top = std::max(top, z);
        write_lammps_data("bench_dem_bed.data", g, kBedLength, top + 50);
        std::ofstream("bench_dem_bed.params")
            << "kn " << stiff.stiffness() << "\ndt " << stiff.step_length() << "\nmu "
            << stiff.contact.friction << "\nzeta " << stiff.contact.damping_ratio() << "\ngrains " << g.size()
            << "\n";
        return g;
    }();
    return bed;
}

// The same grains in row order (bottom to top, x within a row: make_bed's order before it sorted
// them into columns), the baseline for the memory order.
Grains in_rows(const Grains& g) {
    std::vector<std::size_t> order(g.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double ra = std::floor(g.z[a]), rb = std::floor(g.z[b]);
        return ra != rb ? ra < rb : g.x[a] < g.x[b];
    });
    Grains out;
    for (const std::size_t i : order) {
        out.add(g.x[i], g.z[i], g.radius[i], g.motion[i]);
        out.vx.back() = g.vx[i];
        out.vz.back() = g.vz[i];
        out.spin.back() = g.spin[i];
    }
    return out;
}

void SettledBed(benchmark::State& state) {
    SimulationConfig c = earth(kBedLength);
    c.wind = false;
    c.threads = static_cast<int>(state.range(0));
    c.sleep.enabled = state.range(1) != 0;
    if (state.range(1) >= 2) c.sleep.sleep_depth = state.range(1) == 4 ? 2 : 3;
    if (state.range(1) == 3) c.sleep.wake_depth = 3;
    Grains g = state.range(2) == 0 ? in_rows(settled_bed()) : settled_bed();
    use_isa(state.range(3));
    Simulation sim(c, g);
    sim.run(2000);
    const double rest = c.sleep.sleep_depth > 0 ? 2.0 : 5.0;  // the grains that may rest come to rest
    if (c.sleep.enabled)
        while (sim.time() < rest && sim.awake() > g.size() / 100) sim.run(1000);
    const int steps = 200;
    for (auto _ : state) sim.run(steps);
    use_isa(0);
    state.counters["particle_steps_per_second"] =
        benchmark::Counter(static_cast<double>(g.size()) * steps * static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate);
    state.counters["grains"] = static_cast<double>(g.size());
    state.counters["awake"] = static_cast<double>(sim.awake());
}
BENCHMARK(SettledBed)
    ->ArgsProduct({{1, 2}, {0, 1, 2, 3}, {1}, {0}})
    ->Args({1, 0, 0, 0})
    ->Args({2, 0, 0, 0})
    ->Args({1, 0, 1, 1})
    ->Args({1, 0, 1, 2})
    ->Args({1, 2, 1, 1})
    ->Args({1, 4, 1, 0})
    ->Args({2, 4, 1, 0})
    ->ArgNames({"threads", "sleep", "columns", "isa"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3);

void Transport(benchmark::State& state) {
    const auto mode = static_cast<std::size_t>(state.range(1));
    const bool sleep = mode != 0;
    const double sleep_depth = mode == 4 ? 2.0 : (mode >= 2 ? 3.0 : 0.0), wake_depth = mode == 3 ? 3.0 : 0.0;
    static std::vector<char> spun_up[5];  // per resting rule: integrating every grain from a state with
                                          // resting ones would freeze them
    SimulationConfig c = earth(300);
    c.launch_spacing = 20;
    c.wind_start = 1.0;
    if (spun_up[mode].empty()) {
        Simulation sim(c);  // settles with the resting rule, then transport with or without it
        while (sim.time() < 30 && sim.awake() > sim.grains().size() / 100) sim.run(1000);
        Grains g = sim.grains();
        if (!sleep)
            for (auto& m : g.motion)
                if (m == Motion::asleep) m = Motion::awake;
        SimulationConfig t = c;
        t.sleep.enabled = sleep;
        t.sleep.sleep_depth = sleep_depth;  // grains resting nearer the surface wake at its first update
        t.sleep.wake_depth = wake_depth;
        Simulation run(t, g);
        run.begin_transport();
        run.run(static_cast<std::uint64_t>(50.0 / run.dt()));
        spun_up[mode] = run.save();
    }
    c.sleep.enabled = sleep;
    c.sleep.sleep_depth = sleep_depth;
    c.sleep.wake_depth = wake_depth;
    c.threads = static_cast<int>(state.range(0));
    use_isa(state.range(2));
    Simulation sim(c);
    sim.restore(spun_up[mode]);
    const int steps = 2000;
    double awake = 0;
    for (auto _ : state) {
        sim.run(steps);
        awake += static_cast<double>(sim.awake());
    }
    use_isa(0);
    state.counters["particle_steps_per_second"] = benchmark::Counter(
        static_cast<double>(sim.grains().size()) * steps * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate);
    state.counters["awake"] = awake / static_cast<double>(state.iterations());
}
BENCHMARK(Transport)
    ->ArgsProduct({{1, 2}, {0, 1, 2, 3}, {0}})
    ->Args({1, 0, 1})
    ->Args({1, 0, 2})
    ->Args({1, 4, 0})
    ->Args({2, 4, 0})
    ->ArgNames({"threads", "sleep", "isa"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);

void SlabTransport(benchmark::State& state) {
    static std::vector<char> spun_up;
    SimulationConfig c = earth(300);
    c.bed.geometry = Geometry::slab;
    c.sleep.enabled = false;
    c.launch_spacing = 20;
    c.wind_start = 1.0;
    if (spun_up.empty()) {
        Simulation sim(c);
        sim.run(static_cast<std::uint64_t>(20.0 / sim.dt()));
        sim.begin_transport();
        sim.run(static_cast<std::uint64_t>(50.0 / sim.dt()));
        spun_up = sim.save();
    }
    c.threads = static_cast<int>(state.range(0));
    Simulation sim(c);
    sim.restore(spun_up);
    const int steps = 2000;
    for (auto _ : state) sim.run(steps);
    state.counters["particle_steps_per_second"] = benchmark::Counter(
        static_cast<double>(sim.grains().size()) * steps * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate);
}
BENCHMARK(SlabTransport)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);

}  // namespace

BENCHMARK_MAIN();
