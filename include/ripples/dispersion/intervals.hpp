// Uncertainty of the predictions from a calibration's bootstrap replicates ([replicates] of a
// params file): the dispersion relation of every replicate's laws, and percentile intervals of
// what it predicts (68 %: the 16th to 84th percentile; 95 %: 2.5th to 97.5th; GSL quantiles).
// Unlike linear propagation these keep the correlations between the fitted parameters and the
// skewness of lambda_max near a flat maximum.
#pragma once

#include "ripples/dispersion/summary.hpp"

#include <array>
#include <optional>
#include <vector>

namespace ripples::dispersion {

struct Interval {
    std::array<double, 2> p68{}, p95{};
    std::size_t replicates = 0;  // those in which the quantity exists (e.g. a maximum inside the range)
};

struct SummaryIntervals {
    std::optional<Interval> lambda_max, sigma_max, c_at_lambda_max, lambda_marginal;
    std::size_t replicates = 0;
};

SummaryIntervals replicate_intervals(const std::vector<PowerLawTransport>& replicates, LagShape lag,
                                     const Options& options, const SearchRange& range = {});

// Per wavelength: sigma and c of every replicate, as {p2.5, p16, p84, p97.5}.
struct Band {
    std::vector<std::array<double, 4>> sigma, c;
};
Band replicate_band(const std::vector<PowerLawTransport>& replicates, LagShape lag, const Options& options,
                    const std::vector<double>& lambdas);

}  // namespace ripples::dispersion
