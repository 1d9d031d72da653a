// Closed-form ModeIntegrals for power-law laws with the first-order lag: every integral is a
// sum of terms \int_{l_min}^inf l^{a-1} e^{-s l} dl = s^{-a} Gamma(a, s l_min), s = 1/mu + i k.
#pragma once

#include "ripples/dispersion/dispersion_relation.hpp"

#include <array>

namespace ripples::dispersion {

class ClosedFormIntegrator final : public ModeIntegrator {
public:
    explicit ClosedFormIntegrator(const PowerLawTransport& p);
    ModeIntegrals at(double k) const override;

private:
    PowerLawTransport p_;
    double norm_;          // \int l^{alpha-1} e^{-l/mu}
    double n_norm_;        // <l^gamma_n>
};

}  // namespace ripples::dispersion
