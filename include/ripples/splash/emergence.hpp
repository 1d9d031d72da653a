// Ripples emerging from a flat bed: the automaton runs from Z = 0, with its
// own shot noise as the only seed, and the emergent wavelength and speed are read off the
// spectrum (FFTW) of the late snapshots: the power-weighted peak of |Z^_n|^2 and the phase
// velocity -d arg Z^_n / (k_n dt) of the modes around it.
#pragma once

#include "ripples/io/netcdf.hpp"
#include "ripples/splash/automaton.hpp"

#include <string>
#include <vector>

namespace ripples::splash {

struct EmergenceOptions {
    Settings settings;    // settings.length: the domain (d)
    double duration = 0;  // d/phi0; 0: 5 / sigma_max of the analytic relation
    int snapshots = 200;
    double late_fraction = 0.25;  // the spectrum averages the last quarter of the snapshots
    std::string checkpoint;       // state file for resume ("" = none)
    std::string fingerprint;
    bool force = false;         // discard another command's checkpoint
    int checkpoint_every = 10;  // snapshots between checkpoints
    bool progress = false;
    int stop_after = 0;  // testing: checkpoint and exit (status 3, as if killed) after this snapshot
};

struct EmergenceResult {
    io::SpaceTime spacetime;
    std::vector<double> wavelength, power;  // late-time mean spectrum, per mode n >= 1
    double lambda_emergent = 0;             // d
    double c_emergent = 0;                  // phi0
    double duration = 0;
    std::uint64_t events = 0;
};

EmergenceResult run_emergence(const TransportLaws& laws, const EmergenceOptions& options);

// Spectrum analysis alone (for tests): rows of heights on a periodic domain of the given length.
void analyse_spectrum(EmergenceResult& r, double length, double late_fraction);

}  // namespace ripples::splash
