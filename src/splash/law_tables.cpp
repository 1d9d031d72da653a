#include "ripples/splash/law_tables.hpp"

#include <algorithm>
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
    for (double& c : cdf) c /= cdf.back();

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
