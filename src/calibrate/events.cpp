#include "ripples/calibrate/events.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace ripples::calibrate {

EventLog read_event_log(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path + ": cannot open the event log for reading");
    EventLog log;
    log.source = path;
    std::string line;
    int number = 0;
    bool header = false;
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        if (line[0] == '#') {
            if (line.rfind("# length:", 0) == 0) log.length = std::strtod(line.c_str() + 9, nullptr);
            continue;
        }
        if (!header) {
            if (line.rfind("grain,t,x,z,vx,vz,direction", 0) != 0)
                throw InputError(path + ":" + std::to_string(number) +
                                 ": expected the header row grain,t,x,z,vx,vz,direction");
            header = true;
            continue;
        }
        Crossing c;
        unsigned long long id;
        if (std::sscanf(line.c_str(), "%llu,%lf,%lf,%lf,%lf,%lf,%d", &id, &c.t, &c.x, &c.z, &c.vx, &c.vz,
                        &c.direction) != 7 ||
            !(c.direction == 1 || c.direction == -1) || !std::isfinite(c.t) || !std::isfinite(c.x) ||
            !std::isfinite(c.vx) || !std::isfinite(c.vz))
            throw InputError(
                path + ":" + std::to_string(number) + ": '" + line +
                "': need grain,t,x,z,vx,vz,direction with finite numbers and direction +1 or -1");
        c.grain = id;
        log.crossings.push_back(c);
    }
    if (!(log.length > 0))
        throw InputError(path + ": no '# length: L' header line (the periodic domain length in d)");
    return log;
}

void write_event_log(const std::string& path, const EventLog& log, const std::string& header) {
    std::ostringstream out;
    out << header << "# length: " << io::format_number(log.length) << "\ngrain,t,x,z,vx,vz,direction\n";
    char buf[200];
    for (const Crossing& c : log.crossings) {
        std::snprintf(buf, sizeof buf, "%llu,%.9g,%.9g,%.4g,%.6g,%.6g,%d\n",
                      static_cast<unsigned long long>(c.grain), c.t, c.x, c.z, c.vx, c.vz, c.direction);
        out << buf;
    }
    io::write_atomically(path, out.str());
}

}  // namespace ripples::calibrate
