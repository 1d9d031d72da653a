#include "analyzers.hpp"

#include "ripples/calibrate/events.hpp"
#include "ripples/dem/mode_growth.hpp"
#include "ripples/io/netcdf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <sstream>
#include <utility>

namespace ripples::dem::analysis {

io::Header RunContext::header(const std::string& what) const {
    const RunOptions& o = options;
    const SimulationConfig& c = o.config;
    const std::string geometry =
        c.bed.geometry == Geometry::slab ? "slab (periodic in y over 1 d)" : "plane (x-z)";
    const std::string sinusoid = c.bed.wavelength > 0
                                     ? ", sinusoid lambda = " + io::format_number(c.bed.wavelength) +
                                           " d, A = " + io::format_number(c.bed.amplitude) + " d"
                                     : "";
    io::Header h("dem");
    h.add("content", what)
        .add("units",
             "lengths in d (mean grain diameter), time in sqrt(d/g), velocities in sqrt(g d), mass in rho_p "
             "d^3, stress in rho_p g d")
        .add("params", o.params_source)
        .add("conditions", "rho_p/rho_f = " + io::format_number(c.conditions.density_ratio) +
                               ", Ga = " + io::format_number(c.conditions.galileo) +
                               ", Theta = " + io::format_number(c.conditions.shields))
        .add("bed", geometry + ", L = " + io::format_number(c.bed.length) + " d, depth " +
                        io::format_number(c.bed.depth) + " d, diameters uniform in [" +
                        io::format_number(1 - c.bed.polydispersity) + ", " +
                        io::format_number(1 + c.bed.polydispersity) + "] d" + sinusoid)
        .add("contacts", "k_n = " + io::format_number(sim.config().stiffness()) +
                             " rho_p d^2 g, e_n = " + io::format_number(c.contact.restitution) + ", mu_c = " +
                             io::format_number(c.contact.friction) + ", dt = " + io::format_number(sim.dt()) +
                             (c.contact.tangential_spring > 0
                                  ? ", tangential spring k_t = " + io::format_number(c.contact.tangential_spring) +
                                        " k_n"
                                  : std::string()))
        .add("wind",
             "column " + io::format_number(sim.wind().height()) + " d in cells of " +
                 io::format_number(sim.wind().dz()) + " d, mixing length " + to_string(c.wind_closure.form) +
                 ", heights above the " +
                 (c.wind_frame == WindFrame::surface ? "local coarse-grained surface" : "mean surface"))
        .add("seed", std::to_string(c.bed.seed))
        .add("command", o.command);
    if (o.engine != "ripples")
        h.add("engine", o.engine + ": grains integrated by LAMMPS (pair granular: hooke, Tsuji damping set to "
                                   "our dashpot, limit_damping, linear tangential without history), drag and "
                                   "wind by ripples; the grain-borne stress is the transport part only (the "
                                   "contacts' part is not measured)");
    return h;
}

Every every(double interval, double dt) {
    return {std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)))};
}

void CrossingLog::collect(Simulation& sim) {
    events_.insert(events_.end(), sim.crossings().begin(), sim.crossings().end());
    sim.crossings().clear();
}

void CrossingLog::write(const RunContext& run) const {
    const SimulationConfig& c = run.options.config;
    calibrate::EventLog log;
    log.length = c.bed.length;
    log.crossings = events_;
    calibrate::write_event_log(
        run.stage + "/events.csv", log,
        run.header("crossings of the plane " + io::format_number(c.crossing_height) +
                   " d above the surface coarse-grained over " + io::format_number(c.surface_bin) + " d")
            .render());
}

void SurfaceSnapshots::sample(const Simulation& sim) {
    t_.push_back(sim.time());
    for (double z : sim.surface().heights()) z_.push_back(static_cast<float>(z));
}

void SurfaceSnapshots::write(const RunContext& run) const {
    if (t_.empty()) return;
    const RunOptions& o = run.options;
    io::SpaceTime st;
    st.time_long_name = "time in units of sqrt(d/g) (DEM time)";
    const std::size_t bins = run.sim.surface().heights().size();
    for (std::size_t b = 0; b < bins; ++b)
        st.x.push_back((static_cast<double>(b) + 0.5) * run.sim.surface().bin());
    st.t = t_;
    st.z = z_;
    for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
             {"title", "ripples dem: coarse-grained bed surface Z(x, t)"},
             {"source", "ripples " + io::version() + " dem"},
             {"units_note", "x and z in d, t in sqrt(d/g)"},
             {"seed", std::to_string(o.config.bed.seed)},
             {"command", o.command},
             {"params", o.params_source}})
        st.attributes[k] = v;
    io::write_spacetime(run.stage + "/surface.nc", st);
}

TransportSampler::TransportSampler(Every trigger, std::uint64_t first_step, std::size_t planes)
    : trigger_(trigger),
      first_step_(first_step),
      plane_start_(planes, 0.0),
      contact_start_(planes, 0.0),
      weight_above_(planes, 0.0) {}

namespace {
// Per stress plane: x-momentum per area of the grains whose centres are above it.
std::vector<double> grain_momentum_above(const Simulation& sim, const RunOptions& o) {
    const Grains& g = sim.grains();
    std::vector<double> m(o.config.stress_planes.size(), 0.0);
    for (std::size_t p = 0; p < m.size(); ++p) {
        const double zp = sim.surface().mean() + o.config.stress_planes[p];
        for (std::size_t i = 0; i < g.size(); ++i)
            if (g.z[i] > zp) m[p] += g.mass[i] * g.vx[i];
        m[p] /= o.config.bed.length;
    }
    return m;
}
}  // namespace

void TransportSampler::sample(const Simulation& sim, const RunOptions& o) {
    if (start_ < 0) {
        start_ = sim.time();
        plane_start_ = sim.plane_momentum();
        contact_start_ = sim.plane_contact_momentum();
        u_start_ = sim.wind().velocity();
        phi_start_ = sim.phi();
        grains_start_ = grain_momentum_above(sim, o);
    }
    const Grains& g = sim.grains();
    const double L = o.config.bed.length;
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
    in_flight_ += flying;
    flux_ += flux / L;
    const double buoyant = 1.0 - 1.0 / o.config.conditions.density_ratio;
    for (std::size_t p = 0; p < planes; ++p) weight_above_[p] += buoyant * load[p] / L;
    const std::vector<double>& u = sim.wind().velocity();
    const std::vector<double> tau = sim.wind().fluid_stress(sim.surface().mean());
    const std::vector<double>& phi = sim.phi();
    if (u_.empty()) {
        u_.assign(u.size(), 0.0);
        tau_.assign(tau.size(), 0.0);
        phi_.assign(phi.size(), 0.0);
    }
    for (std::size_t k = 0; k < u.size(); ++k) u_[k] += u[k];
    for (std::size_t k = 0; k < tau.size(); ++k) tau_[k] += tau[k];
    for (std::size_t k = 0; k < phi.size(); ++k) phi_[k] += phi[k];
    surface_sum_ += sim.surface().mean();
    samples_ += 1;
}

void TransportSampler::summarise(RunSummary& s, double length) const {
    s.moving_grains_per_area = mean(in_flight_) / length;
    s.mass_flux = mean(flux_);
    s.mean_surface = mean(surface_sum_);
}

void TransportSampler::write_wind(const RunContext& run) const {
    const WindColumn& wind = run.sim.wind();
    std::ostringstream csv;
    io::Header h = run.header("time-averaged wind over " + io::format_number(samples_) +
                              " samples from t = " + io::format_number(start_));
    h.add("mean surface",
          io::format_number(mean(surface_sum_)) + " d (coarse-grained bed surface, averaged like the wind)");
    h.add("columns",
          "z (d, cell centre; tau at the cell's lower face), u (sqrt(g d)), tau_fluid (rho_p g d), phi "
          "(grain volume fraction)");
    csv << h.render() << "z,u,tau_fluid,phi\n";
    for (std::size_t k = 0; k < u_.size(); ++k)
        csv << io::format_number((k + 0.5) * wind.dz()) << ',' << io::format_number(mean(u_[k])) << ','
            << io::format_number(mean(tau_[k])) << ',' << io::format_number(mean(phi_[k])) << '\n';
    io::write_atomically(run.stage + "/wind.csv", csv.str());
}

namespace {
// x-momentum per area of the fluid in the cells from `face` up (the wind step's inertia: rho_f max(0.1, 1 -
// phi)).
double fluid_momentum_above(const std::vector<double>& u, const std::vector<double>& phi, std::size_t face,
                            double rho_f, double dz) {
    double m = 0;
    for (std::size_t k = face; k < u.size() && k < phi.size(); ++k)
        m += rho_f * std::max(0.1, 1.0 - phi[k]) * u[k] * dz;
    return m;
}
}  // namespace

TransportSampler::StressBalance TransportSampler::write_stress(const RunContext& run) const {
    const RunOptions& o = run.options;
    const Simulation& sim = run.sim;
    const double L = o.config.bed.length, rho_us2 = o.config.conditions.top_stress();
    std::ostringstream csv;
    io::Header h = run.header("stress balance over the averaging window");
    h.add("columns",
          "height above the mean surface (d), tau_fluid, tau_grains (x-momentum carried down per area and "
          "time: m vx of grains crossing, "
          "down minus up, plus x-forces of contacts straddling the plane), tau_contact (that contact part), "
          "storage (the rate of change of the x-momentum of the fluid and the grains above the plane over "
          "the window: nonzero while the wind "
          "adjusts), (tau_fluid + tau_grains + storage) / (rho_f u*^2), weight_above (buoyant weight of the "
          "grains whose centres are above the plane, "
          "per area: the transport load M g~), friction (tau_grains / weight_above: the granular friction "
          "coefficient mu_b; nan if no grain is above)");
    csv << h.render()
        << "height,tau_fluid,tau_grains,tau_contact,storage,sum_over_top,weight_above,friction\n";
    const double window = sim.time() - start_;
    const std::vector<double> carried = sim.plane_momentum(), by_contacts = sim.plane_contact_momentum();
    const std::vector<double> grains_end = grain_momentum_above(sim, o);
    double deviation = 0;
    std::vector<StressPlane> planes;
    for (std::size_t p = 0; p < o.config.stress_planes.size() && samples_ > 0 && window > 0; ++p) {
        const double zp = sim.surface().mean() + o.config.stress_planes[p];
        const auto face =
            std::min(tau_.size() - 1, static_cast<std::size_t>(std::llround(zp / sim.wind().dz())));
        const double tf = mean(tau_[face]);
        const double tg = (carried[p] - plane_start_[p]) / (L * window);
        const double tc = (by_contacts[p] - contact_start_[p]) / (L * window);
        // Fluid and grains above the plane: d/dt (M_fluid + M_grains) = rho_f u*^2 - tau_fluid - tau_grains,
        // at any time, so with the storage dM/dt the balance closes while the wind still adjusts.
        const double rho_f = o.config.conditions.fluid_density(), dz = sim.wind().dz();
        const double storage =
            (fluid_momentum_above(sim.wind().velocity(), sim.phi(), face, rho_f, dz) -
             fluid_momentum_above(u_start_, phi_start_, face, rho_f, dz) + grains_end[p] - grains_start_[p]) /
            window;
        const double ratio = (tf + tg + storage) / rho_us2;
        // Every plane counts: with the contacts' part in tau_grains the balance holds down to 1 d
        // above the surface (validation/dem_stress; the kinetic part alone fell ~40 % short there).
        deviation = std::max(deviation, std::abs(ratio - 1.0));
        const double weight = mean(weight_above_[p]);
        planes.push_back({o.config.stress_planes[p], tg, weight});
        csv << io::format_number(o.config.stress_planes[p]) << ',' << io::format_number(tf) << ','
            << io::format_number(tg) << ',' << io::format_number(tc) << ',' << io::format_number(storage)
            << ',' << io::format_number(ratio) << ',' << io::format_number(weight) << ','
            << (weight > 0 ? io::format_number(tg / weight) : std::string("nan")) << '\n';
    }
    io::write_atomically(run.stage + "/stress.csv", csv.str());
    return {deviation, transport_layer(planes)};  // the planes rise (simulation.cpp checks it)
}

ImpactFlux impact_flux(const std::vector<calibrate::Crossing>& events, const Simulation& sim, double t_begin,
                       double t_end) {
    constexpr int kBlocks = 10;
    const double L = sim.config().bed.length, span = t_end - t_begin;
    double block[kBlocks] = {};
    if (!(span > 0)) return {};
    for (const auto& e : events) {
        if (e.direction > 0 || e.t < t_begin || e.t > t_end) continue;
        const int b = std::min(kBlocks - 1, static_cast<int>((e.t - t_begin) / span * kBlocks));
        block[b] += sim.grains().mass[e.grain] / sim.packing();  // rho_p = 1: mass is volume
    }
    double sum = 0, sq = 0;
    for (double& b : block) {
        b /= L * span / kBlocks;
        sum += b;
        sq += b * b;
    }
    const double mean = sum / kBlocks;
    return {mean, std::sqrt(std::max(0.0, sq / kBlocks - mean * mean) / (kBlocks - 1))};
}

ModeMeasurement::ModeMeasurement(Every trigger, double length, double wavelength)
    : trigger_(trigger),
      length_(length),
      k_(wavelength > 0 ? 2 * std::numbers::pi / wavelength : 0),
      pending_(8, 0.0) {}

void ModeMeasurement::count(const std::vector<calibrate::Crossing>& fresh, const Simulation& sim) {
    if (!active()) return;
    for (const auto& e : fresh) {
        const double v = sim.grains().mass[e.grain] / sim.packing();
        double* p = &pending_[e.direction > 0 ? 4 : 0];
        p[0] += 1;
        p[1] += v;
        p[2] += v * std::cos(k_ * e.x);  // e.x is unwrapped; k is a multiple of 2 pi / L
        p[3] -= v * std::sin(k_ * e.x);
    }
}

void ModeMeasurement::sample(const Simulation& sim) {
    if (!active()) return;
    const std::vector<double>& z = sim.surface().heights();
    const double bin = sim.surface().bin();
    SurfaceModes modes(z.size(), bin, 0.5 * bin);
    const auto& zk = modes.of(z.data());
    const auto n = static_cast<std::size_t>(std::llround(k_ * length_ / (2 * std::numbers::pi)));
    auto at = [&](std::size_t m) { return m < zk.size() ? zk[m] : std::complex<double>(0, 0); };
    const double t = sim.time(), span = since_ < 0 ? 0 : t - since_;
    const double per = span > 0 ? 1.0 / (length_ * span) : 0.0;
    const double row[kColumns] = {t,
                                  at(n).real(),
                                  at(n).imag(),
                                  std::abs(at(2 * n)),
                                  std::abs(at(3 * n)),
                                  pending_[0],
                                  per * pending_[1],
                                  2 * per * pending_[2],
                                  2 * per * pending_[3],
                                  pending_[4],
                                  per * pending_[5],
                                  2 * per * pending_[6],
                                  2 * per * pending_[7],
                                  span};
    rows_.insert(rows_.end(), row, row + kColumns);
    std::fill(pending_.begin(), pending_.end(), 0.0);
    since_ = t;
}

void ModeMeasurement::write(const RunContext& run, const ImpactFlux& phi0, double t_begin) const {
    if (!active()) return;
    const SimulationConfig& c = run.options.config;
    io::Header h = run.header("the bed mode k = 2 pi / " + io::format_number(2 * std::numbers::pi / k_) +
                              " d and the crossing fluxes' components at k, per surface snapshot");
    h.add("phi0", io::format_number(phi0.value) + " +- " + io::format_number(phi0.err) +
                      " d/sqrt(d/g): this run's impact flux, grains crossing down the plane " +
                      io::format_number(c.crossing_height) +
                      " d above the surface, each counted as its volume / (packing " +
                      io::format_number(run.sim.packing()) + " x 1 d), per d of bed, from t = " +
                      io::format_number(t_begin) + " to the end (error: batch means of 10 time blocks)");
    h.add("columns", "t (sqrt(d/g)); Z^ = (2/N) sum Z_i e^{-i k x_i} of the surface coarse-grained over " +
                         io::format_number(c.surface_bin) +
                         " d: zk_re, zk_im (d); |Z^| at 2k and 3k (d); over the interval since the previous "
                         "snapshot: impacts (count), "
                         "impact_flux (phi_0, d/sqrt(d/g)), impact_k_re, impact_k_im (phi^ = (2/(L dt)) sum "
                         "v e^{-i k x}, d/sqrt(d/g)), "
                         "the same for lift-offs; interval (sqrt(d/g), 0 for the first row)");
    std::ostringstream csv;
    csv << h.render()
        << "t,zk_re,zk_im,z2k_abs,z3k_abs,impacts,impact_flux,impact_k_re,impact_k_im,lift_offs,lift_off_"
           "flux,lift_off_k_re,lift_off_k_im,interval\n";
    for (std::size_t r = 0; r + kColumns <= rows_.size(); r += kColumns) {
        for (std::size_t j = 0; j < kColumns; ++j) csv << (j ? "," : "") << io::format_number(rows_[r + j]);
        csv << '\n';
    }
    io::write_atomically(run.stage + "/mode.csv", csv.str());
}

void ProgressReport::maybe_report(const Simulation& sim, std::uint64_t total, std::size_t events) {
    const auto now = std::chrono::steady_clock::now();
    const std::uint64_t step = sim.steps();
    if (!on_ || (now - last_ <= std::chrono::seconds(2) && step != total)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    const double rate = static_cast<double>(step - first_) / std::max(elapsed, 1e-9);
    const double percent = 100.0 * static_cast<double>(step) / static_cast<double>(total);
    const double eta = static_cast<double>(total - step) / std::max(rate, 1e-9);
    if (phase_ == Phase::settling)
        std::fprintf(stderr,
                     "dem: settling t = %.1f / at most %.1f sqrt(d/g) (%.1f%%), %zu awake, %.0f steps/s, "
                     "ETA at most %.0f s\n",
                     sim.time(), time_, percent, sim.awake(), rate, eta);
    else
        std::fprintf(stderr,
                     "dem: t = %.1f / %.1f sqrt(d/g) (%.1f%%), %zu awake, %zu crossings, %.0f steps/s, "
                     "ETA %.0f s\n",
                     sim.time(), time_, percent, sim.awake(), events, rate, eta);
}

}  // namespace ripples::dem::analysis
