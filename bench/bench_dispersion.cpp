// Dispersion-relation benchmarks. Each fast path is timed next to the plain
// trapezoid baseline of trapezoid_baseline.hpp in the same run; the counters report accuracy
// (max |Omega - Omega_closed| / |Omega_closed| over the curve) so speed is never bought with error.
#include "trapezoid_baseline.hpp"

#include "ripples/dispersion/closed_form.hpp"
#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/dispersion/quadrature.hpp"
#include "ripples/dispersion/summary.hpp"
#include "ripples/io/params.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace ripples;

namespace {

const TransportLaws& earth() {
    static const TransportLaws laws =
        io::load_params(std::string(RIPPLES_SOURCE_DIR) + "/params/earth.toml").laws();
    return laws;
}

// What a calibration delivers: 60 log-spaced bins from 0.1 d to the longest hops.
const TransportLaws& earth_table() {
    static const TransportLaws laws = [] {
        TransportTable t;
        for (int i = 0; i < 60; ++i) {
            const double l = 0.1 * std::pow(34000 / 0.1, i / 59.0);
            t.l.push_back(l);
            t.P0.push_back(earth().hop_length_pdf(l));
            t.n_up.push_back(earth().replacement_capacity(l));
            t.eps.push_back(earth().mean_lag(l));
            t.cot_theta.push_back(earth().cot_impact_angle(l));
        }
        return TransportLaws::tabulated(t);
    }();
    return laws;
}

std::vector<double> curve_k() {
    std::vector<double> k(1000);
    for (int i = 0; i < 1000; ++i) k[i] = 2 * M_PI / (20.0 * std::pow(1e4 / 20.0, i / 999.0));
    return k;
}

double curve(const dispersion::ModeIntegrator& integrator, const std::vector<double>& ks, double cot_n) {
    double s = 0;
    for (double k : ks) s += dispersion::combine(k, integrator.at(k), dispersion::Model::full, cot_n).sigma;
    return s;
}

double worst_error(const dispersion::ModeIntegrator& integrator, const std::vector<double>& ks,
                   double cot_n) {
    const dispersion::ClosedFormIntegrator exact(*earth().power_law_params());
    double worst = 0;
    for (double k : ks) {
        const auto a = dispersion::combine(k, integrator.at(k), dispersion::Model::full, cot_n);
        const auto b = dispersion::combine(k, exact.at(k), dispersion::Model::full, cot_n);
        worst =
            std::max(worst, std::abs(a.omega_over_kphi - b.omega_over_kphi) / std::abs(b.omega_over_kphi));
    }
    return worst;
}

void BM_ClosedForm_Evaluation(benchmark::State& state) {
    const dispersion::ClosedFormIntegrator cf(*earth().power_law_params());
    const double cot_n = earth().moments().mean_cot_theta_n;
    double k = 2 * M_PI / 250;
    for (auto _ : state) {
        benchmark::DoNotOptimize(dispersion::combine(k, cf.at(k), dispersion::Model::full, cot_n));
        k *= 1.0000001;  // defeat caching
    }
}
BENCHMARK(BM_ClosedForm_Evaluation);

void BM_Trapezoid_Evaluation(benchmark::State& state) {
    const bench::TrapezoidIntegrator tz(earth(), 20.0);
    const double cot_n = earth().moments().mean_cot_theta_n;
    const double k = 2 * M_PI / 250;
    for (auto _ : state)
        benchmark::DoNotOptimize(dispersion::combine(k, tz.at(k), dispersion::Model::full, cot_n));
    state.counters["grid_points"] = tz.points();
}
BENCHMARK(BM_Trapezoid_Evaluation);

void BM_ClosedForm_Curve1000(benchmark::State& state) {
    const dispersion::ClosedFormIntegrator cf(*earth().power_law_params());
    const auto ks = curve_k();
    for (auto _ : state) benchmark::DoNotOptimize(curve(cf, ks, earth().moments().mean_cot_theta_n));
}
BENCHMARK(BM_ClosedForm_Curve1000)->Unit(benchmark::kMillisecond);

void BM_Quadrature_PowerLaw_Curve1000(benchmark::State& state) {
    const dispersion::QuadratureIntegrator q(earth(), dispersion::LagModel::first_order);
    const auto ks = curve_k();
    for (auto _ : state) benchmark::DoNotOptimize(curve(q, ks, earth().moments().mean_cot_theta_n));
    state.counters["max_rel_error"] = worst_error(q, ks, earth().moments().mean_cot_theta_n);
    state.counters["panels"] = q.panels();
}
BENCHMARK(BM_Quadrature_PowerLaw_Curve1000)->Unit(benchmark::kMillisecond);

void BM_Quadrature_Table_Curve1000(benchmark::State& state) {
    const dispersion::QuadratureIntegrator q(earth_table(), dispersion::LagModel::first_order);
    const auto ks = curve_k();
    for (auto _ : state) benchmark::DoNotOptimize(curve(q, ks, earth_table().moments().mean_cot_theta_n));
    state.counters["max_rel_error_vs_power_law"] =
        worst_error(q, ks, earth_table().moments().mean_cot_theta_n);
    state.counters["panels"] = q.panels();
}
BENCHMARK(BM_Quadrature_Table_Curve1000)->Unit(benchmark::kMillisecond);

void BM_Quadrature_Table_ExponentialLag_Curve1000(benchmark::State& state) {
    const dispersion::QuadratureIntegrator q(earth_table(), dispersion::LagModel::exponential);
    const auto ks = curve_k();
    for (auto _ : state) benchmark::DoNotOptimize(curve(q, ks, earth_table().moments().mean_cot_theta_n));
}
BENCHMARK(BM_Quadrature_Table_ExponentialLag_Curve1000)->Unit(benchmark::kMillisecond);

void BM_Trapezoid_Table_Curve1000(benchmark::State& state) {
    const bench::TrapezoidIntegrator tz(earth_table(), 20.0);
    const auto ks = curve_k();
    for (auto _ : state) benchmark::DoNotOptimize(curve(tz, ks, earth_table().moments().mean_cot_theta_n));
    state.counters["max_rel_error_vs_power_law"] =
        worst_error(tz, ks, earth_table().moments().mean_cot_theta_n);
    state.counters["grid_points"] = tz.points();
}
BENCHMARK(BM_Trapezoid_Table_Curve1000)->Unit(benchmark::kMillisecond);

void BM_Summary_ClosedForm(benchmark::State& state) {
    const dispersion::DispersionRelation rel(earth());
    for (auto _ : state) benchmark::DoNotOptimize(dispersion::summarize(rel));
}
BENCHMARK(BM_Summary_ClosedForm)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
