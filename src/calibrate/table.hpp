// The measured functions on log bins of the hop (Calibration::table), each bin's value the fitted
// law's where the bin cannot measure it.
#pragma once

#include "ripples/calibrate/fit.hpp"

namespace ripples::calibrate::detail {

// Tables on FitOptions::bins log bins from l_min up to the longest hop. A column of a bin holds the
// bin's mean unless the bin has fewer than min_count hops or that mean's relative standard error
// exceeds bin_max_error; then it holds the power-law fit c.fit (with n_up = n_up_1d l^gamma_n) at
// the bin: P0's bin average, the other columns at the bin's geometric centre.
void tabulate(const std::vector<const Impact*>& impacts, double l_min, const FitOptions& o, double n_up_1d,
              Calibration& c);

}  // namespace ripples::calibrate::detail
