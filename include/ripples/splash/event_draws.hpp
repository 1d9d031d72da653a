// The random input of a batch of consecutive landings, drawn ahead of them: word 0 of each
// event's Philox block gives the flat-bed hop l0 ~ P0 (with cot theta(l0)), word 1 the uniform
// of the Poisson draw of ejecta, words 2 and 3 the unit-exponential lags of the first two ejecta.
// None of it depends on the bed, so the whole batch is one vectorisable pass (SIMD clones chosen
// at load time; integer and IEEE-exact arithmetic only, so every clone gives the same bits).
#pragma once

#include "ripples/splash/law_tables.hpp"
#include "ripples/splash/rng.hpp"

#include <cstdint>

namespace ripples::splash {

struct EventDraws {
    static constexpr int size = 16;
    double hop_length[size];  // l0 (d)
    double cot_theta[size];   // cot theta(l0)
    double poisson_u[size];   // uniform in (0, 1)
    double unit_lag[2][size];  // -ln u: lag / eps(l) of the first two ejecta
};

// Fills `out` for events first_event .. first_event + size - 1 of `stream`.
void draw_events(const Stream& stream, const LawTables& tables, std::uint64_t first_event, EventDraws& out);

}  // namespace ripples::splash
