// DEM kernel throughput (issue 5, deliverable 6): particle-steps per second
//   SettledBed/threads/sleep  the same settled 11,000-grain bed that bench/compare_lammps.sh
//                             runs in LAMMPS (written to bench_dem_bed.data): sleep = 0 integrates
//                             every grain every step (kernel against kernel), sleep = 1 lets
//                             resting grains rest (the specialised path)
//   Transport/threads         Earth saltation on a 300 d bed after a 50 sqrt(d/g) spin-up (wind
//                             started at the full u*): the state the calibration runs spend
//                             their time in
#include "ripples/dem/lammps_data.hpp"
#include "ripples/dem/simulation.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <fstream>

using namespace ripples::dem;

namespace {

constexpr double kBedLength = 1600;  // with 8 d of bed: about 11,000 grains

SimulationConfig earth(double length) {
    SimulationConfig c;
    c.conditions = {2000, 10, 0.017};
    c.bed.length = length;
    c.bed.depth = 8;
    c.launch_spacing = 0;
    return c;
}

// Settled with a soft spring (fast), then handed to the stiff Earth contact law.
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
        double top = 0;
        for (double z : g.z) top = std::max(top, z);
        write_lammps_data("bench_dem_bed.data", g, kBedLength, top + 50);
        std::ofstream("bench_dem_bed.params") << "kn " << stiff.stiffness() << "\ndt " << stiff.step_length() << "\nmu " << stiff.contact.friction
                                              << "\nzeta " << stiff.contact.damping_ratio() << "\ngrains " << g.size() << "\n";
        return g;
    }();
    return bed;
}

void SettledBed(benchmark::State& state) {
    SimulationConfig c = earth(kBedLength);
    c.wind = false;
    c.threads = static_cast<int>(state.range(0));
    c.sleep.enabled = state.range(1) != 0;
    Grains g = settled_bed();
    Simulation sim(c, g);
    sim.run(2000);  // let the stiff contacts find their overlaps
    if (c.sleep.enabled)  // and let the grains come to rest
        while (sim.time() < 5 && sim.awake() > g.size() / 100) sim.run(1000);
    const int steps = 200;
    for (auto _ : state) sim.run(steps);
    state.counters["particle_steps_per_second"] =
        benchmark::Counter(static_cast<double>(g.size()) * steps * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["grains"] = static_cast<double>(g.size());
    state.counters["awake"] = static_cast<double>(sim.awake());
}
BENCHMARK(SettledBed)->ArgsProduct({{1, 2}, {0, 1}})->ArgNames({"threads", "sleep"})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);

void Transport(benchmark::State& state) {
    static const std::vector<char> spun_up = [] {
        SimulationConfig c = earth(300);
        c.launch_spacing = 20;
        c.wind_start = 1.0;
        Simulation sim(c);
        while (sim.time() < 30 && sim.awake() > sim.grains().size() / 100) sim.run(1000);
        sim.begin_transport();
        sim.run(static_cast<std::uint64_t>(50.0 / sim.dt()));
        return sim.save();
    }();
    SimulationConfig c = earth(300);
    c.launch_spacing = 20;
    c.wind_start = 1.0;
    c.threads = static_cast<int>(state.range(0));
    Simulation sim(c);
    sim.restore(spun_up);
    const int steps = 2000;
    double awake = 0;
    for (auto _ : state) {
        sim.run(steps);
        awake += static_cast<double>(sim.awake());
    }
    state.counters["particle_steps_per_second"] =
        benchmark::Counter(static_cast<double>(sim.grains().size()) * steps * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["awake"] = awake / static_cast<double>(state.iterations());
}
BENCHMARK(Transport)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5);

}  // namespace

BENCHMARK_MAIN();
