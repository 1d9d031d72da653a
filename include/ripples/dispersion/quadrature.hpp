// ModeIntegrals by quadrature, for any TransportLaws and any lag model: the hop-length axis
// is cut into panels (geometric near the shortest hop, at most mu/2 wide where P0 decays
// exponentially, split at the knots of tabulated laws) and each oscillatory integral is done
// with the Filon-Legendre rule, whose cost does not grow with k l.
#pragma once

#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/math/filon_legendre.hpp"

#include <vector>

namespace ripples::dispersion {

class QuadratureIntegrator final : public ModeIntegrator {
public:
    QuadratureIntegrator(const TransportLaws& laws, LagModel lag, int nodes_per_panel = 10);
    ModeIntegrals at(double k) const override;
    std::size_t panels() const { return mid_.size(); }

private:
    struct Node {
        double l, P0, tP0, n, n_slope, eps, eps_slope;
    };
    LagTransform lag(double k, const Node& x) const;
    ModeIntegrals first_order(double k) const;
    ModeIntegrals exact_lag(double k) const;
    void add_end_correction(double k, ModeIntegrals& I) const;

    // First-order lag: n~ = n (1 - ik eps) makes every integrand a k-independent amplitude times
    // 1 or -ik, so these products are formed once. Per node: P0, tP0, nP0, n eps P0, n t P0,
    // n eps t P0, n' t P0, (n eps)' t P0.
    static constexpr int kAmplitudes = 8;
    std::vector<double> amplitudes_;  // kAmplitudes per node
    double plain_[kAmplitudes] = {};  // \int amplitude dl (no oscillation)

    LagModel lag_model_;
    math::FilonLegendre rule_;
    std::vector<double> mid_, half_;  // panel centres and half-widths
    std::vector<Node> nodes_;         // rule_.nodes() per panel
    // Integrand below the first panel when the support starts at l = 0 (power-law end).
    bool end_correction_ = false;
    Node end_a_{}, end_b_{};  // at l_start and l_start/2
};

}  // namespace ripples::dispersion
