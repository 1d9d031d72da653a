#include "ripples/splash/law_tables.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ripples::splash {

namespace {

// P0's CDF (and complementary CDF) on a fine log grid over the support.
struct HopGrid {
    std::vector<double> l, cdf, ccdf;
    double lo = 0, hi = 0;
    bool from_zero = false;
};

// The trapezoid rule in ln l (P0 l is smooth there); where the support starts at 0, the mass below
// lo is that of the power law P0 ~ l^(b-1). The complementary CDF is summed from the top, for the
// tail quantiles: 1 - cdf would lose its digits there.
HopGrid hop_grid(const TransportLaws& laws) {
    HopGrid g;
    g.lo = laws.support_lower();
    g.hi = laws.support_upper();
    if (!std::isfinite(g.hi)) g.hi = g.lo + 45 * laws.decay_length();
    g.from_zero = g.lo == 0.0;
    if (g.from_zero) g.lo = 1e-12 * laws.decay_length();
    const int n = 200000;
    g.l.resize(n);
    g.cdf.resize(n);
    const double step = std::log(g.hi / g.lo) / (n - 1);
    double prev = 0;
    for (int i = 0; i < n; ++i) {
        g.l[i] = g.lo * std::exp(step * i);
        const double w = laws.hop_length_pdf(g.l[i]) * g.l[i];
        if (i == 0) {
            const double b =
                1.0 + std::log(laws.hop_length_pdf(g.l[0]) / laws.hop_length_pdf(2 * g.l[0])) / std::log(0.5);
            g.cdf[0] = g.from_zero && b > 0 ? w / b : 0.0;
        } else {
            g.cdf[i] = g.cdf[i - 1] + 0.5 * step * (w + prev);
        }
        prev = w;
    }
    g.ccdf.assign(n, 0.0);
    for (int i = n - 2; i >= 0; --i)
        g.ccdf[i] = g.ccdf[i + 1] +
                    0.5 * step *
                        (laws.hop_length_pdf(g.l[i]) * g.l[i] + laws.hop_length_pdf(g.l[i + 1]) * g.l[i + 1]);
    const double total = g.cdf.back();
    for (double& c : g.ccdf) c /= total;
    for (double& c : g.cdf) c /= total;
    return g;
}

// The quantiles j / quantiles, log-linear between grid points.
std::vector<Hop> quantile_table(const HopGrid& g, const TransportLaws& laws, int quantiles) {
    std::vector<Hop> hops(quantiles + 1);
    for (int j = 0; j <= quantiles; ++j) {
        const double u = double(j) / quantiles;
        double q;
        if (j == 0) {
            q = g.from_zero ? 0.0 : g.lo;
        } else if (j == quantiles) {
            q = g.hi;
        } else {
            const auto it = std::lower_bound(g.cdf.begin(), g.cdf.end(), u);
            const std::size_t i = std::max<std::size_t>(1, it - g.cdf.begin());
            const double f = (u - g.cdf[i - 1]) / std::max(g.cdf[i] - g.cdf[i - 1], 1e-300);
            q = std::exp(std::log(g.l[i - 1]) + f * (std::log(g.l[i]) - std::log(g.l[i - 1])));
        }
        hops[j] = {q, laws.cot_impact_angle(std::max(q, g.lo))};
    }
    return hops;
}

// Tail: l where ccdf = e^-v at nodes uniform in v, linear in ln ccdf between grid points (an
// exponential tail is).
std::vector<Hop> tail_table(const HopGrid& g, const TransportLaws& laws, int nodes, double v0,
                            double inv_dv) {
    std::vector<Hop> tail(nodes);
    const auto& l = g.l;
    const auto& ccdf = g.ccdf;
    std::size_t i = l.size() - 1;
    for (int j = nodes - 1; j >= 0; --j) {  // v falls, ccdf rises: walk the grid down once
        const double target = std::exp(-(v0 + j / inv_dv));
        while (i > 0 && ccdf[i - 1] <= target) --i;
        double q = l[i];
        if (i > 0 && ccdf[i] < target && ccdf[i] > 0) {
            const double f = std::log(target / ccdf[i]) / std::log(ccdf[i - 1] / ccdf[i]);
            q = l[i] + f * (l[i - 1] - l[i]);
        } else if (i > 0 && ccdf[i] <= 0) {
            q = l[i - 1] + (l[i] - l[i - 1]) * (ccdf[i - 1] - target) / ccdf[i - 1];
        }
        tail[j] = {q, laws.cot_impact_angle(std::max(q, g.lo))};
    }
    return tail;
}

}  // namespace

LawTables::LawTables(const TransportLaws& laws, int quantiles, int grid)
    : quantiles_(quantiles), grid_(grid) {
    lag_ = laws.lag_shape();
    const HopGrid g = hop_grid(laws);
    hops_ = quantile_table(g, laws, quantiles_);
    tail_v0_ = std::log(64.0);
    tail_inv_dv_ = (kTailNodes - 1) / (33.0 * std::log(2.0) - tail_v0_);
    tail_ = tail_table(g, laws, kTailNodes, tail_v0_, tail_inv_dv_);
    const double glo = g.from_zero ? g.lo : std::max(g.lo, 1e-6);
    log_lo_ = pseudo_log2(glo);
    inv_step_ = (grid_ - 1) / (pseudo_log2(g.hi) - log_lo_);
    ejection_.resize(grid_);
    for (int j = 0; j < grid_; ++j) {
        const double x = inverse_pseudo_log2(log_lo_ + j / inv_step_);
        ejection_[j] = {laws.replacement_capacity(x), laws.mean_lag(x)};
    }
}

}  // namespace ripples::splash
