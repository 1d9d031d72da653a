#include "ripples/splash/emergence.hpp"

#include "ripples/splash/theory.hpp"
#include "ripples/error.hpp"
#include "ripples/io/binary.hpp"
#include "ripples/io/output.hpp"

#include <fftw3.h>
#include <gsl/gsl_fit.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

namespace ripples::splash {
namespace {

// Checkpoint: fingerprint, snapshots taken (their times and rows), then the automaton state.
void save_checkpoint(const std::string& path, const std::string& fingerprint, const EmergenceResult& r,
                     const Automaton& a) {
    io::BinaryWriter w;
    w.array(r.spacetime.t);
    w.array(r.spacetime.z);
    std::vector<char> payload = w.bytes();
    const std::vector<char> state = a.save();
    payload.insert(payload.end(), state.begin(), state.end());
    io::write_checkpoint(path, "RIPPLES-EMERGENCE", fingerprint, payload);
}

bool load_checkpoint(const std::string& path, const std::string& fingerprint, EmergenceResult& r,
                     Automaton& a, bool force) {
    const auto payload = io::read_checkpoint(path, "RIPPLES-EMERGENCE", fingerprint, force);
    if (!payload) return false;
    io::BinaryReader in(*payload, path);
    in.array(r.spacetime.t);
    in.array(r.spacetime.z);
    a.restore(in.rest());
    return true;
}

}  // namespace

void analyse_spectrum(EmergenceResult& r, double length, double late_fraction) {
    const std::size_t nx = r.spacetime.x.size(), nt = r.spacetime.t.size();
    const std::size_t first = static_cast<std::size_t>(std::floor(nt * (1.0 - late_fraction)));
    const std::size_t modes = nx / 2;
    std::vector<double> in(nx);
    std::vector<std::complex<double>> out(nx / 2 + 1);
    fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(nx), in.data(),
                                          reinterpret_cast<fftw_complex*>(out.data()), FFTW_ESTIMATE);
    std::vector<std::vector<std::complex<double>>> amp(nt - first,
                                                       std::vector<std::complex<double>>(modes + 1));
    r.power.assign(modes, 0.0);
    r.wavelength.resize(modes);
    for (std::size_t n = 1; n <= modes; ++n) r.wavelength[n - 1] = length / n;
    for (std::size_t j = first; j < nt; ++j) {
        for (std::size_t i = 0; i < nx; ++i) in[i] = r.spacetime.z[j * nx + i];
        fftw_execute(plan);
        for (std::size_t n = 1; n <= modes; ++n) {
            amp[j - first][n] = out[n] * (2.0 / nx);  // Z^_n, the convention of Automaton::mode()
            r.power[n - 1] += std::norm(amp[j - first][n]) / (nt - first);
        }
    }
    fftw_destroy_plan(plan);
    std::size_t peak = 1;
    for (std::size_t n = 1; n <= modes; ++n)
        if (r.power[n - 1] > r.power[peak - 1]) peak = n;
    // Power-weighted mode number and phase velocity over the peak and its neighbours.
    double wsum = 0, nsum = 0, csum = 0;
    for (std::size_t n = peak > 2 ? peak - 2 : 1; n <= std::min(modes, peak + 2); ++n) {
        const double w = r.power[n - 1];
        const double k = 2 * M_PI * n / length;
        std::vector<double> t, ph;
        double last = 0;
        for (std::size_t j = 0; j < amp.size(); ++j) {
            double p = std::arg(amp[j][n]);
            if (j > 0) {
                while (p - last > M_PI) p -= 2 * M_PI;
                while (p - last < -M_PI) p += 2 * M_PI;
            }
            last = p;
            t.push_back(r.spacetime.t[first + j]);
            ph.push_back(p);
        }
        double c0, c1, v00, v01, v11, ss;
        gsl_fit_linear(t.data(), 1, ph.data(), 1, t.size(), &c0, &c1, &v00, &v01, &v11, &ss);
        wsum += w;
        nsum += w * n;
        csum += w * (-c1 / k);
    }
    r.lambda_emergent = length / (nsum / wsum);
    r.c_emergent = csum / wsum;
}

EmergenceResult run_emergence(const TransportLaws& laws, const EmergenceOptions& o) {
    if (o.snapshots < 8) throw InputError("--snapshots", "--snapshots must be >= 8");
    if (!(o.duration >= 0) || !std::isfinite(o.duration))
        throw InputError("--duration", "--duration must be >= 0 (d/phi0)");
    EmergenceResult r;
    r.duration = o.duration > 0 ? o.duration : 5.0 / fastest_growth_rate(laws);
    Automaton a(laws, o.settings);
    const std::size_t nx = static_cast<std::size_t>(a.cells());
    r.spacetime.x.resize(nx);
    for (std::size_t i = 0; i < nx; ++i) r.spacetime.x[i] = (i + 0.5) * a.dx();
    const double per_event = o.settings.resolution.quantum * a.dx() / a.length();
    if (!(r.duration / per_event <= 1e14))
        throw InputError("--duration", "--duration " + io::show_number(r.duration) + " d/phi0 is " +
                                           io::show_number(r.duration / per_event) +
                                           " landings: at most 1e14");
    io::require_memory("--snapshots", 8.0 * static_cast<double>(nx) * (o.snapshots + 1.0),
                       "a space-time of " + std::to_string(nx) + " cells x " +
                           std::to_string(o.snapshots + 1) + " snapshots");
    const auto chunk =
        static_cast<std::uint64_t>(std::max(1.0, std::round(r.duration / o.snapshots / per_event)));

    bool resumed = !o.checkpoint.empty() && load_checkpoint(o.checkpoint, o.fingerprint, r, a, o.force);
    if (resumed && o.progress)
        std::fprintf(stderr, "splash: resumed at snapshot %zu of %d\n", r.spacetime.t.size(), o.snapshots);
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t e0 = a.events();
    while (static_cast<int>(r.spacetime.t.size()) <= o.snapshots) {
        if (!r.spacetime.t.empty()) a.run(chunk);
        r.spacetime.t.push_back(a.time());
        for (double z : a.heights()) r.spacetime.z.push_back(static_cast<float>(z));
        const int done = static_cast<int>(r.spacetime.t.size()) - 1;
        if (!o.checkpoint.empty() && done > 0 && done < o.snapshots &&
            (done % o.checkpoint_every == 0 || done == o.stop_after))
            save_checkpoint(o.checkpoint, o.fingerprint, r, a);
        if (o.stop_after > 0 && done == o.stop_after) std::_Exit(3);
        if (o.progress && done > 0 && (done % 10 == 0 || done == o.snapshots)) {
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            const double rate = (a.events() - e0) / std::max(secs, 1e-9);
            std::fprintf(stderr, "splash: snapshot %d/%d, %.2f Mevents/s, ETA %.0f s\n", done, o.snapshots,
                         rate * 1e-6, (o.snapshots - done) * chunk / std::max(rate, 1e-9));
        }
    }
    r.events = a.events();
    analyse_spectrum(r, a.length(), o.late_fraction);
    if (!o.checkpoint.empty()) std::remove(o.checkpoint.c_str());
    return r;
}

}  // namespace ripples::splash
