// The linear theory the automaton is compared with: the dispersion relation with the exact
// transform of the automaton's lag distribution (not the first-order expansion).
#pragma once

#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/dispersion/summary.hpp"

namespace ripples::splash {

inline dispersion::DispersionRelation matching_theory(const TransportLaws& laws) {
    return dispersion::DispersionRelation(
        laws, {.lag = laws.lag_shape() == LagShape::exponential ? dispersion::LagModel::exponential
                                                                : dispersion::LagModel::fixed});
}

// Growth rate of the fastest mode of that theory; InputError if nothing grows (for default durations).
double fastest_growth_rate(const TransportLaws& laws);

}  // namespace ripples::splash
