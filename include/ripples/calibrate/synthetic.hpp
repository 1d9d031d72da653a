// Synthetic crossing events from known laws, to test the calibration: grains hop on a flat
// bed in continuous time with ballistic flights (launch angle = impact angle, so the flight time
// is sqrt(2 l tan theta) in sqrt(d/g)); each hop's cot theta scatters about the law cot theta(l)
// by a log-normal factor of mean 1 (angle_scatter = its log standard deviation), and the impact
// crossing's cot theta by a further Pareto factor of mean 1 (index angle_tail: the grazing crossings of
// a DEM's plane, which the flight time does not see); each impact sends N ~
// Poisson(f n_up(l)) grains (the first a rebound of the impactor with probability `rebound`) up at eps ~ lag
// distribution, within `ejection_delay` of the impact. The factor f, set when the impactor was launched,
// steers the number in flight toward a target that, with burst_amplitude > 0, drifts as exp(s y - s^2/2)
// with y an Ornstein-Uhlenbeck process of unit variance and correlation time burst_time: transport in
// bursts, as in a DEM (validation/dem_model/event_statistics.txt), whose events still hold the input
// n_up(l), eps(l), P0(l) and cot theta(l).
#pragma once

#include "ripples/calibrate/events.hpp"
#include "ripples/calibrate/measure.hpp"
#include "ripples/transport_laws.hpp"

namespace ripples::calibrate {

// The defaults are the DEM's Earth transport (validation/dem_model/event_statistics.txt): 0.089
// grains in flight per d, ejecta up to 1 sqrt(d/g) after their impact, bursts with the DEM's Fano
// factor; and a DEM run's record, 10,000 impacts on a 500 d bed (the DEM calibration runs hold
// 4,000-15,000), the size at which validation/calibration_coverage measures the intervals.
struct SyntheticOptions {
    double length = 500;  // d
    std::uint64_t impacts = 10000;
    double flight_density = 0.089;  // grains in flight per d
    double rebound = 0.6;           // probability that the first of the N is the impactor itself
    double ejection_delay = 1.0;    // ejecta leave uniformly within this time after the impact, sqrt(d/g)
    double angle_scatter = 0.4;     // log standard deviation of a hop's cot theta about cot theta(l)
    // Pareto index of the impact crossing's cot theta factor (0 = none). 2 is the flux-weighted
    // crossing's tail; with 0.4 scatter, 6.5 %, 0.6 % and 0.07 % of the hops exceed 3, 10 and 30 times
    // their bin's median cot theta (the DEM's: Earth 14 %, 3.5 %, 0.5 %; Venus 4.5 %, 0.6 %, 0.2 %).
    double angle_tail = 2;
    double burst_amplitude = 0.45;  // s: log standard deviation of the number in flight's target (0 = steady)
    double burst_time = 8;          // correlation time of the target, sqrt(d/g)
    std::uint64_t seed = 1;
};

// With `truth`, also the generator's own record of every complete hop's impact: its ejecta (the
// rebound included) and their lags, as the calibration would measure them with a perfect linking
// rule. calibrate() on `truth` gives the laws the events hold, the input laws within their errors.
EventLog synthesize(const TransportLaws& laws, const SyntheticOptions& options, Measurement* truth = nullptr);

}  // namespace ripples::calibrate
