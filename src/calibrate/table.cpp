#include "table.hpp"

#include "binned_impacts.hpp"
#include "ripples/math/power_moment.hpp"

#include <algorithm>
#include <cmath>

namespace ripples::calibrate::detail {
namespace {

// The fit's P0 averaged over [a, z]: P0 = l^{alpha-1} e^{-l/mu} / M(alpha, 1/mu; l_min) (Methods eq. P0).
double fitted_P0(const PowerLawTransport& f, double a, double z) {
    const double s = 1 / f.mu;
    return (math::power_moment(f.alpha, s, a).real() - math::power_moment(f.alpha, s, z).real()) /
           (math::power_moment(f.alpha, s, f.l_min).real() * (z - a));
}

// A column's bin value: the measured mean where it is measured to max_error, else the fit.
struct Chooser {
    double max_error;
    bool enough_hops;
    std::size_t* fitted;
    double operator()(double mean, double standard_error, double law) const {
        const bool measured = enough_hops && measured_to(mean, standard_error, max_error);
        if (measured) return mean;
        ++*fitted;
        return law;
    }
};

}  // namespace

void tabulate(const std::vector<const Impact*>& all, double l_min, const FitOptions& o, double n_up_1d, Calibration& c) {
    double hi = 0;
    for (const Impact* i : all) hi = std::max(hi, i->l);
    const int B = o.bins;
    const BinnedImpacts bins(all, l_min, hi, B);
    c.mean_hop = bins.hop_total / bins.weight_total;
    c.mean_lag = bins.lag_total / std::max(bins.lag_count, 1.0);
    const PowerLawTransport& f = c.fit;
    for (int b = 0; b < B; ++b) {
        if (bins.hops[b] < 1) continue;
        FittedBins fitted;
        const double a = l_min * std::pow(hi / l_min, double(b) / B), z = l_min * std::pow(hi / l_min, double(b + 1) / B),
                     l = std::sqrt(a * z);
        const bool enough = bins.hops[b] >= o.min_count;
        const double density = bins.weighted_hops[b] / (bins.weight_total * (z - a));  // Poisson error: 1/sqrt(hops)
        const double P0 =
            Chooser{o.bin_max_error, enough, &fitted.P0}(density, density / std::sqrt(bins.hops[b]), fitted_P0(f, a, z));
        const double n_up = Chooser{o.bin_max_error, enough, &fitted.n_up}(
            bins.n_up[b].mean(), bins.n_up[b].standard_error(), n_up_1d * std::pow(l, f.gamma_n));
        const double eps = Chooser{o.bin_max_error, enough, &fitted.eps}(
            bins.lag[b].mean(), bins.lag[b].standard_error(), f.eps_1d * std::pow(l, f.gamma_eps));
        const double cot = Chooser{o.bin_max_error, enough, &fitted.cot_theta}(
            bins.cot[b].mean(), bins.cot[b].standard_error(), f.cot_theta_1d * std::pow(l, f.gamma_theta));
        if (!(cot > 0)) {
            ++c.omitted_bins;
            c.omitted_hops += static_cast<std::size_t>(bins.hops[b]);
            continue;
        }
        c.fitted_bins.add(fitted);
        c.table.l.push_back(l);
        c.table.P0.push_back(P0);
        c.table.n_up.push_back(n_up);
        c.table.eps.push_back(eps);
        c.table.cot_theta.push_back(cot);
        c.table.count.push_back(bins.hops[b]);
    }
}

}  // namespace ripples::calibrate::detail
