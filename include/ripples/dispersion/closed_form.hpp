// Closed-form ModeIntegrals for power-law laws with the first-order lag: every integral is a
// sum of terms \int_{l_min}^inf l^{a-1} e^{-s l} dl = s^{-a} Gamma(a, s l_min), s = 1/mu + i k,
// and the L-type ones are differences of two such terms (e^{-ikl} - 1).
#pragma once

#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/math/power_moment.hpp"

namespace ripples::dispersion {

class ClosedFormIntegrator final : public ModeIntegrator {
public:
    explicit ClosedFormIntegrator(const PowerLawTransport& p);
    ModeIntegrals at(double k) const override;

private:
    // \int l^{a-1} (e^{-s l} - e^{-l/mu}) dl with the k-independent half precomputed.
    class Difference {
    public:
        Difference(double a, double mu, double l0);
        complex at(complex s) const;

    private:
        math::PowerMoment moment_;
        double a_, s0_, l0_;
        complex at_s0_;           // l0 > 0
        double gamma_a1_s0_ = 0;  // l0 = 0: Gamma(a+1) s0^{-a}
    };

    PowerLawTransport p_;
    double to_P0_, to_nP0_;  // 1/norm, 1/(norm <l^gamma_n>)
    math::PowerMoment P0_, J_, J_eps_;
    Difference L_, I1_, I1_eps_, I2_, I2_eps_;
};

}  // namespace ripples::dispersion
