// Impacts gathered on log bins of the hop length: per bin, the sums that give each measured
// function's mean (P0 from the hops, cot theta from every impact, n_up and the lag eps from the
// impacts whose ejection window lies inside the record) and the second moments that give the
// standard error of each mean as a ratio estimator.
#pragma once

#include "ripples/calibrate/measure.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ripples::calibrate::detail {

// Log bin of hop l among B bins spanning [lo, hi].
inline int log_bin(double l, double lo, double hi, int B) {
    return std::min(B - 1, static_cast<int>(B * std::log(l / lo) / std::log(hi / lo * (1 + 1e-12))));
}

// A mean measured to a relative standard error of at most max_error (FitOptions::bin_max_error; 0 = any).
inline bool measured_to(double mean, double standard_error, double max_error) {
    return std::isfinite(mean) && (max_error <= 0 || standard_error <= max_error * std::abs(mean));
}

// One bin's ratio mean sum(s_i) / sum(w_i) over its impacts, with the sums for its variance.
struct RatioSums {
    double s = 0, w = 0, ss = 0, sw = 0, ww = 0;
    void add(double value, double weight) {
        s += value;
        w += weight;
        ss += value * value;
        sw += value * weight;
        ww += weight * weight;
    }
    double mean() const { return s / w; }
    // Delta-method standard error of the ratio, sqrt(sum (s_i - m w_i)^2) / sum w_i: impacts within a
    // bin taken as independent.
    double standard_error() const {
        const double m = mean();
        return std::sqrt(std::max(0.0, ss - 2 * m * sw + m * m * ww)) / w;
    }
    bool measured_to(double max_error) const { return w > 0 && detail::measured_to(mean(), standard_error(), max_error); }
};

struct BinnedImpacts {
    std::vector<double> hops, weighted_hops;
    std::vector<RatioSums> n_up, lag, cot;
    double linked = 0, counted = 0, lag_total = 0, lag_count = 0, hop_total = 0, weight_total = 0;
    BinnedImpacts(const std::vector<const Impact*>& impacts, double lo, double hi, int B)
        : hops(B, 0), weighted_hops(B, 0), n_up(B), lag(B), cot(B) {
        for (const Impact* i : impacts) {
            const int b = log_bin(i->l, lo, hi, B);
            hops[b] += 1;
            weighted_hops[b] += i->weight;
            hop_total += i->weight * i->l;
            weight_total += i->weight;
            if (std::isfinite(i->cot)) cot[b].add(i->cot, 1);
            if (i->censored) continue;
            n_up[b].add(i->linked, 1);
            linked += i->linked;
            counted += 1;
            if (i->lag_weight > 0) lag[b].add(i->lag_sum, i->lag_weight);
            lag_total += i->lag_sum;
            lag_count += i->lag_weight;
        }
    }
};

}  // namespace ripples::calibrate::detail
