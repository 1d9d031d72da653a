// Where ripples turn into antiripples along a 1-D sweep: the mean hop <l>_c at which the speed
// of the fastest-growing mode changes sign, and a fit of the extended-data law (Methods)
//   c(lambda_max)/phi0 = A [ (<l>/<l>_c)^gamma - 1 ]      (the paper: gamma ~ 2/5)
// by GSL's nonlinear least squares, with gamma free and with gamma fixed.
#pragma once

#include <optional>
#include <vector>

namespace ripples::sweep {

struct PowerLawFit {
    double amplitude = 0, mean_hop_critical = 0, exponent = 0;
    double rms = 0;  // root-mean-square residual (phi0)
};

struct CriticalHop {
    std::optional<double> mean_hop_critical;  // linear interpolation in ln <l> at the sign change
    std::optional<PowerLawFit> free_exponent, fixed_exponent;
};

CriticalHop find_critical_hop(const std::vector<double>& mean_hop, const std::vector<double>& speed,
                              double fixed_exponent = 0.4);

}  // namespace ripples::sweep
