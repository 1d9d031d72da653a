// Splash automaton benchmarks: impacts per second on one core, on a flat
// Earth bed in steady state, for the default (linear surface) path and for the generic
// reference path (node-walk landing for any surface) as the baseline in the same run; and
// ensemble throughput on 1 and 2 threads.
#include "ripples/io/params.hpp"
#include "ripples/splash/automaton.hpp"
#include "ripples/splash/growth.hpp"

#include <benchmark/benchmark.h>

using namespace ripples;

namespace {
const TransportLaws& earth() {
    static const TransportLaws laws =
        io::load_params(std::string(RIPPLES_SOURCE_DIR) + "/params/earth.toml").laws();
    return laws;
}

void impacts(benchmark::State& state, splash::Surface surface, int bed_refresh = 64,
             const char* stage = "avx512") {
    splash::Automaton::request_stage_isa(stage);
    splash::Settings s;
    s.length = 2000;
    s.bed_refresh = bed_refresh;
    s.resolution.surface = surface;
    s.resolution.window = 1;  // smoothed with one cell: the linear surface through the generic path
    splash::Automaton a(earth(), s);
    a.run(2'000'000);  // steady state
    const std::uint64_t chunk = 1'000'000;
    for (auto _ : state) a.run(chunk);
    state.SetItemsProcessed(state.iterations() * chunk);
    state.SetLabel(splash::Automaton::stage_isa());
    splash::Automaton::request_stage_isa("avx512");
}
void BM_Impacts_Default(benchmark::State& state) { impacts(state, splash::Surface::linear); }
void BM_Impacts_GenericLanding(benchmark::State& state) { impacts(state, splash::Surface::smoothed); }
// The strictly sequential automaton (every landing sees the bed of the event before): the baseline
// of the staged loop.
void BM_Impacts_Sequential(benchmark::State& state) { impacts(state, splash::Surface::linear, 1); }
// The stage's portable build and its AVX2 build where the CPU would take a wider one (same bits):
// the baselines of the run-time ISA choice.
void BM_Impacts_PortableStage(benchmark::State& state) { impacts(state, splash::Surface::linear, 64, "portable"); }
void BM_Impacts_Avx2Stage(benchmark::State& state) { impacts(state, splash::Surface::linear, 64, "avx2"); }
BENCHMARK(BM_Impacts_Default)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Impacts_Sequential)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Impacts_PortableStage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Impacts_Avx2Stage)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Impacts_GenericLanding)->Unit(benchmark::kMillisecond);

void BM_Ensemble(benchmark::State& state) {
    splash::GrowthOptions o;
    o.lambda = 500;
    o.members = 4;
    o.target_error = 0;  // one round: a fixed amount of work
    o.duration = 40;
    o.threads = static_cast<int>(state.range(0));
    std::uint64_t events = 0;
    for (auto _ : state) events += splash::measure_growth(earth(), o).events;
    state.SetItemsProcessed(static_cast<std::int64_t>(events));
}
BENCHMARK(BM_Ensemble)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
