#include "ripples/splash/fluxes.hpp"

#include "ripples/error.hpp"

#include <cmath>
#include <vector>

namespace ripples::splash {
namespace {

struct FluxObserver {
    double k;
    std::complex<double> down = 0, up = 0;
    std::uint64_t landings = 0;
    void landed(double x_up, double /*l0*/, double l, int, double) {
        down += std::polar(1.0, -k * (x_up + l));
        ++landings;
    }
    void ejected(double x_down, double eps, double) { up += std::polar(1.0, -k * (x_down + eps)); }
};

}  // namespace

FluxModulation measure_flux_modulation(const TransportLaws& laws, Settings settings, double lambda,
                                       double slope, std::uint64_t events, int batches) {
    if (batches < 2) throw InputError("batches", "flux modulation: need at least 2 batches");
    settings.frozen_bed = true;
    settings.length = lambda * std::max(1.0, std::ceil(settings.length / lambda - 1e-9));
    Automaton a(laws, settings);
    const double k = 2 * M_PI / lambda;
    std::vector<double> bed(a.cells());
    for (int i = 0; i < a.cells(); ++i) bed[i] = slope / k * std::cos(k * (i + 0.5) * a.dx());
    a.set_bed(bed);
    a.track_mode(k);
    const std::complex<double> zhat = a.mode();  // of the quantised bed

    a.run(events / 10);  // let the fluxes settle into their modulated equilibrium
    std::vector<std::complex<double>> fd, fu;
    const std::uint64_t per = events / batches;
    for (int b = 0; b < batches; ++b) {
        FluxObserver obs{k};
        a.run(per, obs);
        // phi^/phi0 = 2 sum e^{-ikx} / (number of impacts): the (2/L) convention of Z^.
        const double norm = 2.0 / (static_cast<double>(obs.landings) * k);
        fd.push_back(obs.down * norm / zhat);
        fu.push_back(obs.up * norm / zhat);
    }
    FluxModulation out;
    out.events = per * batches;
    auto mean_err = [&](const std::vector<std::complex<double>>& v, std::complex<double>& mean, double& err) {
        mean = 0;
        for (auto z : v) mean += z / static_cast<double>(v.size());
        double ss = 0;
        for (auto z : v) ss += std::norm(z - mean);
        err = std::sqrt(ss / (v.size() - 1) / v.size());
    };
    mean_err(fd, out.flux_down, out.flux_down_err);
    mean_err(fu, out.flux_up, out.flux_up_err);
    std::vector<std::complex<double>> om(fd.size());
    for (std::size_t b = 0; b < fd.size(); ++b) om[b] = fd[b] - fu[b];
    mean_err(om, out.omega, out.omega_err);
    return out;
}

}  // namespace ripples::splash
