#include "ripples/dem/mode_growth.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <fftw3.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ripples::dem {

ModeSeries mode_series(const io::SpaceTime& s, int n) {
    const std::size_t nx = s.x.size(), nt = s.t.size();
    if (nx < 8 || s.z.size() != nx * nt)
        throw InputError("surface", "surface: need at least 8 cells and one row of heights per snapshot");
    const double dx = s.x[1] - s.x[0];
    for (std::size_t i = 1; i < nx; ++i)
        if (!(std::abs(s.x[i] - s.x[i - 1] - dx) <= 1e-6 * dx))
            throw InputError("surface",
                             "surface: the x grid must be uniform (cell " + std::to_string(i) + ")");
    if (n < 1 || static_cast<std::size_t>(n) > nx / 2)
        throw InputError("--wavelength",
                         "the mode number " + std::to_string(n) + " must be in 1.." + std::to_string(nx / 2) +
                             " (the wavelength a divisor of the bed length, at least two cells)");
    SurfaceModes modes(nx, dx, s.x[0]);
    ModeSeries m;
    for (std::size_t j = 0; j < nt; ++j) {
        m.t.push_back(s.t[j]);
        m.mode.push_back(modes.of(&s.z[j * nx])[static_cast<std::size_t>(n)]);
    }
    return m;
}

SurfaceModes::SurfaceModes(std::size_t cells, double dx, double x0)
    : cells_(cells), dx_(dx), x0_(x0), in_(cells), out_(cells / 2 + 1) {
    plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(cells), in_.data(),
                                 reinterpret_cast<fftw_complex*>(out_.data()), FFTW_ESTIMATE);
}

SurfaceModes::~SurfaceModes() { fftw_destroy_plan(static_cast<fftw_plan>(plan_)); }

const std::vector<std::complex<double>>& SurfaceModes::transform() {
    fftw_execute(static_cast<fftw_plan>(plan_));
    const double length = dx_ * static_cast<double>(cells_);
    for (std::size_t n = 0; n < out_.size(); ++n)  // the first centre sits at x0: phases referred to x = 0
        out_[n] *= (2.0 / static_cast<double>(cells_)) *
                   std::polar(1.0, -2 * M_PI * static_cast<double>(n) * x0_ / length);
    return out_;
}

namespace {

// Least-squares slope of y(t) and its error, inflated for serially correlated residuals.
void slope(const std::vector<double>& t, const std::vector<double>& y, double& b, double& err) {
    double c0, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(t.data(), 1, y.data(), 1, t.size(), &c0, &b, &cov00, &cov01, &cov11, &sumsq);
    std::vector<double> r(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) r[i] = y[i] - c0 - b * t[i];
    const double r1 = std::clamp(gsl_stats_lag1_autocorrelation(r.data(), 1, r.size()), 0.0, 0.95);
    err = std::sqrt(cov11 * (1 + r1) / (1 - r1));
}

}  // namespace

ModeFit fit_mode(const ModeSeries& s, double k, const FitWindow& w) {
    if (s.t.empty()) throw InputError("surface", "no snapshots to fit");
    const double span = s.t.back() - s.t.front();
    const double skip = w.skip_time >= 0 ? w.skip_time : std::max(20.0, 0.1 * span);
    std::vector<double> t, amp, phase;
    double last = 0;
    for (std::size_t j = 0; j < s.t.size(); ++j) {
        double ph = std::arg(s.mode[j]);
        if (j > 0) {
            while (ph - last > M_PI) ph -= 2 * M_PI;
            while (ph - last < -M_PI) ph += 2 * M_PI;
        }
        last = ph;
        if (s.t[j] - s.t.front() < skip) continue;
        if (k * std::abs(s.mode[j]) > w.max_slope || k * std::abs(s.mode[j]) < w.min_slope) break;
        t.push_back(s.t[j]);
        amp.push_back(std::log(std::abs(s.mode[j])));
        phase.push_back(ph);
    }
    if (t.size() < 4)
        throw InputError("--skip", "only " + std::to_string(t.size()) +
                                       " snapshots between t = " + io::show_number(s.t.front() + skip) +
                                       " and the end of the linear regime (" + io::show_number(w.min_slope) +
                                       " <= k|Z| <= " + io::show_number(w.max_slope) +
                                       "): need 4; shorten --skip or take more snapshots");
    ModeFit f;
    slope(t, amp, f.sigma, f.sigma_err);
    double w_slope, w_err;
    slope(t, phase, w_slope, w_err);
    f.c = -w_slope / k;
    f.c_err = w_err / k;
    f.t_begin = t.front();
    f.t_end = t.back();
    f.points = t.size();
    return f;
}

namespace {

// Z^ at time t, linear in the complex plane between snapshots (the series is in time order).
std::complex<double> mode_at(const ModeSeries& s, double t) {
    const auto it = std::lower_bound(s.t.begin(), s.t.end(), t);
    if (it == s.t.begin()) return s.mode.front();
    if (it == s.t.end()) return s.mode.back();
    const std::size_t j = static_cast<std::size_t>(it - s.t.begin());
    const double w = (t - s.t[j - 1]) / (s.t[j] - s.t[j - 1]);
    return s.mode[j - 1] + w * (s.mode[j] - s.mode[j - 1]);
}

struct Accumulator {
    std::complex<double> sum = 0;
    double re2 = 0, im2 = 0;
    std::size_t n = 0;
    void add(std::complex<double> v) {
        sum += v;
        re2 += v.real() * v.real();
        im2 += v.imag() * v.imag();
        ++n;
    }
    Modulation result() const {
        Modulation m;
        m.events = n;
        if (n == 0) return m;
        const std::complex<double> mean = sum / static_cast<double>(n);
        m.value = 2.0 * mean;
        if (n > 1) {
            const double vr = (re2 / n - mean.real() * mean.real()) * n / (n - 1),
                         vi = (im2 / n - mean.imag() * mean.imag()) * n / (n - 1);
            m.err = 2.0 * std::sqrt(std::max(vr, vi) / n);
        }
        return m;
    }
};

}  // namespace

FluxModulations flux_modulations(const calibrate::EventLog& log, const ModeSeries& series, double k,
                                 double t_begin, double t_end, int hop_bins) {
    if (series.t.size() < 2)
        throw InputError("--events", "flux modulations need at least two surface snapshots");
    if (hop_bins < 1 || hop_bins > 200) throw InputError("--hop-bins", "--hop-bins must be in [1, 200]");
    FluxModulations f;
    Accumulator down, up;
    std::vector<std::pair<double, std::complex<double>>> hops;  // (l, term) of impacts ending a hop
    std::unordered_map<std::uint64_t, double> last_liftoff;
    std::vector<std::size_t> order(log.crossings.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return log.crossings[a].t < log.crossings[b].t; });
    for (const std::size_t i : order) {
        const calibrate::Crossing& c = log.crossings[i];
        const bool inside = c.t >= t_begin && c.t <= t_end;
        if (inside) {
            const std::complex<double> term = std::polar(1.0, -k * c.x) / (k * mode_at(series, c.t));
            (c.direction < 0 ? down : up).add(term);
            if (c.direction < 0)
                if (const auto it = last_liftoff.find(c.grain);
                    it != last_liftoff.end() && c.x - it->second > 0)
                    hops.emplace_back(c.x - it->second, term);
        }
        if (c.direction > 0)
            last_liftoff[c.grain] = c.x;
        else
            last_liftoff.erase(c.grain);
    }
    f.impacts = down.result();
    f.liftoffs = up.result();
    if (hops.empty()) return f;
    double lo = 1e300, hi = 0;
    for (const auto& [l, term] : hops) {
        lo = std::min(lo, l);
        hi = std::max(hi, l);
    }
    lo = std::max(lo, 1e-3);
    std::vector<Accumulator> bins(static_cast<std::size_t>(hop_bins));
    for (const auto& [l, term] : hops) {
        if (l < lo) continue;
        const int b = std::min(
            hop_bins - 1, static_cast<int>(hop_bins * std::log(l / lo) / std::log(hi / lo * (1 + 1e-12))));
        bins[static_cast<std::size_t>(std::max(b, 0))].add(term);
    }
    for (int b = 0; b < hop_bins; ++b) {
        f.hop_lo.push_back(lo * std::pow(hi / lo, double(b) / hop_bins));
        f.hop_hi.push_back(lo * std::pow(hi / lo, double(b + 1) / hop_bins));
        f.by_hop.push_back(bins[static_cast<std::size_t>(b)].result());
    }
    return f;
}

EnsembleFit combine(std::vector<ModeFit> runs) {
    EnsembleFit e;
    e.runs = std::move(runs);
    const std::size_t n = e.runs.size();
    if (n == 0) throw InputError("--surface", "no runs to combine");
    std::vector<double> sg(n), c(n);
    for (std::size_t i = 0; i < n; ++i) {
        sg[i] = e.runs[i].sigma;
        c[i] = e.runs[i].c;
    }
    e.sigma = gsl_stats_mean(sg.data(), 1, n);
    e.c = gsl_stats_mean(c.data(), 1, n);
    if (n >= 2) {
        e.errors_from_runs = true;
        e.sigma_err = gsl_stats_sd(sg.data(), 1, n) / std::sqrt(static_cast<double>(n));
        e.c_err = gsl_stats_sd(c.data(), 1, n) / std::sqrt(static_cast<double>(n));
    } else {
        e.sigma_err = e.runs[0].sigma_err;
        e.c_err = e.runs[0].c_err;
    }
    return e;
}

Modulation mean_modulation(const std::vector<FluxModulations>& runs, Modulation FluxModulations::*which) {
    if (runs.empty()) throw InputError("--events", "no runs to combine");
    const double n = static_cast<double>(runs.size());
    Modulation m;
    for (const auto& r : runs) {
        m.value += (r.*which).value / n;
        m.events += (r.*which).events;
    }
    double ss = 0, err2 = 0;
    for (const auto& r : runs) {
        const std::complex<double> d = (r.*which).value - m.value;
        ss += std::max(d.real() * d.real(), d.imag() * d.imag());
        err2 += std::pow((r.*which).err, 2) / (n * n);
    }
    m.err = runs.size() >= 2 ? std::sqrt(ss / (n - 1) / n) : std::sqrt(err2);
    return m;
}

}  // namespace ripples::dem
