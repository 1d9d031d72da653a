// From measured hops and impacts to transport laws: binned tables (P0, n_up, eps, cot theta
// with counts) and the power-law fits of Methods eq. (P0) and (nup, eps, cot0), with block
// bootstrap standard errors: transport comes in bursts, so impacts are resampled in blocks of
// time much longer than the impact rate's correlation time (resampling single impacts would
// treat a burst's hops as independent and understate the errors).
#pragma once

#include "ripples/calibrate/measure.hpp"
#include "ripples/transport_laws.hpp"

namespace ripples::calibrate {

struct FitOptions {
    int bins = 40;
    int bootstrap = 100;
    std::uint64_t seed = 1;
    int min_count = 20;  // bins with fewer events are left out of the n_up, eps, cot fits
    // Hops shorter than this (d) are left out: in a DEM, grains rocking across the crossing
    // plane make "hops" of 1e-5 d that are not transport, and Table M1's laws start at 0.1 d; for
    // laws from l = 0 (alpha > 0) the log bins below it hold hops with hardly any ejecta, whose
    // zero means leave the n_up fit unstable (Venus: gamma_n 0.20-0.31 for 0.18 from 0).
    double min_hop = 0.1;
    // Bootstrap block (sqrt(d/g)); 0 = automatic: 4 integrated autocorrelation times of the impact
    // rate, at most a twentieth of the record (at least 20 blocks).
    double block_time = 0;
    int threads = 1;  // bootstrap resamples in parallel; the result does not depend on it
};

// Integrated autocorrelation time (sqrt(d/g)) of the rate of events at times t (any order) over
// [0, duration]: counts in bins of `bin`, tau = bin (1/2 + sum of the autocorrelation up to its
// first negative value).
double integrated_autocorrelation_time(const std::vector<double>& t, double duration, double bin);

struct Calibration {
    PowerLawTransport
        fit;  // alpha, mu by maximum likelihood; gamma_n, eps, cot theta by weighted log-log fits
    PowerLawTransport stderr_;                  // bootstrap standard errors of each field
    std::vector<PowerLawTransport> replicates;  // the bootstrap refits themselves (for intervals downstream)
    TransportTable table;
    double mean_replacement = 0;  // <n_up> measured (1 in steady state)
    double mean_hop = 0, mean_lag = 0;
    double phi0 = 0;
    std::size_t impacts = 0;
    double block_time = 0;             // of the bootstrap, sqrt(d/g)
    std::size_t blocks = 0;            // blocks of the record resampled
    double rate_correlation_time = 0;  // integrated autocorrelation time of the impact rate, sqrt(d/g)
    // Bins left out of the table: mean cot theta <= 0 (the shortest hops of a bed-load regime can
    // end moving upwind), which the laws cannot take; the power-law fits use those hops.
    std::size_t omitted_bins = 0, omitted_hops = 0;
};

Calibration calibrate(const Measurement& m, const FitOptions& options);

}  // namespace ripples::calibrate
