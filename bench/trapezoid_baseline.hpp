// Baseline for the benchmarks: the five mode integrals by a plain trapezoid rule on one fixed
// grid (geometric below 10 d, then uniform at 1/16 of the shortest wavelength). It is what a
// first implementation would do; the benchmarks report speed and accuracy relative to it.
#pragma once

#include "ripples/dispersion/dispersion_relation.hpp"

#include <vector>

namespace ripples::bench {

class TrapezoidIntegrator final : public dispersion::ModeIntegrator {
public:
    TrapezoidIntegrator(const TransportLaws& laws, double shortest_wavelength);
    dispersion::ModeIntegrals at(double k) const override;
    std::size_t points() const { return l_.size(); }

private:
    std::vector<double> l_, weight_, P0_, tP0_, n_, n_slope_, eps_, eps_slope_;
};

}  // namespace ripples::bench
