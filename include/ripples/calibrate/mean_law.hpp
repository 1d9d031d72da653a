// A power law f(l) = a l^gamma fitted to binned means m_b (weights n_b, the bins' event counts) by
// the estimating equations of a gamma quasi-likelihood with log link,
//     sum_b n_b (m_b / f(l_b) - 1) (1, ln l_b) = 0,
// which hold in expectation at the true law whenever each m_b is an unbiased mean. A straight-line fit
// of ln m_b does not: ln of a mean of skewed values (a crossing's cot theta has a tail P(cot > C) ~ C^-2)
// is biased low in the bins without a rare large value. Bins whose mean is <= 0 (lags of the shortest
// hops) are left out: a positive law cannot take them, and with them the equations need not have a root.
#pragma once

#include <string>
#include <vector>

namespace ripples::calibrate {

struct MeanLaw {
    double prefactor = 0, exponent = 0;
};

// Bins with n_b < min_count or m_b <= 0 are left out; throws InputError with fewer than two bins
// left.
// `what` names the function in the messages.
MeanLaw fit_mean_law(const std::vector<double>& l, const std::vector<double>& mean, const std::vector<double>& count,
                     double min_count, const std::string& what = "binned means");

}  // namespace ripples::calibrate
