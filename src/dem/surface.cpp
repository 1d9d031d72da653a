#include "ripples/dem/surface.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

namespace ripples::dem {

double sphere_slice_volume(double zc, double r, double a, double b) {
    const double lo = std::max(a - zc, -r), hi = std::min(b - zc, r);
    if (hi <= lo) return 0.0;
    auto prim = [r](double s) { return r * r * s - s * s * s / 3.0; };
    return std::numbers::pi * (prim(hi) - prim(lo));
}

Surface::Surface(double length, double bin) : length_(length) {
    const int n = std::max(1, static_cast<int>(std::lround(length / bin)));
    bin_ = length / n;
    inv_bin_ = 1.0 / bin_;
    z_.assign(static_cast<std::size_t>(n), 0.0);
}

void Surface::set_flat(double height) {
    std::fill(z_.begin(), z_.end(), height);
    refresh();
}

void Surface::update(const Grains& g, double packing) {
    std::vector<double> volume(z_.size(), 0.0);
    const std::size_t n = z_.size();
    for (std::size_t i = 0; i < g.size(); ++i) {
        if (g.z[i] > at(g.x[i]) + 2.0) continue;  // in flight
        const std::size_t b = std::min(n - 1, static_cast<std::size_t>(g.x[i] / bin_));
        volume[b] += 4.0 / 3.0 * std::numbers::pi * g.radius[i] * g.radius[i] * g.radius[i];
    }
    // Bottom wall at z = 0; width 1 d across the wind.
    for (std::size_t b = 0; b < n; ++b) z_[b] = volume[b] / (packing * bin_);
    refresh();
}

void Surface::refresh() {
    mean_ = std::accumulate(z_.begin(), z_.end(), 0.0) / static_cast<double>(z_.size());
    lowest_ = *std::min_element(z_.begin(), z_.end());
    highest_ = *std::max_element(z_.begin(), z_.end());
}

double Surface::measure_packing(const Grains& g, double length) {
    // The lowest of the highest centres per 2 d column stands for the bed top (a wavy bed's troughs).
    const std::size_t columns = static_cast<std::size_t>(length / 2.0);
    std::vector<double> highest(columns, 0.0);
    for (std::size_t i = 0; i < g.size(); ++i) {
        const std::size_t c = std::min(columns - 1, static_cast<std::size_t>(g.x[i] / 2.0));
        highest[c] = std::max(highest[c], g.z[i]);
    }
    const double top = *std::min_element(highest.begin(), highest.end());
    double a = 2.0, b = top - 2.0;
    if (b - a < 1.0) {
        a = 1.0;
        b = std::max(top, 2.0);
    }
    double volume = 0;
    for (std::size_t i = 0; i < g.size(); ++i) volume += sphere_slice_volume(g.z[i], g.radius[i], a, b);
    return volume / (length * (b - a));
}

}  // namespace ripples::dem
