// The coarse-grained bed surface Z(x): in bins of `bin` d, the height a bed of the measured
// packing fraction phi_b would reach with the volume of the grains resting in the bin
// (grains more than 2 d above the previous estimate are in flight and not counted).
// Evaluated between bin centres by linear interpolation, periodic in x.
#pragma once

#include "ripples/dem/grains.hpp"

#include <vector>

namespace ripples::dem {

class Surface {
public:
    Surface() = default;
    Surface(double length, double bin);
    void update(const Grains& g, double packing);  // packing: phi_b
    void set_flat(double height);
    double at(double x) const {  // x in [0, length)
        const double s = x * inv_bin_ - 0.5;
        long k = static_cast<long>(s + 1.0) - 1;  // floor for s >= -1
        const double w = s - static_cast<double>(k);
        const long n = static_cast<long>(z_.size());
        const long k0 = k < 0 ? n - 1 : k, k1 = k + 1 >= n ? 0 : k + 1;
        return (1.0 - w) * z_[static_cast<std::size_t>(k0)] + w * z_[static_cast<std::size_t>(k1)];
    }
    double mean() const { return mean_; }
    double lowest() const { return lowest_; }
    double highest() const { return highest_; }
    double bin() const { return bin_; }
    const std::vector<double>& heights() const { return z_; }
    void set_heights(const std::vector<double>& z) {
        z_ = z;
        refresh();
    }

    // phi_b of a bed: the grains' volume fraction in the slab between 2 d above the bottom and
    // 2 d below the top grain centres' mean (per unit width 1 d).
    static double measure_packing(const Grains& g, double length);

private:
    void refresh();
    double length_ = 0, bin_ = 10, inv_bin_ = 0.1, mean_ = 0, lowest_ = 0, highest_ = 0;
    std::vector<double> z_;
};

// Volume of the slice [a, b] of a sphere of radius r centred at zc (Eq.: pi (r^2 s - s^3/3)).
double sphere_slice_volume(double zc, double r, double a, double b);

}  // namespace ripples::dem
