// ripples splash: the kinetic splash automaton. Three jobs: the growth of one mode (--lambda),
// the emergence of ripples from a flat bed (--flat), the flux modulations of a frozen bed (--frozen).
#include "cli_util.hpp"
#include "commands.hpp"

#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/dispersion/summary.hpp"
#include "ripples/error.hpp"
#include "ripples/io/journal.hpp"
#include "ripples/io/output.hpp"
#include "ripples/io/params.hpp"
#include "ripples/splash/emergence.hpp"
#include "ripples/splash/fluxes.hpp"
#include "ripples/splash/growth.hpp"
#include "ripples/splash/theory.hpp"

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace ripples::cli {
namespace {

struct SplashArgs {
    std::string params, laws = "power-law", out, checkpoint, surface = "linear";
    // Defaults from the library's own structs, so that the CLI and the library cannot disagree.
    double repose_slope = splash::Settings{}.repose_slope, lambda = 0, slope = splash::GrowthOptions{}.slope,
           duration = 0, length = 0, dx = splash::Resolution{}.dx, quantum = splash::Resolution{}.quantum,
           flight_density = splash::Settings{}.flight_density;
    int members = splash::GrowthOptions{}.members, max_members = splash::GrowthOptions{}.max_members,
        window = 1, snapshots = 200, stop_after = 0, bed_refresh = splash::Settings{}.bed_refresh;
    double target_error = splash::GrowthOptions{}.target_error;
    double events = 4e7;
    std::uint64_t seed = 1;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    bool flat = false, frozen = false, summary = false, plot = true, antithetic = true, force = false;
};

std::string describe(const SplashArgs& a, const splash::Settings& s) {
    std::ostringstream d;
    d << "dx=" << s.resolution.dx << " quantum=" << s.resolution.quantum << " surface=" << a.surface
      << " window=" << a.window << " flight_density=" << s.flight_density
      << " repose_slope=" << s.repose_slope << " bed_refresh=" << s.bed_refresh << " length=" << s.length;
    return d.str();
}

// --flat outputs in --out: the space-time NetCDF, the late-time spectrum and its figure.
void write_emergence(const SplashArgs& a, const splash::Settings& s, splash::EmergenceResult& r) {
    r.spacetime.attributes = {{"title", "bed height Z(x, t) from a flat bed, ripples splash automaton"},
                              {"source", "ripples " + io::version()},
                              {"params", a.params},
                              {"resolution", describe(a, s)},
                              {"seed", std::to_string(a.seed)},
                              {"comment", "lengths in grain diameters d, time in d/phi0"}};
    io::write_spacetime(a.out + "/spacetime.nc", r.spacetime);
    std::ostringstream csv;
    csv << io::Header("splash spectrum")
               .add("units", "wavelength in d; power |Z^_n|^2 in d^2 (mean over the late quarter)")
               .add("params", a.params)
               .add("seed", std::to_string(a.seed))
               .render()
        << "wavelength,power\n";
    for (std::size_t n = 0; n < r.power.size(); ++n)
        csv << io::format_number(r.wavelength[n]) << ',' << io::format_number(r.power[n]) << '\n';
    io::write_atomically(a.out + "/spectrum.csv", csv.str());
    if (a.plot) draw_figure("spacetime", {a.out + "/spacetime.nc", a.out + "/spacetime.png"}, "splash");
}

// --frozen output in --out: the measured flux modulations next to the theory's.
void write_fluxes(const SplashArgs& a, const splash::Settings& s, const splash::FluxModulation& f,
                  const dispersion::Mode& m) {
    std::ostringstream csv;
    csv << io::Header("splash frozen-bed flux modulations")
               .add("units", "F = phi^ / (phi0 k Z^), dimensionless; lambda in d")
               .add("params", a.params)
               .add("lambda", io::format_number(a.lambda))
               .add("resolution", describe(a, s))
               .add("events", io::format_number(static_cast<double>(f.events)))
               .add("seed", std::to_string(a.seed))
               .render()
        << "flux,re,im,err,theory_re,theory_im\n";
    auto row = [&](const char* name, std::complex<double> v, double err, std::complex<double> t) {
        csv << name << ',' << io::format_number(v.real()) << ',' << io::format_number(v.imag()) << ','
            << io::format_number(err) << ',' << io::format_number(t.real()) << ','
            << io::format_number(t.imag()) << '\n';
    };
    row("down", f.flux_down, f.flux_down_err, m.flux_down);
    row("up", f.flux_up, f.flux_up_err, m.flux_up);
    io::write_atomically(a.out + "/fluxes.csv", csv.str());
}

void check(const SplashArgs& a) {
    if (a.out.empty() && !a.summary)
        throw InputError("--out", "nothing would be written: give --out DIR, --summary, or both");
    if (a.lambda < 0 || !std::isfinite(a.lambda))
        throw InputError("--lambda", "--lambda " + io::show_number(a.lambda) +
                                         ": lambda must be a finite wavelength > 0 (d)");
    const int modes = (a.lambda > 0) + a.flat;
    if (modes != 1)
        throw InputError("--lambda",
                         "give exactly one of --lambda L (growth or, with --frozen, fluxes) and --flat");
    if (a.frozen && a.flat) throw InputError("--frozen", "--frozen goes with --lambda, not --flat");
    io::require("--length", a.length, a.length >= 0 && a.length <= 1e12, "> 0 d (0 = the mode's default)");
    io::require("--events", a.events, a.events >= 1000 && a.events <= 1e13, "in [1000, 1e13]");
    if (a.frozen && !(a.lambda >= 4 * a.dx))
        throw InputError("--lambda", "--lambda " + io::show_number(a.lambda) +
                                         ": the mode must span at least 4 lattice cells (--dx " +
                                         io::show_number(a.dx) + ")");
    if (a.threads < 1 || a.threads > 1024) throw InputError("--threads", "--threads must lie in [1, 1024]");
    splash::check_bed_refresh(a.bed_refresh);  // before any member starts
}

splash::Settings settings_of(const SplashArgs& a) {
    splash::Settings s;
    s.resolution.dx = a.dx;
    s.resolution.quantum = a.quantum;
    s.resolution.surface = splash::surface_from_string(a.surface);
    s.resolution.window = a.window;
    s.flight_density = a.flight_density;
    s.repose_slope = a.repose_slope;
    s.bed_refresh = a.bed_refresh;
    s.seed = a.seed;
    return s;
}

// Keys the checkpoint: a resumed run with other settings is refused.
std::string fingerprint_of(const SplashArgs& a) {
    std::ostringstream config;
    config << read_text_file(a.params) << "|laws=" << a.laws << "|lambda=" << a.lambda << "|flat=" << a.flat
           << "|frozen=" << a.frozen << "|slope=" << a.slope << "|duration=" << a.duration
           << "|length=" << a.length << "|dx=" << a.dx << "|q=" << a.quantum << "|surface=" << a.surface
           << "|window=" << a.window << "|density=" << a.flight_density << "|members=" << a.members
           << "|target=" << a.target_error << "|max_members=" << a.max_members
           << "|antithetic=" << a.antithetic << "|snapshots=" << a.snapshots << "|events=" << a.events
           << "|seed=" << a.seed << "|repose=" << a.repose_slope << "|refresh=" << a.bed_refresh;
    return io::fnv1a_hex(config.str());
}

// What every mode of the command needs.
struct Context {
    const SplashArgs& a;
    TransportLaws laws;
    splash::Settings settings;
    std::string checkpoint, fingerprint;
    dispersion::DispersionRelation theory;
};

void run_frozen(Context& c, io::JsonObject& j) {
    const SplashArgs& a = c.a;
    c.settings.length = a.length > 0 ? a.length : 1000;
    const auto f = splash::measure_flux_modulation(c.laws, c.settings, a.lambda, a.slope,
                                                   static_cast<std::uint64_t>(a.events));
    const auto m = c.theory.at_wavelength(a.lambda);
    j.add("lambda", a.lambda)
        .add("flux_down_re", f.flux_down.real())
        .add("flux_down_im", f.flux_down.imag())
        .add("flux_down_err", f.flux_down_err)
        .add("flux_up_re", f.flux_up.real())
        .add("flux_up_im", f.flux_up.imag())
        .add("flux_up_err", f.flux_up_err)
        .add("theory_flux_down_re", m.flux_down.real())
        .add("theory_flux_down_im", m.flux_down.imag())
        .add("theory_flux_up_re", m.flux_up.real())
        .add("theory_flux_up_im", m.flux_up.imag())
        .add("events", static_cast<long long>(f.events));
    if (!a.out.empty()) write_fluxes(a, c.settings, f, m);
}

void write_growth(const SplashArgs& a, const splash::Settings& s, const splash::GrowthResult& r) {
    io::Header h("splash growth");
    h.add("units", "sigma in phi0/d; c in phi0; time in d/phi0; lengths in d")
        .add("params", a.params)
        .add("lambda", io::format_number(a.lambda))
        .add("resolution", describe(a, s))
        .add("slope", io::format_number(a.slope))
        .add("duration", io::format_number(r.duration))
        .add("seed", std::to_string(a.seed));
    std::ostringstream csv;
    csv << h.render() << "member,sigma,c,final_slope,events\n";
    for (std::size_t i = 0; i < r.members.size(); ++i)
        csv << i << ',' << io::format_number(r.members[i].sigma) << ',' << io::format_number(r.members[i].c)
            << ',' << io::format_number(r.members[i].final_slope) << ',' << r.members[i].events << '\n';
    io::write_atomically(a.out + "/growth.csv", csv.str());
}

void run_growth(const Context& c, io::JsonObject& j) {
    const SplashArgs& a = c.a;
    splash::GrowthOptions o;
    o.lambda = a.lambda;
    o.members = a.members;
    o.target_error = a.target_error;
    o.max_members = a.max_members;
    o.slope = a.slope;
    o.antithetic = a.antithetic;
    o.duration = a.duration;
    if (a.length > 0) o.min_length = a.length;
    o.settings = c.settings;
    o.threads = a.threads;
    o.checkpoint = c.checkpoint;
    o.fingerprint = c.fingerprint;
    o.force = a.force;
    o.progress = true;
    const splash::GrowthResult r = splash::measure_growth(c.laws, o);
    const auto m = c.theory.at_wavelength(a.lambda);
    j.add("lambda", a.lambda)
        .add("sigma", r.sigma)
        .add("sigma_err", r.sigma_err)
        .add("c", r.c)
        .add("c_err", r.c_err)
        .add("sigma_theory", m.sigma)
        .add("c_theory", m.c)
        .add("members", static_cast<long long>(r.members.size()))
        .add("sigma_err_target", r.target)
        .add("target_reached", r.target_reached)
        .add("antithetic", a.antithetic)
        .add("length", r.length)
        .add("duration", r.duration)
        .add("amplitude", r.amplitude)
        .add("slope", a.slope)
        .add("events", static_cast<long long>(r.events));
    if (!a.out.empty()) write_growth(a, c.settings, r);
}

void run_flat(Context& c, io::JsonObject& j) {
    const SplashArgs& a = c.a;
    const auto sum = dispersion::summarize(c.theory);
    c.settings.length = a.length > 0 ? a.length : 4096;
    splash::EmergenceOptions o;
    o.settings = c.settings;
    o.duration = a.duration;
    o.snapshots = a.snapshots;
    o.checkpoint = c.checkpoint;
    o.fingerprint = c.fingerprint;
    o.force = a.force;
    o.progress = true;
    o.stop_after = a.stop_after;
    splash::EmergenceResult r = splash::run_emergence(c.laws, o);
    if (!a.out.empty()) write_emergence(a, c.settings, r);
    j.add("lambda_emergent", r.lambda_emergent)
        .add("c_emergent", r.c_emergent)
        .add("lambda_max_theory", sum.lambda_max)
        .add("c_at_lambda_max_theory", sum.c_at_lambda_max)
        .add("length", c.settings.length)
        .add("duration", r.duration)
        .add("events", static_cast<long long>(r.events));
    if (!a.out.empty()) j.add("netcdf", a.out + "/spacetime.nc");
}

void run(const SplashArgs& a) {
    check(a);
    const io::Params params = io::load_params(a.params);
    const TransportLaws laws = params.laws(io::laws_form_from_string(a.laws));
    io::OutputLock lock;
    if (!a.out.empty()) lock = io::prepare_output_directory(a.out);
    const std::string checkpoint =
        !a.checkpoint.empty() ? a.checkpoint : (a.out.empty() ? "" : a.out + "/splash.checkpoint");
    Context c{a, laws, settings_of(a), checkpoint, fingerprint_of(a), splash::matching_theory(laws)};
    io::JsonObject j;
    j.add("params", a.params).add("seed", static_cast<long long>(a.seed)).add("version", io::version());
    if (a.frozen)
        run_frozen(c, j);
    else if (a.lambda > 0)
        run_growth(c, j);
    else
        run_flat(c, j);
    if (a.summary) std::cout << j.str() << "\n";
}

// The ensemble and the mode: members, rounds, the initial slope, the run's duration and domain.
void add_growth_options(CLI::App* c, SplashArgs& a) {
    c->add_option("--members", a.members, "ensemble members per round for --lambda (each a +-A pair)")
        ->capture_default_str();
    c->add_option(
         "--target-error", a.target_error,
         "add rounds of --members until sigma_err <= this fraction of the analytic sigma_max (0 = one round)")
        ->capture_default_str();
    c->add_option("--max-members", a.max_members, "cap on members for --target-error")->capture_default_str();
    c->add_option("--slope", a.slope, "initial slope k A of the mode")->capture_default_str();
    c->add_flag("!--no-antithetic", a.antithetic,
                "with --lambda: one run per member instead of a pair from +-A cos(kx) on one random stream");
    c->add_option("--duration", a.duration,
                  "run time (d/phi0); 0: 1/sigma_max (--lambda) or 5/sigma_max (--flat)")
        ->capture_default_str();
    c->add_option(
         "--length", a.length,
         "domain length (d); 0: >= 1000 d of whole wavelengths (--lambda), 4096 (--flat), 1000 (--frozen)")
        ->capture_default_str();
}

// The lattice and the rules of the bed: spacing, grain quantum, surface for dl, regulation.
void add_lattice_options(CLI::App* c, SplashArgs& a) {
    c->add_option("--dx", a.dx, "lattice spacing (d)")->capture_default_str();
    c->add_option("--quantum", a.quantum, "bed-height change per grain (d)")->capture_default_str();
    c->add_option("--surface", a.surface, "surface used for dl: linear, cell or smoothed")
        ->capture_default_str();
    c->add_option("--window", a.window, "cells averaged by --surface smoothed")->capture_default_str();
    c->add_option("--flight-density", a.flight_density, "grains in flight per d of bed (regulation target)")
        ->capture_default_str();
    c->add_option("--repose-slope", a.repose_slope,
                  "angle-of-repose relaxation: largest slope between neighbouring cells (0 = off)")
        ->capture_default_str();
    c->add_option("--bed-refresh", a.bed_refresh,
                  "events between refreshes of the bed seen by landings, 1..64 (1 = strictly sequential)")
        ->capture_default_str();
}

// Seeds, threads, outputs, checkpoints.
void add_run_options(CLI::App* c, SplashArgs& a) {
    c->add_option("--stop-after", a.stop_after, "testing: checkpoint and exit as if killed after N snapshots")
        ->group("");
    c->add_option("--snapshots", a.snapshots, "snapshots of Z for --flat")->capture_default_str();
    c->add_option("--events", a.events, "impacts for --frozen")->capture_default_str();
    add_seed_option(c, a.seed, "random seed; same seed, same result, whatever --threads");
    c->add_option("--threads", a.threads, "threads for ensemble members")->capture_default_str();
    c->add_option("--out", a.out,
                  "output directory: growth.csv (--lambda), fluxes.csv (--frozen), spacetime.nc, "
                  "spectrum.csv, spacetime.png (--flat); optional with --summary");
    c->add_flag("--force", a.force, "discard a checkpoint left by another command (otherwise refused)");
    c->add_option("--checkpoint", a.checkpoint, "checkpoint file (default DIR/splash.checkpoint with --out)");
    c->add_flag("!--no-plot", a.plot, "skip the PNG");
    c->add_flag("--summary", a.summary,
                "JSON on stdout: --lambda: sigma, sigma_err, c, c_err (+ theory); --flat: lambda_emergent, "
                "c_emergent");
}

}  // namespace

void add_splash_command(CLI::App& app) {
    auto args = std::make_shared<SplashArgs>();
    CLI::App* c = app.add_subcommand("splash",
                                     "Kinetic splash automaton (reduced Monte Carlo surface model). --lambda "
                                     "L: growth rate sigma (phi0/d) and speed c "
                                     "(phi0) of one mode from an ensemble; --flat: ripples emerging from a "
                                     "flat bed (NetCDF Z(x,t), PNG, spectrum); "
                                     "--frozen --lambda L: flux modulations F_down, F_up of a frozen "
                                     "sinusoidal bed. Time in d/phi0, lengths in d.");
    c->add_option("--params", args->params, "params TOML file")->required()->check(CLI::ExistingFile);
    c->add_option("--laws", args->laws, "power-law or table")->capture_default_str();
    c->add_option("--lambda", args->lambda, "wavelength of the mode to grow (d)");
    c->add_flag("--flat", args->flat, "start from a flat bed and let ripples emerge");
    c->add_flag("--frozen", args->frozen, "with --lambda: measure F_down, F_up on a frozen bed");
    add_growth_options(c, *args);
    add_lattice_options(c, *args);
    add_run_options(c, *args);
    c->callback([args] { run(*args); });
}

}  // namespace ripples::cli
