#include "ripples/splash/law_tables.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ripples::splash {

LawTables::LawTables(const TransportLaws& laws, int quantiles, int grid) : quantiles_(quantiles), grid_(grid) {
    lag_ = laws.lag_shape();
    double lo = laws.support_lower(), hi = laws.support_upper();
    if (!std::isfinite(hi)) hi = lo + 45 * laws.decay_length();
    const bool from_zero = lo == 0.0;
    if (from_zero) lo = 1e-12 * laws.decay_length();

    // CDF on a fine log grid by the trapezoid rule in ln l (P0 l is smooth there); where the
    // support starts at 0, the mass below lo is that of the power law P0 ~ l^(b-1).
    const int n = 200000;
    std::vector<double> l(n), cdf(n);
    const double step = std::log(hi / lo) / (n - 1);
    double prev = 0;
    for (int i = 0; i < n; ++i) {
        l[i] = lo * std::exp(step * i);
        const double w = laws.hop_length_pdf(l[i]) * l[i];
        if (i == 0) {
            const double b = 1.0 + std::log(laws.hop_length_pdf(l[0]) / laws.hop_length_pdf(2 * l[0])) / std::log(0.5);
            cdf[0] = from_zero && b > 0 ? w / b : 0.0;
        } else {
            cdf[i] = cdf[i - 1] + 0.5 * step * (w + prev);
        }
        prev = w;
    }
    // The complementary CDF summed from the top, for the tail quantiles: 1 - cdf would lose its
    // digits there.
    std::vector<double> ccdf(n, 0.0);
    for (int i = n - 2; i >= 0; --i)
        ccdf[i] = ccdf[i + 1] + 0.5 * step * (laws.hop_length_pdf(l[i]) * l[i] + laws.hop_length_pdf(l[i + 1]) * l[i + 1]);
    const double total = cdf.back();
    for (double& c : ccdf) c /= total;
    for (double& c : cdf) c /= total;

    hops_.resize(quantiles_ + 1);
    for (int j = 0; j <= quantiles_; ++j) {
        const double u = double(j) / quantiles_;
        double q;
        if (j == 0) {
            q = from_zero ? 0.0 : lo;
        } else if (j == quantiles_) {
            q = hi;
        } else {
            const auto it = std::lower_bound(cdf.begin(), cdf.end(), u);
            const std::size_t i = std::max<std::size_t>(1, it - cdf.begin());
            const double f = (u - cdf[i - 1]) / std::max(cdf[i] - cdf[i - 1], 1e-300);
            q = std::exp(std::log(l[i - 1]) + f * (std::log(l[i]) - std::log(l[i - 1])));
        }
        hops_[j] = {q, laws.cot_impact_angle(std::max(q, lo))};
    }

    // Tail: l where ccdf = e^-v, linear in ln ccdf between grid points (an exponential tail is).
    tail_v0_ = std::log(64.0);
    const double v_end = 33.0 * std::log(2.0);
    tail_inv_dv_ = (kTailNodes - 1) / (v_end - tail_v0_);
    tail_.resize(kTailNodes);
    std::size_t i = n - 1;
    for (int j = kTailNodes - 1; j >= 0; --j) {  // v falls, ccdf rises: walk the grid down once
        const double target = std::exp(-(tail_v0_ + j / tail_inv_dv_));
        while (i > 0 && ccdf[i - 1] <= target) --i;
        double q = l[i];
        if (i > 0 && ccdf[i] < target && ccdf[i] > 0) {
            const double f = std::log(target / ccdf[i]) / std::log(ccdf[i - 1] / ccdf[i]);
            q = l[i] + f * (l[i - 1] - l[i]);
        } else if (i > 0 && ccdf[i] <= 0) {
            q = l[i - 1] + (l[i] - l[i - 1]) * (ccdf[i - 1] - target) / ccdf[i - 1];
        }
        tail_[j] = {q, laws.cot_impact_angle(std::max(q, lo))};
    }

    const double glo = from_zero ? lo : std::max(lo, 1e-6);
    log_lo_ = pseudo_log2(glo);
    inv_step_ = (grid_ - 1) / (pseudo_log2(hi) - log_lo_);
    ejection_.resize(grid_);
    for (int j = 0; j < grid_; ++j) {
        const double x = inverse_pseudo_log2(log_lo_ + j / inv_step_);
        ejection_[j] = {laws.replacement_capacity(x), laws.mean_lag(x)};
    }
}

}  // namespace ripples::splash
