#include "ripples/dem/run.hpp"

#include "ripples/io/journal.hpp"
#include "ripples/io/output.hpp"

#include "ripples/calibrate/events.hpp"
#include "ripples/error.hpp"
#include "ripples/io/binary.hpp"
#include "ripples/io/netcdf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace ripples::dem {
namespace {

std::string describe(const RunOptions& o) {
    const SimulationConfig& c = o.config;
    std::ostringstream s;
    s.precision(17);
    s << "rho " << c.conditions.density_ratio << " Ga " << c.conditions.galileo << " Theta " << c.conditions.shields << " L "
      << c.bed.length << " depth " << c.bed.depth << " poly " << c.bed.polydispersity << " lambda " << c.bed.wavelength << " A "
      << c.bed.amplitude << " seed " << c.bed.seed << " k " << c.stiffness() << " e " << c.contact.restitution << " mu "
      << c.contact.friction << " dt " << c.step_length() << " sleep " << c.sleep.enabled << " " << c.sleep.sleep_speed << " "
      << c.sleep.sleep_time << " " << c.sleep.wake_speed << " " << c.sleep.wake_force << " " << c.sleep.wake_drag << " " << c.sleep.wake_depth << " wind "
       << c.wind << " " << c.wind_height << " " << c.wind_start << " " << c.wind_dz << " " << c.wind_interval << " surface " << c.surface_bin << " "
      << c.surface_interval << " h " << c.crossing_height << " launch " << c.launch_spacing << " T " << o.time << " settle "
      << o.settle_time << " avg " << o.average_after << " snap " << o.snapshot_interval;
    for (double p : c.stress_planes) s << " plane " << p;
    if (c.sleep.sleep_depth > 0) s << " sleep-depth " << c.sleep.sleep_depth;  // appended: older runs keep their fingerprint
    if (c.bed.geometry != Geometry::plane) s << " geometry " << to_string(c.bed.geometry);
    if (c.wind_closure.form != MixingLength::local)
        s << " mixing " << to_string(c.wind_closure.form) << " " << c.wind_closure.van_driest_constant << " " << c.wind_closure.origin_depth;
    return s.str();
}

std::string fingerprint(const std::string& text) { return io::fnv1a_hex(text); }  // stable across platforms

// Driver state beyond the simulation's own: what the outputs accumulate.
struct Record {
    bool settled = false;
    std::vector<calibrate::Crossing> events;
    std::vector<double> snapshot_t;
    std::vector<float> snapshot_z;
    double samples = 0, in_flight = 0, flux = 0, awake_sum = 0, steps_counted = 0, loop_seconds = 0;
    double surface_sum = 0;  // mean surface height, summed over the samples
    std::vector<double> u, tau, phi, plane_start, contact_start;  // *_start: plane momenta when averaging began
    std::vector<double> weight_above;  // per stress plane: summed over samples, the buoyant weight of the grains above it
    double average_start = -1;
};

template <class IO, class R> void record_fields(IO& io, R& r) {
    io.scalar(r.settled);
    io.array(r.events);
    io.array(r.snapshot_t);
    io.array(r.snapshot_z);
    io.scalar(r.samples); io.scalar(r.in_flight); io.scalar(r.flux); io.scalar(r.awake_sum);
    io.scalar(r.steps_counted); io.scalar(r.loop_seconds); io.scalar(r.average_start);
    io.array(r.u); io.array(r.tau); io.array(r.phi); io.array(r.plane_start); io.array(r.contact_start);
    io.array(r.weight_above);
    io.scalar(r.surface_sum);
}

void save_checkpoint(const std::string& path, const std::string& print, const Record& r, const Simulation& sim) {
    io::BinaryWriter w;
    record_fields(w, r);
    w.array(sim.save());
    io::write_checkpoint(path, "RIPPLES-DEM5", print, w.bytes());
}

// The tag names the layout (2: with the contact stress, 3: with the weight above the planes, 5: with the slab's cross-wind state); a
// file of another layout or command is refused unless --force.
bool load_checkpoint(const std::string& path, const std::string& print, Record& r, Simulation& sim, bool force) {
    const auto payload = io::read_checkpoint(path, "RIPPLES-DEM5", print, force);
    if (!payload) return false;
    io::BinaryReader in(*payload, path);
    record_fields(in, r);
    std::vector<char> state;
    in.array(state);
    sim.restore(state);
    return true;
}

io::Header make_header(const RunOptions& o, const Simulation& sim, const std::string& what) {
    const SimulationConfig& c = o.config;
    io::Header h("dem");
    h.add("content", what)
        .add("units", "lengths in d (mean grain diameter), time in sqrt(d/g), velocities in sqrt(g d), mass in rho_p d^3, stress in rho_p g d")
        .add("params", o.params_source)
        .add("conditions", "rho_p/rho_f = " + io::format_number(c.conditions.density_ratio) + ", Ga = " + io::format_number(c.conditions.galileo) +
                               ", Theta = " + io::format_number(c.conditions.shields))
        .add("bed", std::string(c.bed.geometry == Geometry::slab ? "slab (periodic in y over 1 d)" : "plane (x-z)") + ", L = " + io::format_number(c.bed.length) + " d, depth " + io::format_number(c.bed.depth) + " d, diameters uniform in [" +
                        io::format_number(1 - c.bed.polydispersity) + ", " + io::format_number(1 + c.bed.polydispersity) + "] d" +
                        (c.bed.wavelength > 0 ? ", sinusoid lambda = " + io::format_number(c.bed.wavelength) + " d, A = " + io::format_number(c.bed.amplitude) + " d" : ""))
        .add("contacts", "k_n = " + io::format_number(sim.config().stiffness()) + " rho_p d^2 g, e_n = " + io::format_number(c.contact.restitution) +
                             ", mu_c = " + io::format_number(c.contact.friction) + ", dt = " + io::format_number(sim.dt()))
        .add("wind", "column " + io::format_number(sim.wind().height()) + " d in cells of " + io::format_number(sim.wind().dz()) +
                         " d, mixing length " + to_string(c.wind_closure.form))
        .add("seed", std::to_string(c.bed.seed))
        .add("command", o.command);
    return h;
}

}  // namespace

void RunOptions::validate() const {
    config.validate();
    if (!(time > 0 && time <= 1e7)) io::reject("time", time, "in (0, 1e7] sqrt(d/g)");
    if (!(settle_time >= 0 && settle_time <= 1e4)) io::reject("settle-time", settle_time, "in [0, 1e4] sqrt(d/g)");
    if (!(average_after < time)) io::reject("average-after", average_after, "< --time (negative: time / 2)");
    if (!(snapshot_interval > 0)) io::reject("snapshot-interval", snapshot_interval, "> 0 sqrt(d/g)");
    if (!(checkpoint_seconds > 0)) io::reject("checkpoint-interval", checkpoint_seconds, "> 0 s");
    if (out.empty()) throw InputError("out", "--out DIR is required");
    if (!(time >= 100 * config.step_length()))
        io::reject("time", time, ("at least 100 time steps (" + io::show_number(100 * config.step_length()) + " sqrt(d/g))").c_str());
    const double steps = (settle_time + time) / config.step_length();
    if (!(steps <= 1e12))
        throw InputError("dt", "--time " + io::show_number(time) + " at dt = " + io::show_number(config.step_length()) +
                                   " sqrt(d/g) is " + io::show_number(steps) + " steps: at most 1e12 (raise dt or the stiffness, or shorten --time)");
    // About 2 KiB per grain (state, Verlet lists, per-block layout), 1.15 grains per d^2 of bed.
    const double grains = 1.15 * config.bed.length * (config.bed.depth + 2.0);
    io::require_memory("length", 2048.0 * grains, "a bed of " + io::show_number(config.bed.length) + " d x " +
                                                       io::show_number(config.bed.depth) + " d (" + io::show_number(std::round(grains)) + " grains)");
}

RunSummary run_dem(const RunOptions& o) {
    o.validate();
    const io::OutputLock lock = io::prepare_output_directory(o.out);
    const std::string print = fingerprint(describe(o));
    const std::string checkpoint = o.out + "/checkpoint.bin";
    Simulation sim(o.config);
    Record rec;
    RunSummary summary;
    summary.resumed = load_checkpoint(checkpoint, print, rec, sim, o.force);
    if (summary.resumed && o.progress) std::fprintf(stderr, "dem: resumed at t = %.2f sqrt(d/g)\n", sim.time());
    if (!rec.settled) {
        sim.set_wind(false);
        // Settle until at most 1 % of the grains are awake (or settle_time has passed).
        const auto settle_steps = static_cast<std::uint64_t>(std::ceil(o.settle_time / sim.dt()));
        const auto chunk = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.5 / sim.dt()));
        if (o.progress) std::fprintf(stderr, "dem: %zu grains settling (at most %.1f sqrt(d/g))\n", sim.grains().size(), o.settle_time);
        // Checkpointed like the transport (wall clock, and --stop-after for tests); the settling steps
        // are the simulation's first, so a resumed run continues from sim.steps().
        auto last = std::chrono::steady_clock::now();
        const std::uint64_t resumed_at = sim.steps();
        for (std::uint64_t done = sim.steps(); done < settle_steps;) {
            const std::uint64_t n = std::min(chunk, settle_steps - done);
            sim.run(n);
            done += n;
            if (o.config.sleep.enabled && static_cast<double>(sim.awake()) <= 0.01 * static_cast<double>(sim.grains().size())) break;
            if (std::chrono::steady_clock::now() - last > std::chrono::duration<double>(o.checkpoint_seconds)) {
                save_checkpoint(checkpoint, print, rec, sim);
                last = std::chrono::steady_clock::now();
            }
            if (o.stop_after_steps && done - resumed_at >= o.stop_after_steps) {
                save_checkpoint(checkpoint, print, rec, sim);
                std::_Exit(3);
            }
        }
        if (o.progress) std::fprintf(stderr, "dem: settled at t = %.2f sqrt(d/g), %zu grains awake\n", sim.time(), sim.awake());
        sim.crossings().clear();
        sim.set_wind(o.config.wind);
        sim.begin_transport();
        rec.settled = true;
        rec.plane_start.assign(o.config.stress_planes.size(), 0.0);
        rec.contact_start.assign(o.config.stress_planes.size(), 0.0);
        rec.weight_above.assign(o.config.stress_planes.size(), 0.0);
        save_checkpoint(checkpoint, print, rec, sim);  // the end of a phase
    }
    const double dt = sim.dt(), L = o.config.bed.length;
    const auto total = static_cast<std::uint64_t>(std::ceil(o.time / dt));
    const auto snapshot_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(o.snapshot_interval / dt)));
    const auto sample_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(o.config.surface_interval / dt)));
    const double average_after = o.average_after < 0 ? 0.5 * o.time : o.average_after;
    const auto average_step = static_cast<std::uint64_t>(std::llround(average_after / dt));
    using clock = std::chrono::steady_clock;
    auto last_checkpoint = clock::now(), last_report = clock::now();
    const auto started = clock::now();
    const std::uint64_t first = sim.steps();
    std::uint64_t done_here = 0;
    while (sim.steps() < total) {
        const auto t0 = clock::now();
        const std::uint64_t chunk = std::min({sample_every - sim.steps() % sample_every, snapshot_every - sim.steps() % snapshot_every,
                                              total - sim.steps()});
        for (std::uint64_t s = 0; s < chunk; ++s) {
            sim.step();
            rec.awake_sum += static_cast<double>(sim.awake());
        }
        rec.steps_counted += static_cast<double>(chunk);
        rec.loop_seconds += std::chrono::duration<double>(clock::now() - t0).count();
        rec.events.insert(rec.events.end(), sim.crossings().begin(), sim.crossings().end());
        sim.crossings().clear();
        const std::uint64_t step = sim.steps();
        if (step % snapshot_every == 0) {
            rec.snapshot_t.push_back(sim.time());
            for (double z : sim.surface().heights()) rec.snapshot_z.push_back(static_cast<float>(z));
        }
        if (step >= average_step && step % sample_every == 0) {
            if (rec.average_start < 0) {
                rec.average_start = sim.time();
                rec.plane_start = sim.plane_momentum();
                rec.contact_start = sim.plane_contact_momentum();
            }
            const Grains& g = sim.grains();
            // The transport load above each stress plane, next to tau_grains there: their ratio is the
            // granular friction coefficient mu_b of M g~ = (tau - tau_t) / mu_b (Pahtz & Duran 2018).
            const std::size_t planes = o.config.stress_planes.size();
            double plane_z[kMaxStressPlanes], load[kMaxStressPlanes] = {};
            for (std::size_t p = 0; p < planes; ++p) plane_z[p] = sim.surface().mean() + o.config.stress_planes[p];
            double flying = 0, flux = 0;
            for (std::size_t i = 0; i < g.size(); ++i) {
                for (std::size_t p = 0; p < planes && g.z[i] > plane_z[p]; ++p) load[p] += g.mass[i];
                if (g.motion[i] != Motion::awake) continue;
                flux += g.mass[i] * g.vx[i];
                if (g.z[i] > sim.surface().at(g.x[i]) + o.config.crossing_height) flying += 1;
            }
            rec.in_flight += flying;
            rec.flux += flux / L;
            const double buoyant = 1.0 - 1.0 / o.config.conditions.density_ratio;
            for (std::size_t p = 0; p < planes; ++p) rec.weight_above[p] += buoyant * load[p] / L;
            const std::vector<double>& u = sim.wind().velocity();
            const std::vector<double> tau = sim.wind().fluid_stress(sim.surface().mean());
            const std::vector<double>& phi = sim.phi();
            if (rec.u.empty()) {
                rec.u.assign(u.size(), 0.0);
                rec.tau.assign(tau.size(), 0.0);
                rec.phi.assign(phi.size(), 0.0);
            }
            for (std::size_t k = 0; k < u.size(); ++k) rec.u[k] += u[k];
            for (std::size_t k = 0; k < tau.size(); ++k) rec.tau[k] += tau[k];
            for (std::size_t k = 0; k < phi.size(); ++k) rec.phi[k] += phi[k];
            rec.surface_sum += sim.surface().mean();
            rec.samples += 1;
        }
        ++done_here;
        const auto now = clock::now();
        if (o.progress && (now - last_report > std::chrono::seconds(2) || step == total)) {
            last_report = now;
            const double elapsed = std::chrono::duration<double>(now - started).count();
            const double rate = static_cast<double>(step - first) / std::max(elapsed, 1e-9);
            std::fprintf(stderr, "dem: t = %.1f / %.1f sqrt(d/g) (%.1f%%), %zu awake, %zu crossings, %.0f steps/s, ETA %.0f s\n", sim.time(),
                         o.time, 100.0 * step / total, sim.awake(), rec.events.size(), rate,
                         static_cast<double>(total - step) / std::max(rate, 1e-9));
        }
        if (now - last_checkpoint > std::chrono::duration<double>(o.checkpoint_seconds)) {
            save_checkpoint(checkpoint, print, rec, sim);
            last_checkpoint = now;
        }
        if (o.stop_after_steps && step - first >= o.stop_after_steps) {  // testing: as if killed right after a checkpoint
            save_checkpoint(checkpoint, print, rec, sim);
            std::_Exit(3);
        }
    }
    save_checkpoint(checkpoint, print, rec, sim);
    summary.finished = true;

    const Grains& g = sim.grains();
    summary.grains = g.size();
    summary.steps = sim.steps();
    summary.time = sim.time();
    summary.dt = dt;
    summary.stiffness = sim.config().stiffness();
    summary.loop_seconds = rec.loop_seconds;
    summary.mean_awake = rec.awake_sum / std::max(1.0, rec.steps_counted);
    summary.particle_steps_per_second = static_cast<double>(g.size()) * rec.steps_counted / std::max(rec.loop_seconds, 1e-12);
    summary.awake_particle_steps_per_second = rec.awake_sum / std::max(rec.loop_seconds, 1e-12);
    summary.max_overlap = sim.max_overlap();
    summary.packing = sim.packing();
    const double samples = std::max(1.0, rec.samples);
    summary.moving_grains_per_area = rec.in_flight / samples / L;
    summary.mass_flux = rec.flux / samples;
    summary.mean_surface = rec.surface_sum / samples;
    for (const auto& e : rec.events) (e.direction > 0 ? summary.lift_offs : summary.impacts) += 1;
    const MomentumBudget& b = sim.budget();
    summary.momentum_imbalance = b.top > 0 ? std::abs(sim.momentum_imbalance()) / b.top : 0.0;

    // Outputs: written into a staging folder, then moved into --out together, so that the folder
    // never holds files of two runs (a kill between the moves is mended by rerunning: the
    // checkpoint is complete and the outputs are written again).
    const std::string stage = o.out + "/.staging";
    std::filesystem::create_directories(stage);
    const double rho_us2 = o.config.conditions.top_stress();
    const WindColumn& wind = sim.wind();
    {
        calibrate::EventLog log;
        log.length = L;
        log.crossings = rec.events;
        calibrate::write_event_log(stage + "/events.csv", log,
                                   make_header(o, sim, "crossings of the plane " + io::format_number(o.config.crossing_height) +
                                                           " d above the surface coarse-grained over " + io::format_number(o.config.surface_bin) + " d").render());
    }
    {
        io::SpaceTime st;
        st.time_long_name = "time in units of sqrt(d/g) (DEM time)";
        const std::size_t nb = sim.surface().heights().size();
        for (std::size_t b2 = 0; b2 < nb; ++b2) st.x.push_back((static_cast<double>(b2) + 0.5) * sim.surface().bin());
        st.t = rec.snapshot_t;
        st.z = rec.snapshot_z;
        for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
                 {"title", "ripples dem: coarse-grained bed surface Z(x, t)"}, {"source", "ripples " + io::version() + " dem"},
                 {"units_note", "x and z in d, t in sqrt(d/g)"}, {"seed", std::to_string(o.config.bed.seed)}, {"command", o.command},
                 {"params", o.params_source}})
            st.attributes[k] = v;
        if (!st.t.empty()) io::write_spacetime(stage + "/surface.nc", st);
    }
    std::ostringstream wcsv, scsv;
    io::Header wh = make_header(o, sim, "time-averaged wind over " + io::format_number(rec.samples) + " samples from t = " + io::format_number(rec.average_start));
    wh.add("mean surface", io::format_number(rec.surface_sum / samples) + " d (coarse-grained bed surface, averaged like the wind)");
    wh.add("columns", "z (d, cell centre; tau at the cell's lower face), u (sqrt(g d)), tau_fluid (rho_p g d), phi (grain volume fraction)");
    wcsv << wh.render() << "z,u,tau_fluid,phi\n";
    for (std::size_t k = 0; k < rec.u.size(); ++k)
        wcsv << io::format_number((k + 0.5) * wind.dz()) << ',' << io::format_number(rec.u[k] / samples) << ','
             << io::format_number(rec.tau[k] / samples) << ',' << io::format_number(rec.phi[k] / samples) << '\n';
    io::write_atomically(stage + "/wind.csv", wcsv.str());
    io::Header sh = make_header(o, sim, "stress balance over the averaging window");
    sh.add("columns", "height above the mean surface (d), tau_fluid, tau_grains (x-momentum carried down per area and time: m vx of grains crossing, "
                      "down minus up, plus x-forces of contacts straddling the plane), tau_contact (that contact part), "
                      "(tau_fluid + tau_grains) / (rho_f u*^2), weight_above (buoyant weight of the grains whose centres are above the plane, "
                      "per area: the transport load M g~), friction (tau_grains / weight_above: the granular friction coefficient mu_b; nan if no grain is above)");
    scsv << sh.render() << "height,tau_fluid,tau_grains,tau_contact,sum_over_top,weight_above,friction\n";
    const double window = sim.time() - rec.average_start;
    const std::vector<double> carried = sim.plane_momentum(), by_contacts = sim.plane_contact_momentum();
    for (std::size_t p = 0; p < o.config.stress_planes.size() && rec.samples > 0 && window > 0; ++p) {
        const double zp = sim.surface().mean() + o.config.stress_planes[p];
        const auto face = std::min(rec.tau.size() - 1, static_cast<std::size_t>(std::llround(zp / wind.dz())));
        const double tf = rec.tau[face] / samples;
        const double tg = (carried[p] - rec.plane_start[p]) / (L * window);
        const double tc = (by_contacts[p] - rec.contact_start[p]) / (L * window);
        const double ratio = (tf + tg) / rho_us2;
        // Every plane counts: with the contacts' part in tau_grains the balance holds down to 1 d
        // above the surface (validation/dem_stress; the kinetic part alone fell ~40 % short there).
        summary.stress_balance_max_deviation = std::max(summary.stress_balance_max_deviation, std::abs(ratio - 1.0));
        const double weight = rec.weight_above[p] / samples;
        scsv << io::format_number(o.config.stress_planes[p]) << ',' << io::format_number(tf) << ',' << io::format_number(tg) << ','
             << io::format_number(tc) << ',' << io::format_number(ratio) << ',' << io::format_number(weight) << ','
             << (weight > 0 ? io::format_number(tg / weight) : std::string("nan")) << '\n';
    }
    io::write_atomically(stage + "/stress.csv", scsv.str());
    io::write_atomically(stage + "/summary.json", summary.json(o).str() + "\n");
    for (const auto& entry : std::filesystem::directory_iterator(stage))
        std::filesystem::rename(entry.path(), o.out + "/" + entry.path().filename().string());
    std::filesystem::remove(stage);
    return summary;
}

io::JsonObject RunSummary::json(const RunOptions& o) const {
    io::JsonObject j;
    j.add("grains", static_cast<long long>(grains))
        .add("steps", static_cast<long long>(steps))
        .add("time", time)
        .add("dt", dt)
        .add("stiffness", stiffness)
        .add("particle_steps_per_second", particle_steps_per_second)
        .add("awake_particle_steps_per_second", awake_particle_steps_per_second)
        .add("loop_seconds", loop_seconds)
        .add("mean_awake", mean_awake)
        .add("max_overlap", max_overlap)
        .add("packing", packing)
        .add("moving_grains_per_area", moving_grains_per_area)
        .add("mass_flux", mass_flux)
        .add("mean_surface", mean_surface)
        .add("impacts", impacts)
        .add("lift_offs", lift_offs)
        .add("stress_balance_max_deviation", stress_balance_max_deviation)
        .add("momentum_imbalance", momentum_imbalance)
        .add("resumed", resumed)
        .add("finished", finished)
        .add("shields", o.config.conditions.shields)
        .add("geometry", to_string(o.config.bed.geometry))
        .add("out", o.out);
    return j;
}

}  // namespace ripples::dem
