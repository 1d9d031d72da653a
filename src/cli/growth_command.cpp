// ripples growth: sigma(k) and c(k) from DEM runs on a sinusoidal bed (dem/mode_growth.hpp).
#include "commands.hpp"

#include "ripples/calibrate/events.hpp"
#include "ripples/dem/mode_growth.hpp"
#include "ripples/error.hpp"
#include "ripples/io/netcdf.hpp"
#include "ripples/io/output.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace ripples::cli {
namespace {

struct GrowthArgs {
    std::vector<std::string> surfaces, modes, events;  // one of surfaces, modes: the runs
    std::string out, modulation_out, command;
    int hop_bins = 12;
    double wavelength = 0, phi0 = 0;
    dem::FitWindow window;
    bool summary = false;
};

const std::vector<std::string>& runs(const GrowthArgs& a) { return a.modes.empty() ? a.surfaces : a.modes; }

int mode_number(const io::SpaceTime& s, double wavelength, const std::string& path) {
    const double length = (s.x[1] - s.x[0]) * static_cast<double>(s.x.size());
    const double n = length / wavelength;
    if (!(wavelength > 0) || !(std::abs(n - std::round(n)) <= 1e-6 * n) || std::round(n) < 1)
        throw InputError("--wavelength", "--wavelength " + io::show_number(wavelength) +
                                             " d is not a whole fraction of the bed length " +
                                             io::show_number(length) + " d of " + path);
    return static_cast<int>(std::lround(n));
}

// Every run's mode fit and, with --events, its flux modulations, in the order of --surface.
struct Measured {
    std::vector<dem::ModeFit> fits;
    std::vector<dem::FluxModulations> modulations;
    std::vector<double> impact_rate;  // impacts per d per sqrt(d/g) in the fit window
    std::ostringstream series;        // the CSV rows of Z^(t)
};

// The run's mode series and |Z^| of 2k and 3k (nan where the bed has no such mode).
dem::ModeSeries read_run(const GrowthArgs& a, std::size_t r, std::vector<double>& abs_2k,
                         std::vector<double>& abs_3k) {
    if (!a.modes.empty()) return dem::read_mode_csv(a.modes[r], a.wavelength, &abs_2k, &abs_3k);
    const io::SpaceTime s = io::read_spacetime(a.surfaces[r]);
    if (s.x.size() < 8) throw InputError("--surface", a.surfaces[r] + ": fewer than 8 cells");
    const int n = mode_number(s, a.wavelength, a.surfaces[r]);
    const std::size_t half = s.x.size() / 2;
    for (int h : {2, 3}) {
        std::vector<double>& abs = h == 2 ? abs_2k : abs_3k;
        const dem::ModeSeries mh =
            static_cast<std::size_t>(h * n) <= half ? dem::mode_series(s, h * n) : dem::ModeSeries{};
        for (std::size_t j = 0; j < s.t.size(); ++j) abs.push_back(mh.t.empty() ? NAN : std::abs(mh.mode[j]));
    }
    return dem::mode_series(s, n);
}

void measure_run(const GrowthArgs& a, std::size_t r, Measured& out) {
    const double k = 2 * M_PI / a.wavelength;
    const std::string& source = runs(a)[r];
    std::vector<double> abs_2k, abs_3k;
    const dem::ModeSeries m = read_run(a, r, abs_2k, abs_3k);
    for (std::size_t j = 0; j < m.t.size(); ++j)
        out.series << r << ',' << io::format_number(m.t[j]) << ',' << io::format_number(m.mode[j].real())
                   << ',' << io::format_number(m.mode[j].imag()) << ',' << io::format_number(abs_2k[j]) << ','
                   << io::format_number(abs_3k[j]) << '\n';
    try {
        out.fits.push_back(dem::fit_mode(m, k, a.window));
    } catch (const InputError& e) {
        throw InputError(a.modes.empty() ? "--surface" : "--mode", source + ": " + e.what());
    }
    if (a.events.empty()) return;
    const calibrate::EventLog log = calibrate::read_event_log(a.events[r]);
    const dem::ModeFit& fit = out.fits.back();
    out.modulations.push_back(dem::flux_modulations(log, m, k, fit.t_begin, fit.t_end, a.hop_bins));
    out.impact_rate.push_back(static_cast<double>(out.modulations.back().impacts.events) /
                              (log.length * std::max(fit.t_end - fit.t_begin, 1e-300)));
}

void write_series(const GrowthArgs& a, const dem::EnsembleFit& e, const Measured& m) {
    io::Header h("growth");
    h.add("content", "complex amplitude Z^(t) of the mode lambda = " + io::format_number(a.wavelength) +
                         " d (|Z^| of 2k and 3k) per run")
        .add("units", "t in sqrt(d/g); Z^ in d, (2/N) sum Z_i e^{-i k x_i}")
        .add("fit", "sigma = " + io::format_number(e.sigma) + " +- " + io::format_number(e.sigma_err) +
                        " 1/sqrt(d/g), c = " + io::format_number(e.c) + " +- " + io::format_number(e.c_err) +
                        " sqrt(g d), errors " +
                        (e.errors_from_runs ? "from the scatter of the runs" : "of the single run's fit"))
        .add("command", a.command);
    for (std::size_t r = 0; r < runs(a).size(); ++r) h.add("run " + std::to_string(r), runs(a)[r]);
    io::write_atomically(a.out, h.render() + "run,t,re_k,im_k,abs_2k,abs_3k\n" + m.series.str());
}

void print_summary(const GrowthArgs& a, const dem::EnsembleFit& e, const Measured& m) {
    io::JsonObject j;
    j.add("version", io::version())
        .add("lambda", a.wavelength)
        .add("runs", static_cast<long long>(m.fits.size()))
        .add("sigma", e.sigma)
        .add("sigma_err", e.sigma_err)
        .add("c", e.c)
        .add("c_err", e.c_err)
        .add("errors_from_runs", e.errors_from_runs)
        .add("t_begin", m.fits.front().t_begin)
        .add("t_end", m.fits.front().t_end)
        .add("points", static_cast<long long>(m.fits.front().points));
    if (a.phi0 > 0)
        j.add("phi0", a.phi0)
            .add("sigma_phi0", e.sigma / a.phi0)
            .add("sigma_phi0_err", e.sigma_err / a.phi0)
            .add("c_phi0", e.c / a.phi0)
            .add("c_phi0_err", e.c_err / a.phi0);
    if (!m.modulations.empty()) {
        const dem::Modulation fd = dem::mean_modulation(m.modulations, &dem::FluxModulations::impacts);
        const dem::Modulation fu = dem::mean_modulation(m.modulations, &dem::FluxModulations::liftoffs);
        double rate = 0;
        for (double v : m.impact_rate) rate += v / static_cast<double>(m.impact_rate.size());
        j.add("F_down_re", fd.value.real())
            .add("F_down_im", fd.value.imag())
            .add("F_down_err", fd.err)
            .add("F_up_re", fu.value.real())
            .add("F_up_im", fu.value.imag())
            .add("F_up_err", fu.err)
            .add("impact_rate", rate);
    }
    std::cout << j.str() << "\n";
}

void write_modulations(const GrowthArgs& a, const std::vector<dem::FluxModulations>& modulations) {
    std::ostringstream csv;
    csv << io::Header("growth")
               .add("content",
                    "impact-flux amplification A(l) = R + iS per hop length (psi^(l) = psi0(l) A(l) k Z^), "
                    "and F_down, F_up "
                    "(phi^ = phi0 F k Z^), each run over its fit window, for lambda = " +
                        io::format_number(a.wavelength) + " d")
               .add("units", "l in d; A, F dimensionless; err: standard error of each component")
               .add("command", a.command)
               .render()
        << "run,what,l_lo,l_hi,events,re,im,err\n";
    for (std::size_t r = 0; r < modulations.size(); ++r) {
        const dem::FluxModulations& f = modulations[r];
        auto row = [&](const std::string& what, double lo, double hi, const dem::Modulation& m) {
            csv << r << ',' << what << ',' << io::format_number(lo) << ',' << io::format_number(hi) << ','
                << m.events << ',' << io::format_number(m.value.real()) << ','
                << io::format_number(m.value.imag()) << ',' << io::format_number(m.err) << '\n';
        };
        row("F_down", 0, 0, f.impacts);
        row("F_up", 0, 0, f.liftoffs);
        for (std::size_t b = 0; b < f.by_hop.size(); ++b) row("A", f.hop_lo[b], f.hop_hi[b], f.by_hop[b]);
    }
    io::write_atomically(a.modulation_out, csv.str());
}

void run(GrowthArgs& a) {
    if (a.out.empty() && !a.summary)
        throw InputError("--out", "nothing would be written: give --out FILE, --summary, or both");
    if (!(a.phi0 >= 0) || !std::isfinite(a.phi0))
        throw InputError("--phi0", "--phi0 must be >= 0 (0 = no normalisation)");
    const double max_slope = a.window.max_slope, min_slope = a.window.min_slope;
    io::require("--max-slope", max_slope, max_slope > 0 && max_slope <= 10, "in (0, 10]");
    io::require("--min-slope", min_slope, min_slope >= 0 && min_slope < max_slope, "in [0, --max-slope)");
    if (a.surfaces.empty() == a.modes.empty())
        throw InputError("--surface",
                         "give the runs either as --surface (surface.nc) or as --mode (mode.csv)");
    if (!a.events.empty() && a.events.size() != runs(a).size())
        throw InputError("--events", "--events: give one event log per run (" +
                                         std::to_string(runs(a).size()) +
                                         "), in the order of --surface or --mode");
    if (!a.modulation_out.empty() && a.events.empty())
        throw InputError("--modulation-out", "--modulation-out needs --events");
    Measured m;
    for (std::size_t r = 0; r < runs(a).size(); ++r) measure_run(a, r, m);
    const dem::EnsembleFit e = dem::combine(m.fits);
    if (!a.out.empty()) write_series(a, e, m);
    if (a.summary) print_summary(a, e, m);
    if (!a.modulation_out.empty()) write_modulations(a, m.modulations);
}

}  // namespace

void add_growth_command(CLI::App& app, int argc, char** argv) {
    auto a = std::make_shared<GrowthArgs>();
    for (int i = 0; i < argc; ++i) a->command += (i ? " " : "") + std::string(argv[i]);
    CLI::App* cmd = app.add_subcommand(
        "growth",
        "Growth rate sigma and speed c of one bed mode from DEM runs started on a sinusoidal bed (ripples "
        "dem --wavelength "
        "--amplitude): the mode's complex amplitude Z^(t) from each run's surface.nc (FFTW) or mode.csv, "
        "ln|Z^| and arg Z^ fitted linearly "
        "from --skip to the end of the linear regime; with several runs (independent seeds) the errors are "
        "the standard error "
        "of their mean. Units: sigma in 1/sqrt(d/g), c in sqrt(g d); with --phi0, also in phi0/d and phi0.");
    CLI::Option* surface = cmd->add_option("--surface", a->surfaces, "surface.nc of each run (one or more)")
                               ->check(CLI::ExistingFile);
    cmd->add_option(
           "--mode", a->modes,
           "instead of --surface: mode.csv of each run (the series `ripples dem --wavelength` wrote; "
           "its mode must be --wavelength)")
        ->check(CLI::ExistingFile)
        ->excludes(surface);
    cmd->add_option("--wavelength", a->wavelength,
                    "wavelength of the mode (d); a whole fraction of the bed length")
        ->required();
    cmd->add_option("--skip", a->window.skip_time,
                    "start-up transient left out (sqrt(d/g)); negative: the larger of 20 sqrt(d/g) and 10 % "
                    "of the series")
        ->capture_default_str();
    cmd->add_option("--max-slope", a->window.max_slope,
                    "the fit ends where the slope k|Z^| first exceeds this")
        ->capture_default_str();
    cmd->add_option("--min-slope", a->window.min_slope,
                    "the fit ends where the slope k|Z^| first falls below this (a decaying mode lost in the "
                    "bed's noise; 0 = never)")
        ->capture_default_str();
    cmd->add_option("--phi0", a->phi0,
                    "flat-bed vertical flux phi0 in bed height per time (d/sqrt(d/g)) for the normalised "
                    "results; 0 = none")
        ->capture_default_str();
    cmd->add_option(
        "--events", a->events,
        "events.csv of each run, in the order of --surface or --mode: the flux modulation rates F_down, "
        "F_up (phi^ = phi0 F k Z^) "
        "and A(l) = R + iS per hop length over the fit window");
    cmd->add_option("--hop-bins", a->hop_bins, "log bins of the hop length for A(l)")->capture_default_str();
    cmd->add_option("--modulation-out", a->modulation_out,
                    "CSV of F_down, F_up and A(l) per run (needs --events)");
    cmd->add_option("--out", a->out, "CSV of the mode series Z^(t) of every run (optional with --summary)");
    cmd->add_flag("--summary", a->summary,
                  "JSON on stdout: sigma, sigma_err (1/sqrt(d/g)), c, c_err (sqrt(g d)), the window of the "
                  "first run; with --phi0, "
                  "sigma_phi0 (phi0/d) and c_phi0 (phi0); with --events, F_down_re/_im/_err, "
                  "F_up_re/_im/_err and impact_rate "
                  "(impacts per d per sqrt(d/g))");
    cmd->callback([a] { run(*a); });
}

}  // namespace ripples::cli
