// ripples sweep: maps of the fastest-growing wavelength and its speed over params keys.
#include "cli_util.hpp"
#include "commands.hpp"

#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/dispersion/summary.hpp"
#include "ripples/error.hpp"
#include "ripples/io/journal.hpp"
#include "ripples/io/output.hpp"
#include "ripples/io/params.hpp"
#include "ripples/sweep/critical_hop.hpp"
#include "ripples/sweep/engines.hpp"
#include "ripples/sweep/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

namespace ripples::cli {
namespace {

struct SweepArgs {
    std::string params, engine = "analytic", out, laws = "power-law", lag = "first-order", model = "full";
    std::vector<std::string> vary;
    bool summary = false, plot = true, force = false;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    double lambda_min = 2, lambda_max = 1e5, quantum = splash::Resolution{}.quantum;
    int members = 8;
    std::uint64_t seed = 1;
    std::size_t stop_after = 0;
};

}  // namespace

Distribution& distribution() {
    static Distribution d;
    return d;
}

namespace {

sweep::EngineSpec engine_for(const SweepArgs& a) {
    if (a.engine != "analytic" && a.engine != "splash")
        throw InputError("--engine", "--engine " + a.engine + ": allowed are analytic, splash");
    dispersion::Options opt;
    opt.lag = dispersion::lag_model_from_string(a.lag);
    opt.model = dispersion::model_from_string(a.model);
    const io::LawsForm form = io::laws_form_from_string(a.laws);
    dispersion::SearchRange range;
    range.lambda_min = a.lambda_min;
    range.lambda_max = a.lambda_max;
    if (!(range.lambda_min > 0) || !(range.lambda_max > range.lambda_min) || !(range.lambda_max <= 1e8))
        throw InputError("--lambda-min", "--lambda-min " + io::show_number(a.lambda_min) + ", --lambda-max " +
                                             io::show_number(a.lambda_max) +
                                             ": need 0 < min < max <= 1e8 (in d)");
    sweep::SplashSweep sp;
    sp.members = a.members;
    sp.settings.resolution.quantum = a.quantum;
    sp.settings.seed = a.seed;
    if (a.members < 2) throw InputError("--members", "--members must be >= 2");
    return a.engine == "analytic" ? sweep::analytic_engine(form, opt, range) : sweep::splash_engine(form, sp);
}

// The checkpoint is keyed by everything that changes a row: a resumed sweep with other settings is refused.
sweep::RunOptions run_options(const SweepArgs& a, const Distribution& dist) {
    std::ostringstream config;
    config << read_text_file(a.params) << "|engine=" << a.engine << "|members=" << a.members
           << "|q=" << a.quantum << "|seed=" << a.seed << "|laws=" << a.laws << "|lag=" << a.lag
           << "|model=" << a.model << "|range=" << a.lambda_min << ":" << a.lambda_max;
    for (const auto& v : a.vary) config << "|vary=" << v;
    sweep::RunOptions ro;
    ro.threads = a.threads;
    ro.rank = dist.rank;
    ro.ranks = dist.size;
    ro.checkpoint =
        a.out + "/sweep.checkpoint" + (dist.size > 1 ? ".rank" + std::to_string(dist.rank) : std::string());
    ro.fingerprint = io::fnv1a_hex(config.str());
    ro.stop_after = a.stop_after;
    ro.force = a.force;
    ro.progress = dist.rank == 0;
    return ro;
}

void write_csv(const SweepArgs& a, const std::vector<sweep::Axis>& axes, const sweep::EngineSpec& engine,
               const sweep::Rows& rows, const std::string& fingerprint) {
    std::string axes_text, columns;
    for (const auto& ax : axes) {
        if (!axes_text.empty()) axes_text += "; ";
        axes_text += ax.key + " from " + sweep::csv_number(ax.start) + " to " + sweep::csv_number(ax.stop) +
                     (ax.log ? " (log, " : " (lin, ") + std::to_string(ax.count) + " points)";
        columns += ax.key + ",";
    }
    for (std::size_t j = 0; j < engine.columns.size(); ++j) columns += (j ? "," : "") + engine.columns[j];
    io::Header h("sweep");
    h.add("units",
          "lengths (mean_hop, lambda_max, lambda_marginal, eps_theta) in d; sigma_max in phi0/d; "
          "c_at_lambda_max in phi0")
        .add("params", a.params)
        .add("axes", axes_text)
        .add("engine", a.engine + " (laws " + a.laws + ", lag " + a.lag + ", model " + a.model + ")")
        .add("search", "lambda in [" + sweep::csv_number(a.lambda_min) + ", " +
                           sweep::csv_number(a.lambda_max) + "] d; nan = no interior maximum")
        .add("seed", a.engine == "splash"
                         ? std::to_string(a.seed) + " (splash: " + std::to_string(a.members) +
                               " members per wavelength, quantum " + io::format_number(a.quantum) + ")"
                         : std::string("none (deterministic)"))
        .add("fingerprint", fingerprint);
    std::string csv = h.render() + columns + "\n";
    for (const auto& r : rows.text) csv += r + "\n";
    io::write_atomically(a.out + "/sweep.csv", csv);
}

std::optional<io::JsonObject> fit_json(const std::optional<sweep::PowerLawFit>& f) {
    if (!f) return std::nullopt;
    io::JsonObject o;
    o.add("amplitude", f->amplitude)
        .add("mean_hop_critical", f->mean_hop_critical)
        .add("exponent", f->exponent)
        .add("rms", f->rms);
    return o;
}

// Along one axis that moves <l>: where c(lambda_max) changes sign (columns 1 and 4 of every engine's rows).
std::optional<io::JsonObject> critical_hop(const sweep::Rows& rows) {
    std::vector<double> hop, speed;
    for (const auto& v : rows.values) {
        hop.push_back(v[1]);
        speed.push_back(v[4]);
    }
    if (!(hop.size() > 1 && std::abs(hop.back() - hop.front()) > 1e-9 * std::abs(hop.front())))
        return std::nullopt;
    const sweep::CriticalHop ch = sweep::find_critical_hop(hop, speed);
    io::JsonObject o;
    o.add("mean_hop_critical", ch.mean_hop_critical)
        .add("fit", fit_json(ch.free_exponent))
        .add("fit_exponent_2_5", fit_json(ch.fixed_exponent));
    return o;
}

void run(const SweepArgs& a) {
    const auto t0 = std::chrono::steady_clock::now();
    const io::Params base = io::load_params(a.params);
    std::vector<sweep::Axis> axes;
    for (const std::string& v : a.vary) {
        axes.push_back(sweep::parse_axis(v));
        base.get_number(axes.back().key);  // unknown key -> InputError
    }
    const sweep::Grid grid(axes);
    // Per point: its row text, the parsed values and the journal line (about 1 KiB in all).
    io::require_memory("--vary", 1024.0 * static_cast<double>(grid.size()),
                       "a sweep of " + std::to_string(grid.size()) + " points");
    const sweep::EngineSpec engine = engine_for(a);
    if (a.threads < 1 || a.threads > 1024)
        throw InputError("--threads", "--threads " + std::to_string(a.threads) + ": need 1..1024");

    const Distribution& dist = distribution();
    // Rank 0 owns the directory (and its lock); the other ranks of the same run write their own
    // checkpoints beside it.
    io::OutputLock lock;
    if (dist.rank == 0)
        lock = io::prepare_output_directory(a.out);
    else
        std::filesystem::create_directories(a.out);
    const sweep::RunOptions ro = run_options(a, dist);
    sweep::Rows rows = sweep::run(grid, base, engine.columns.size(), engine.evaluate, ro);
    if (dist.size > 1) {
        dist.gather(rows.text);
        std::filesystem::remove(ro.checkpoint);
        if (dist.rank != 0) return;
        sweep::parse_values(rows);
    }
    write_csv(a, axes, engine, rows, ro.fingerprint);

    io::JsonObject j;
    j.add("points", static_cast<long long>(grid.size()))
        .add("engine", a.engine)
        .add("csv", a.out + "/sweep.csv");
    if (const auto critical = axes.size() == 1 ? critical_hop(rows) : std::nullopt) {
        io::write_atomically(a.out + "/critical_hop.json", critical->str() + "\n");
        j.merge(*critical);
    }
    j.add("elapsed_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    j.add("threads", static_cast<long long>(a.threads));
    if (a.plot) draw_figure("sweep", {a.out}, "sweep");
    std::filesystem::remove(ro.checkpoint);
    if (a.summary) std::cout << j.str() << "\n";
}

}  // namespace

void add_sweep_command(CLI::App& app) {
    auto args = std::make_shared<SweepArgs>();
    CLI::App* c = app.add_subcommand("sweep",
                                     "Fastest-growing wavelength lambda_max (d), its growth rate (phi0/d) "
                                     "and speed c (phi0), and the marginal "
                                     "wavelength (d), over a grid of params values. Writes DIR/sweep.csv (+ "
                                     "PNG maps); resumes after a kill.");
    c->add_option("--params", args->params, "base params TOML file")->required()->check(CLI::ExistingFile);
    c->add_option("--vary", args->vary,
                  "KEY=START:STOP[:log]:N, any numeric params key (transport.mu, transport.gamma_n, "
                  "planet.shields, ...); "
                  "repeat for a 2-D map")
        ->required();
    c->add_option("--engine", args->engine, "analytic (dispersion relation) or splash (automaton)")
        ->capture_default_str();
    c->add_option("--out", args->out, "output directory (sweep.csv, PNGs, checkpoint)")->required();
    c->add_option("--threads", args->threads, "worker threads; results do not depend on it")
        ->capture_default_str();
    c->add_option("--laws", args->laws, "power-law or table")->capture_default_str();
    c->add_option("--lag", args->lag, "first-order, exponential or fixed")->capture_default_str();
    c->add_option("--model", args->model, "full or salton-repton")->capture_default_str();
    c->add_option("--lambda-min", args->lambda_min, "smallest wavelength searched for lambda_max (d)")
        ->capture_default_str();
    c->add_option("--lambda-max", args->lambda_max, "largest wavelength searched (d)")->capture_default_str();
    c->add_option("--members", args->members, "splash engine: ensemble members per wavelength")
        ->capture_default_str();
    c->add_option("--quantum", args->quantum, "splash engine: grain quantum (d)")->capture_default_str();
    add_seed_option(c, args->seed, "splash engine: random seed");
    c->add_flag("!--no-plot", args->plot, "skip the PNGs");
    c->add_flag("--force", args->force,
                "discard a checkpoint in --out left by another command (otherwise refused)");
    c->add_flag(
        "--summary", args->summary,
        "JSON on stdout: points, and for 1-D sweeps that move <l> mean_hop_critical (d, where c(lambda_max) "
        "changes sign) with fits of c = A[(<l>/<l>_c)^gamma - 1]");
    c->add_option("--stop-after", args->stop_after, "testing: exit as if killed after N new points")
        ->group("");
    c->callback([args] { run(*args); });
}

}  // namespace ripples::cli
