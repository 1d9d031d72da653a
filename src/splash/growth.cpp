#include "ripples/splash/growth.hpp"

#include "ripples/splash/theory.hpp"
#include "ripples/error.hpp"
#include "ripples/parallel.hpp"
#include "ripples/io/journal.hpp"
#include "ripples/io/output.hpp"

#include <gsl/gsl_fit.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace ripples::splash {
namespace {

double domain_length(const GrowthOptions& o) {
    return o.lambda * std::max(1.0, std::ceil(o.min_length / o.lambda - 1e-9));
}

void check(const GrowthOptions& o) {
    if (!(o.lambda > 0) || !std::isfinite(o.lambda))
        throw InputError("--lambda", "--lambda must be a finite wavelength > 0 (d)");
    if (o.members < 2 || o.members > 100000)
        throw InputError("--members", "--members must lie in [2, 100000] (standard errors need two)");
    if (!(o.target_error >= 0) || !std::isfinite(o.target_error))
        throw InputError("--target-error",
                         "--target-error must be >= 0 (fraction of sigma_max; 0 = one round of --members)");
    if (o.max_members < o.members || o.max_members > 100000)
        throw InputError("--max-members", "--max-members must lie in [--members, 100000]");
    if (!(o.slope > 0 && o.slope < 0.5))
        throw InputError("--slope", "--slope (initial k A) must lie in (0, 0.5)");
    if (!(o.duration >= 0) || !std::isfinite(o.duration))
        throw InputError("--duration", "--duration must be >= 0 (d/phi0; 0 = automatic)");
    if (o.samples < 8) throw InputError("--samples", "--samples must be >= 8");
    if (o.lambda < 4 * o.settings.resolution.dx)
        throw InputError("--lambda", "--lambda must span at least 4 lattice cells");
}

}  // namespace

double fastest_growth_rate(const TransportLaws& laws) {
    const dispersion::Summary s = dispersion::summarize(matching_theory(laws));
    if (!s.sigma_max || !(*s.sigma_max > 0))
        throw InputError(
            "--duration",
            "no unstable mode in the analytic relation to set the duration from; give --duration");
    return *s.sigma_max;
}

namespace {

// sigma from the slope of ln|Z^|(t), c = -(d phase/dt)/k (least squares, GSL).
void fit_growth(const std::vector<double>& t, const std::vector<double>& log_amp,
                const std::vector<double>& phase, double k, MemberGrowth& out) {
    if (t.size() < 4)
        throw InputError("--slope",
                         "the mode left the linear regime before 4 samples; lower --slope or --duration");
    double c0, c1, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(t.data(), 1, log_amp.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    out.sigma = c1;
    gsl_fit_linear(t.data(), 1, phase.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    out.c = -c1 / k;
}

void start_mode(Automaton& a, double k, double amplitude) {
    std::vector<double> bed(a.cells());
    for (int i = 0; i < a.cells(); ++i) bed[i] = amplitude * std::cos(k * (i + 0.5) * a.dx());
    a.set_bed(bed);
    a.track_mode(k);
}

}  // namespace

MemberGrowth grow_member(const TransportLaws& laws, const GrowthOptions& o, std::uint32_t member,
                         double duration, std::vector<std::pair<double, std::complex<double>>>* series) {
    Settings s = o.settings;
    s.length = domain_length(o);
    s.member = member;
    // Antithetic pair (o.antithetic): a second automaton on the same random stream starts from
    // -A cos(kx). The shot noise of the two beds is largely common, the mode's response has
    // opposite sign, so the half difference keeps the linear response and cancels most of the
    // noise and every even-order (nonlinear) term.
    const auto tables = std::make_shared<const LawTables>(laws);
    Automaton a(tables, s);
    std::optional<Automaton> b;
    const double k = 2 * M_PI / o.lambda;
    start_mode(a, k, o.slope / k);
    if (o.antithetic) start_mode(b.emplace(tables, s), k, -o.slope / k);
    const double cot_n = laws.moments().mean_cot_theta_n;
    auto mode = [&] { return b ? 0.5 * (a.mode() - b->mode()) : a.mode(); };

    // Events per sample: time advances q dx / L per landing.
    const double per_event = s.resolution.quantum * a.dx() / a.length();
    const auto chunk =
        static_cast<std::uint64_t>(std::max(1.0, std::round(duration / o.samples / per_event)));
    std::vector<double> t, log_amp, phase;
    double last = std::arg(a.mode());
    const double start = std::abs(mode());
    MemberGrowth out;
    for (int j = 0; j <= o.samples; ++j) {
        if (j > 0) {
            a.run(chunk);
            if (b) b->run(chunk);
        }
        const std::complex<double> z = mode();
        double ph = std::arg(z);
        while (ph - last > M_PI) {
            ph -= 2 * M_PI;
        }
        while (ph - last < -M_PI) {
            ph += 2 * M_PI;
        }
        last = ph;
        if (series) series->emplace_back(a.time(), z);
        out.final_slope = k * std::max(std::abs(a.mode()), b ? std::abs(b->mode()) : 0.0);
        // Skip the first 5 % (the flux modulation settling into its modulated equilibrium).
        if (j >= o.samples / 20) {
            t.push_back(a.time());
            log_amp.push_back(std::log(std::abs(z)));
            phase.push_back(ph);
        }
        if (out.final_slope * cot_n > o.max_nonlinearity) break;        // leaving the linear regime
        if (std::abs(z) < o.min_decay * start && t.size() >= 8) break;  // decayed into the noise
    }
    out.events = a.events() + (b ? b->events() : 0);
    fit_growth(t, log_amp, phase, k, out);
    return out;
}

namespace {

// The run's duration (automatic: 1/sigma_max), amplitude and target error; the landings it costs checked.
void plan(const TransportLaws& laws, const GrowthOptions& o, GrowthResult& r) {
    r.length = domain_length(o);
    double sigma_max = 0;
    if (o.duration == 0 || o.target_error > 0) {
        try {
            sigma_max = fastest_growth_rate(laws);
        } catch (const InputError&) {
            if (o.duration == 0) throw;
        }
    }
    r.duration = o.duration > 0 ? o.duration : 1.0 / sigma_max;
    // Landings per member: each advances the time by q dx / L.
    const double events =
        2.0 * r.duration * r.length / (o.settings.resolution.quantum * o.settings.resolution.dx);
    if (o.settings.resolution.quantum > 0 && o.settings.resolution.dx > 0 && !(events <= 1e14))
        throw InputError("--duration",
                         "--duration " + io::show_number(r.duration) + " d/phi0 is " +
                             io::show_number(events) +
                             " landings per member: at most 1e14 (shorten it or coarsen --quantum)");
    r.amplitude = o.slope * o.lambda / (2 * M_PI);
    r.target = o.target_error * sigma_max;
}

// Members finished before a kill, read back exactly (hex floats).
std::vector<char> resume(const io::Journal& journal, GrowthResult& r) {
    std::vector<char> done(r.members.size(), 0);
    for (const auto& [i, text] : journal.completed()) {
        if (i >= r.members.size()) continue;
        MemberGrowth& m = r.members[i];
        unsigned long long ev = 0;
        if (std::sscanf(text.c_str(), "%la,%la,%la,%llu", &m.sigma, &m.c, &m.final_slope, &ev) == 4) {
            m.events = ev;
            done[i] = 1;
        }
    }
    return done;
}

// Mean and standard error over the first n members, in member order (thread-count independent).
void summarize_members(GrowthResult& r, int n) {
    double ss = 0, sc = 0;
    r.sigma = r.c = 0;
    r.events = 0;
    for (int i = 0; i < n; ++i) {
        r.sigma += r.members[i].sigma / n;
        r.c += r.members[i].c / n;
        r.events += r.members[i].events;
    }
    for (int i = 0; i < n; ++i) {
        ss += (r.members[i].sigma - r.sigma) * (r.members[i].sigma - r.sigma);
        sc += (r.members[i].c - r.c) * (r.members[i].c - r.c);
    }
    r.sigma_err = std::sqrt(ss / (n - 1) / n);
    r.c_err = std::sqrt(sc / (n - 1) / n);
}

// Members [begin, end) on o.threads threads; each result lands in its own slot and the journal.
class MemberRunner {
public:
    MemberRunner(const TransportLaws& laws, const GrowthOptions& o, GrowthResult& r, io::Journal& journal)
        : laws_(laws), o_(o), r_(r), journal_(journal), done_(resume(journal, r)) {
        for (char d : done_) finished_ += d;
    }

    void run(int begin, int end) {
        std::atomic<int> next{begin};
        std::exception_ptr failure;
        auto worker = [&] {
            for (int i; (i = next.fetch_add(1)) < end;) {
                if (done_[i]) continue;
                try {
                    record(i, grow_member(laws_, o_, static_cast<std::uint32_t>(i), r_.duration), end);
                } catch (...) {
                    std::lock_guard<std::mutex> g(lock_);
                    if (!failure) failure = std::current_exception();
                    next = end;
                }
            }
        };
        run_on_threads(o_.threads, worker);
        if (failure) std::rethrow_exception(failure);
    }

private:
    void record(int i, const MemberGrowth& m, int end) {
        char text[160];
        std::snprintf(text, sizeof text, "%a,%a,%a,%llu", m.sigma, m.c, m.final_slope,
                      static_cast<unsigned long long>(m.events));
        std::lock_guard<std::mutex> g(lock_);
        r_.members[i] = m;
        done_[i] = 1;
        journal_.append(i, text);
        ++finished_;
        events_run_ += m.events;
        if (!o_.progress) return;
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
        std::fprintf(stderr, "splash: %d/%d members, %.2f Mevents/s, ETA %.0f s\n", finished_, end,
                     events_run_ * 1e-6 / std::max(secs, 1e-9),
                     secs / std::max(1, finished_) * (end - finished_));
    }

    const TransportLaws& laws_;
    const GrowthOptions& o_;
    GrowthResult& r_;
    io::Journal& journal_;
    std::vector<char> done_;
    std::mutex lock_;
    int finished_ = 0;
    std::uint64_t events_run_ = 0;
    const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace

GrowthResult measure_growth(const TransportLaws& laws, const GrowthOptions& o) {
    check(o);
    GrowthResult r;
    plan(laws, o, r);
    r.members.resize(o.max_members);
    io::Journal journal(o.checkpoint, o.fingerprint, o.force);
    MemberRunner runner(laws, o, r, journal);
    int n = 0;
    for (;;) {
        const int end = std::min(o.max_members, n + o.members);
        runner.run(n, end);
        n = end;
        summarize_members(r, n);
        r.target_reached = r.target > 0 && r.sigma_err <= r.target;
        if (r.target == 0 || r.target_reached || n >= o.max_members) break;
        if (o.progress)
            std::fprintf(stderr, "splash: sigma_err %.2g > target %.2g after %d members: another round\n",
                         r.sigma_err, r.target, n);
    }
    r.members.resize(n);
    journal.remove();
    return r;
}

}  // namespace ripples::splash
