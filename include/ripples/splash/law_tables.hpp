// Fast lookups of the transport laws for the automaton's inner loop: P0 sampled through a
// table of its quantiles (with cot theta at the same hop), and n_up(l), eps(l) on a log grid.
#pragma once

#include "ripples/transport_laws.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace ripples::splash {

struct Hop {
    double length;     // flat-bed hop l0 (d)
    double cot_theta;  // cot theta(l0)
};

class LawTables {
public:
    explicit LawTables(const TransportLaws& laws, int quantiles = 1 << 14, int grid = 4096);

    // l0 ~ P0 from one uniform u in (0,1): linear interpolation between quantiles, uniform in u
    // below u = 1 - 1/64 and in v = -ln(1 - u) above, where the exponential tail makes l nearly
    // linear in v (interpolating the tail in u would put its hops ~10 mu too far).
    Hop sample_hop(double u) const {
        if (u >= kTailStart) {
            double x = (-std::log1p(-u) - tail_v0_) * tail_inv_dv_;
            if (x > kTailNodes - 1.000001) x = kTailNodes - 1.000001;
            const int j = static_cast<int>(x);
            return interpolate(tail_[j], tail_[j + 1], x - j);
        }
        const double x = u * quantiles_;
        const int j = static_cast<int>(x);
        return interpolate(hops_[j], hops_[j + 1], x - j);
    }
    // n_up(l) and eps(l) of the actual hop, linear in ln l between grid points, held at the ends.
    // The grid is uniform in pseudo_log2(l), a piecewise-linear log2 read off the bits of l
    // (exact at powers of two): no libm call, and the table is just as fine as a log grid.
    void ejection(double l, double& n_up, double& eps) const {
        double x = (pseudo_log2(l) - log_lo_) * inv_step_;
        if (!(x > 0)) x = 0;
        if (x > grid_ - 1.000001) x = grid_ - 1.000001;
        const int j = static_cast<int>(x);
        const double f = x - j;
        const Ejection& a = ejection_[j];
        const Ejection& b = ejection_[j + 1];
        n_up = a.n_up + f * (b.n_up - a.n_up);
        eps = a.eps + f * (b.eps - a.eps);
    }
    static double pseudo_log2(double l) {
        std::uint64_t bits;
        std::memcpy(&bits, &l, sizeof bits);
        const int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
        bits = (bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull;  // mantissa in [1, 2)
        double m;
        std::memcpy(&m, &bits, sizeof m);
        return exponent + (m - 1.0);
    }
    static double inverse_pseudo_log2(double y) {
        const double e = std::floor(y);
        return std::ldexp(1.0 + (y - e), static_cast<int>(e));
    }
    LagShape lag_shape() const { return lag_; }

private:
    static constexpr double kTailStart = 1.0 - 1.0 / 64;  // a multiple of 1/quantiles_
    static constexpr int kTailNodes = 4096;
    static Hop interpolate(const Hop& a, const Hop& b, double f) {
        return {a.length + f * (b.length - a.length), a.cot_theta + f * (b.cot_theta - a.cot_theta)};
    }
    int quantiles_, grid_;
    std::vector<Hop> hops_;  // quantiles_ + 1 entries, used below kTailStart
    std::vector<Hop> tail_;  // kTailNodes entries, uniform in v = -ln(1 - u) from ln 64 to ln 2^33 (the
                             // largest u of 32 bits)
    double tail_v0_ = 0, tail_inv_dv_ = 0;
    struct Ejection {
        double n_up, eps;
    };
    double log_lo_ = 0, inv_step_ = 0;  // in pseudo_log2 units
    std::vector<Ejection> ejection_;    // grid_ entries
    LagShape lag_;
};

}  // namespace ripples::splash
