// Fast lookups of the transport laws for the automaton's inner loop: P0 sampled through a
// table of its quantiles (with cot theta at the same hop), and n_up(l), eps(l) on a log grid.
#pragma once

#include "ripples/transport_laws.hpp"

#include <cmath>
#include <vector>

namespace ripples::splash {

struct Hop {
    double length;     // flat-bed hop l0 (d)
    double cot_theta;  // cot theta(l0)
};

class LawTables {
public:
    explicit LawTables(const TransportLaws& laws, int quantiles = 1 << 14, int grid = 4096);

    // l0 ~ P0 from one uniform u in (0,1): linear interpolation between quantiles.
    Hop sample_hop(double u) const {
        const double x = u * quantiles_;
        int j = static_cast<int>(x);
        if (j >= quantiles_) j = quantiles_ - 1;
        const double f = x - j;
        return {hop_[j] + f * (hop_[j + 1] - hop_[j]), cot_[j] + f * (cot_[j + 1] - cot_[j])};
    }
    // n_up(l) and eps(l) of the actual hop, linear in ln l between grid points, held at the ends.
    void ejection(double l, double& n_up, double& eps) const {
        double x = (std::log(std::max(l, 1e-300)) - log_lo_) * inv_step_;
        if (x < 0) x = 0;
        if (x > grid_ - 1.000001) x = grid_ - 1.000001;
        const int j = static_cast<int>(x);
        const double f = x - j;
        n_up = n_up_[j] + f * (n_up_[j + 1] - n_up_[j]);
        eps = eps_[j] + f * (eps_[j + 1] - eps_[j]);
    }
    LagShape lag_shape() const { return lag_; }

private:
    int quantiles_, grid_;
    std::vector<double> hop_, cot_;   // quantiles_ + 1 entries
    double log_lo_ = 0, inv_step_ = 0;
    std::vector<double> n_up_, eps_;  // grid_ entries
    LagShape lag_;
};

}  // namespace ripples::splash
