// Crossing events: a grain's centre crossing the plane 0.7 d above the local coarse-grained
// surface, upward (a lift-off) or downward (an impact). The common input of calibration,
// written by `ripples dem` and by the synthetic generator, readable from other DEMs.
//
// File format (CSV, '#' comment lines first, stating units and provenance):
//   grain,t,x,z,vx,vz,direction
// grain: integer id; t in sqrt(d/g); x, z in d, x unwrapped (continuous along each grain's
// path, so that hops longer than the periodic length L come out right; lags are taken modulo
// L); vx, vz in sqrt(g d); direction: +1 upward (lift-off), -1 downward (impact).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ripples::calibrate {

struct Crossing {
    std::uint64_t grain = 0;
    double t = 0, x = 0, z = 0, vx = 0, vz = 0;
    int direction = 0;  // +1 up, -1 down
};

struct EventLog {
    double length = 0;  // periodic domain length (d), from the "# length:" header line
    std::vector<Crossing> crossings;
    std::string source;
};

EventLog read_event_log(const std::string& path);  // throws InputError with file:line
void write_event_log(const std::string& path, const EventLog& log, const std::string& header);

}  // namespace ripples::calibrate
