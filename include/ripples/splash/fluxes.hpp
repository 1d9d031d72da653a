// Flux modulations on a frozen sinusoidal bed: with Z = A cos(kx) held
// fixed, the impact and ejection fluxes settle into their modulated equilibrium and
//   F_down = phi_down^/(phi0 k Z^),  F_up = phi_up^/(phi0 k Z^)   (SI eq. def of F mod rates)
// are measured from the events, with standard errors from batch means. The sharpest test
// of the automaton's rules against SI eqs. Fup and Omega(k).
#pragma once

#include "ripples/splash/automaton.hpp"

#include <complex>

namespace ripples::splash {

struct FluxModulation {
    std::complex<double> flux_down, flux_up;    // F_down, F_up
    double flux_down_err = 0, flux_up_err = 0;  // standard errors of |F|
    std::complex<double> omega;  // F_down - F_up = Omega/(k phi0), per batch: their noise is shared
    double omega_err = 0;
    std::uint64_t events = 0;
};

FluxModulation measure_flux_modulation(const TransportLaws& laws, Settings settings, double lambda,
                                       double slope, std::uint64_t events, int batches = 20);

}  // namespace ripples::splash
