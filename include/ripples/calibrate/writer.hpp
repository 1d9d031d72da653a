// A calibration as a params file that every consumer reads directly: the fitted power laws in
// [transport], the measured tables with counts in [table], errors and flat-bed statistics in
// [fit], and provenance (input, command, version, date).
#pragma once

#include "ripples/calibrate/fit.hpp"

#include <string>

namespace ripples::calibrate {

std::string params_toml(const Calibration& c, const std::string& source, const std::string& command);

}  // namespace ripples::calibrate
