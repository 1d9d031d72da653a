// Growth rate and speed of one bed mode from the automaton: start from
// Z = A cos(kx) with slope kA small, follow Z^(t) (Methods: Z^(t) ~ e^{(sigma - ikc) t}), fit
// sigma to ln|Z^| and c to -arg Z^ / k over the linear regime, for an ensemble of members with
// independent random streams; sigma_err and c_err are standard errors over the members.
#pragma once

#include "ripples/splash/automaton.hpp"

#include <functional>
#include <string>
#include <vector>

namespace ripples::splash {

struct GrowthOptions {
    double lambda = 250;  // wavelength (d)
    int members = 8;      // members per round (each an antithetic pair by default)
    // Rounds of `members` are added until sigma_err <= target_error * sigma_max (the analytic
    // relation's, exponential lag) or max_members is reached; 0 = one round. The rounds depend
    // only on member results, so the outcome is the same for any thread count and after resume.
    double target_error = 0.05;
    int max_members = 64;
    // Initial k A. The antithetic pair cancels the even orders of the mode's response, not the cubic
    // one: sigma comes out low by ~(k A)^2 (Venus at 500 d: -4.0 % at k A = 0.02, -0.9 +- 1.5 % at
    // 0.01; validation/splash_convergence/knobs), at the price of a noisier Z^ at small k A.
    double slope = 0.01;
    double duration = 0;       // d/phi0; 0: 1 / sigma_max of the analytic relation (exponential lag)
    double min_length = 1000;  // the domain is the smallest whole number of wavelengths >= this (d)
    // A member stops once <cot theta>_n k|Z^| exceeds this: the hop change dl = cot theta dZ is
    // then no longer small next to the wavelength (the end of the linear regime).
    double max_nonlinearity = 0.1;
    // A member also stops once |Z^| has decayed below this fraction of its start: the rest of a
    // damped mode is noise.
    double min_decay = 0.36787944117144233;  // 1/e
    int samples = 120;                       // points of Z^(t) per member
    bool antithetic = true;  // each member a pair started from +-A cos(kx) on one stream (growth.cpp)
    Settings settings;       // resolution, regulation, seed (member is set per member)
    int threads = 1;
    std::string checkpoint;  // journal of finished members ("" = none)
    std::string fingerprint;
    bool force = false;  // discard another command's journal
    bool progress = false;
};

struct MemberGrowth {
    double sigma = 0, c = 0;
    double final_slope = 0;  // k|Z^| at the end
    std::uint64_t events = 0;
};

struct GrowthResult {
    double sigma = 0, sigma_err = 0, c = 0, c_err = 0;  // phi0/d and phi0
    double length = 0, duration = 0, amplitude = 0;     // d, d/phi0, d
    std::uint64_t events = 0;
    double target = 0;  // sigma_err aimed at (phi0/d); 0 = none
    bool target_reached = false;
    std::vector<MemberGrowth> members;
};

GrowthResult measure_growth(const TransportLaws& laws, const GrowthOptions& options);

// One member, exposed for tests: returns the fit and fills series with (t, Z^) samples.
MemberGrowth grow_member(const TransportLaws& laws, const GrowthOptions& options, std::uint32_t member,
                         double duration,
                         std::vector<std::pair<double, std::complex<double>>>* series = nullptr);

}  // namespace ripples::splash
