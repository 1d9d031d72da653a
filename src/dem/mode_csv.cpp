// The bed mode series of a `ripples dem` run from its mode.csv (analyzers.cpp writes it), so that
// a run's growth can be refitted from its small committed output instead of surface.nc.
#include "ripples/dem/mode_growth.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace ripples::dem {

ModeSeries read_mode_csv(const std::string& path, double wavelength, std::vector<double>* abs_2k,
                         std::vector<double>* abs_3k) {
    std::ifstream in(path);
    if (!in) throw InputError("--mode", path + ": cannot open the mode series for reading");
    ModeSeries m;
    std::string line;
    int number = 0;
    bool header = false;
    const std::string content = "# content: the bed mode k = 2 pi / ";
    while (std::getline(in, line)) {
        ++number;
        if (line.empty()) continue;
        const std::string where = path + ":" + std::to_string(number);
        if (line[0] == '#') {
            if (line.rfind(content, 0) == 0) {
                const double lambda = std::strtod(line.c_str() + content.size(), nullptr);
                if (!(std::abs(lambda - wavelength) <= 1e-6 * wavelength))
                    throw InputError("--wavelength",
                                     where + ": the run's mode is lambda = " + io::show_number(lambda) +
                                         " d, not --wavelength " + io::show_number(wavelength) + " d");
            }
            continue;
        }
        if (!header) {
            if (line.rfind("t,zk_re,zk_im", 0) != 0)
                throw InputError(
                    "--mode",
                    where + ": expected the header row t,zk_re,zk_im,... of `ripples dem`'s mode.csv");
            header = true;
            continue;
        }
        double t, re, im, h2 = NAN, h3 = NAN;
        if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &re, &im, &h2, &h3) < 3 ||
            !std::isfinite(t) || !std::isfinite(re) || !std::isfinite(im) ||
            (!m.t.empty() && !(t > m.t.back())))
            throw InputError("--mode", where + ": '" + line.substr(0, 80) +
                                           "': need t,zk_re,zk_im as finite numbers with t increasing");
        m.t.push_back(t);
        m.mode.emplace_back(re, im);
        if (abs_2k) abs_2k->push_back(h2);
        if (abs_3k) abs_3k->push_back(h3);
    }
    if (!header) throw InputError("--mode", path + ": no mode series (header row t,zk_re,zk_im,... missing)");
    return m;
}

}  // namespace ripples::dem
