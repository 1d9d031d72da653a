#include "ripples/dispersion/intervals.hpp"

#include "ripples/error.hpp"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>

namespace ripples::dispersion {
namespace {

constexpr double kLevels[4] = {0.025, 0.16, 0.84, 0.975};

std::array<double, 4> quantiles(std::vector<double> v) {
    gsl_sort(v.data(), 1, v.size());
    std::array<double, 4> q{};
    for (int i = 0; i < 4; ++i) q[i] = gsl_stats_quantile_from_sorted_data(v.data(), 1, v.size(), kLevels[i]);
    return q;
}

std::optional<Interval> interval(const std::vector<double>& v) {
    if (v.size() < 2) return std::nullopt;
    const auto q = quantiles(v);
    return Interval{{q[1], q[2]}, {q[0], q[3]}, v.size()};
}

}  // namespace

SummaryIntervals replicate_intervals(const std::vector<PowerLawTransport>& replicates, LagShape lag,
                                     const Options& options, const SearchRange& range) {
    std::vector<double> lambda_max, sigma_max, c_max, marginal;
    for (const PowerLawTransport& p : replicates) {
        Summary s;
        try {
            s = summarize(DispersionRelation(TransportLaws::power_law(p, lag), options), range);
        } catch (const InputError&) {
            continue;  // laws no flat bed can have (e.g. a refit with mu <= 0): no prediction from this
                       // replicate
        }
        if (s.lambda_max) lambda_max.push_back(*s.lambda_max);
        if (s.sigma_max) sigma_max.push_back(*s.sigma_max);
        if (s.c_at_lambda_max) c_max.push_back(*s.c_at_lambda_max);
        if (s.lambda_marginal) marginal.push_back(*s.lambda_marginal);
    }
    return {interval(lambda_max), interval(sigma_max), interval(c_max), interval(marginal),
            replicates.size()};
}

Band replicate_band(const std::vector<PowerLawTransport>& replicates, LagShape lag, const Options& options,
                    const std::vector<double>& lambdas) {
    std::vector<std::vector<double>> sigma(lambdas.size()), c(lambdas.size());
    for (const PowerLawTransport& p : replicates) {
        try {
            const DispersionRelation relation(TransportLaws::power_law(p, lag), options);
            for (std::size_t i = 0; i < lambdas.size(); ++i) {
                const Mode m = relation.at_wavelength(lambdas[i]);
                sigma[i].push_back(m.sigma);
                c[i].push_back(m.c);
            }
        } catch (const InputError&) {}
    }
    Band b;
    for (std::size_t i = 0; i < lambdas.size(); ++i) {
        if (sigma[i].size() < 2) return {};
        b.sigma.push_back(quantiles(sigma[i]));
        b.c.push_back(quantiles(c[i]));
    }
    return b;
}

}  // namespace ripples::dispersion
