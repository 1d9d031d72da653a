#include "ripples/splash/growth.hpp"

#include "ripples/splash/theory.hpp"
#include "ripples/error.hpp"
#include "ripples/io/journal.hpp"

#include <gsl/gsl_fit.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <thread>

namespace ripples::splash {
namespace {

double domain_length(const GrowthOptions& o) { return o.lambda * std::max(1.0, std::ceil(o.min_length / o.lambda - 1e-9)); }

void check(const GrowthOptions& o) {
    if (!(o.lambda > 0) || !std::isfinite(o.lambda)) throw InputError("--lambda", "--lambda must be a finite wavelength > 0 (d)");
    if (o.members < 2 || o.members > 100000) throw InputError("--members", "--members must lie in [2, 100000] (standard errors need two)");
    if (!(o.slope > 0 && o.slope < 0.5)) throw InputError("--slope", "--slope (initial k A) must lie in (0, 0.5)");
    if (!(o.duration >= 0) || !std::isfinite(o.duration)) throw InputError("--duration", "--duration must be >= 0 (d/phi0; 0 = automatic)");
    if (o.samples < 8) throw InputError("--samples", "--samples must be >= 8");
    if (o.lambda < 4 * o.settings.resolution.dx) throw InputError("--lambda", "--lambda must span at least 4 lattice cells");
}

}  // namespace

double fastest_growth_rate(const TransportLaws& laws) {
    const dispersion::Summary s = dispersion::summarize(matching_theory(laws));
    if (!s.sigma_max || !(*s.sigma_max > 0))
        throw InputError("--duration", "no unstable mode in the analytic relation to set the duration from; give --duration");
    return *s.sigma_max;
}

MemberGrowth grow_member(const TransportLaws& laws, const GrowthOptions& o, std::uint32_t member, double duration,
                         std::vector<std::pair<double, std::complex<double>>>* series) {
    Settings s = o.settings;
    s.length = domain_length(o);
    s.member = member;
    Automaton a(laws, s);
    const double k = 2 * M_PI / o.lambda;
    const double amplitude = o.slope / k;
    const double cot_n = laws.moments().mean_cot_theta_n;
    std::vector<double> bed(a.cells());
    for (int i = 0; i < a.cells(); ++i) bed[i] = amplitude * std::cos(k * (i + 0.5) * a.dx());
    a.set_bed(bed);
    a.track_mode(k);

    // Events per sample: time advances q dx / L per landing.
    const double per_event = s.resolution.quantum * a.dx() / a.length();
    const auto chunk = static_cast<std::uint64_t>(std::max(1.0, std::round(duration / o.samples / per_event)));
    std::vector<double> t, log_amp, phase;
    double last = std::arg(a.mode());
    MemberGrowth out;
    for (int j = 0; j <= o.samples; ++j) {
        if (j > 0) a.run(chunk);
        const std::complex<double> z = a.mode();
        double ph = std::arg(z);
        while (ph - last > M_PI) { ph -= 2 * M_PI; }
        while (ph - last < -M_PI) { ph += 2 * M_PI; }
        last = ph;
        if (series) series->emplace_back(a.time(), z);
        out.final_slope = k * std::abs(z);
        // Skip the first 5 % (the flux modulation settling into its modulated equilibrium).
        if (j >= o.samples / 20) {
            t.push_back(a.time());
            log_amp.push_back(std::log(std::abs(z)));
            phase.push_back(ph);
        }
        if (out.final_slope * cot_n > o.max_nonlinearity) break;  // leaving the linear regime
    }
    out.events = a.events();
    if (t.size() < 4) throw InputError("--slope", "the mode left the linear regime before 4 samples; lower --slope or --duration");
    double c0, c1, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(t.data(), 1, log_amp.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    out.sigma = c1;
    gsl_fit_linear(t.data(), 1, phase.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    out.c = -c1 / k;
    return out;
}

GrowthResult measure_growth(const TransportLaws& laws, const GrowthOptions& o) {
    check(o);
    GrowthResult r;
    r.length = domain_length(o);
    r.duration = o.duration > 0 ? o.duration : 1.0 / fastest_growth_rate(laws);
    r.amplitude = o.slope * o.lambda / (2 * M_PI);
    r.members.resize(o.members);
    std::vector<char> done(o.members, 0);

    io::Journal journal(o.checkpoint, o.fingerprint);
    for (const auto& [i, text] : journal.completed())
        if (i < r.members.size()) {
            MemberGrowth& m = r.members[i];
            unsigned long long ev = 0;
            if (std::sscanf(text.c_str(), "%la,%la,%la,%llu", &m.sigma, &m.c, &m.final_slope, &ev) == 4) {
                m.events = ev;
                done[i] = 1;
            }
        }

    std::atomic<int> next{0};
    std::mutex lock;
    int finished = 0;
    for (char d : done) finished += d;
    const auto t0 = std::chrono::steady_clock::now();
    std::exception_ptr failure;
    auto worker = [&] {
        for (int i; (i = next.fetch_add(1)) < o.members;) {
            if (done[i]) continue;
            try {
                const MemberGrowth m = grow_member(laws, o, static_cast<std::uint32_t>(i), r.duration);
                char text[160];
                std::snprintf(text, sizeof text, "%a,%a,%a,%llu", m.sigma, m.c, m.final_slope,
                              static_cast<unsigned long long>(m.events));
                std::lock_guard<std::mutex> g(lock);
                r.members[i] = m;
                journal.append(i, text);
                ++finished;
                if (o.progress) {
                    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    std::fprintf(stderr, "splash: %d/%d members, %.2f Mevents/s, ETA %.0f s\n", finished, o.members,
                                 m.events * 1e-6 * finished / std::max(secs, 1e-9),
                                 secs / std::max(1, finished) * (o.members - finished));
                }
            } catch (...) {
                std::lock_guard<std::mutex> g(lock);
                if (!failure) failure = std::current_exception();
                next = o.members;
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(1, o.threads); ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);

    // Mean and standard error over members, in member order (thread-count independent).
    double ss = 0, sc = 0;
    for (const auto& m : r.members) {
        r.sigma += m.sigma / o.members;
        r.c += m.c / o.members;
        r.events += m.events;
    }
    for (const auto& m : r.members) {
        ss += (m.sigma - r.sigma) * (m.sigma - r.sigma);
        sc += (m.c - r.c) * (m.c - r.c);
    }
    r.sigma_err = std::sqrt(ss / (o.members - 1) / o.members);
    r.c_err = std::sqrt(sc / (o.members - 1) / o.members);
    journal.remove();
    return r;
}

}  // namespace ripples::splash
