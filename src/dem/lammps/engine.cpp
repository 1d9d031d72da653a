#include "ripples/dem/lammps_engine.hpp"

#include "../run_outputs.hpp"
#include "coupling.hpp"
#include "mirror.hpp"

#include "ripples/dem/lammps_data.hpp"
#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#define LAMMPS_LIB_MPI
#include <library.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

namespace ripples::dem::lammps {

// Tsuji et al.'s damping factor alpha(e) of pair granular's `damping tsuji` (LAMMPS docs), which
// falls from 1.27 at e = 0 to 0 at e = 1; inverted by bisection for alpha = 2 zeta.
double restitution_for_damping_ratio(double zeta) {
    auto alpha = [](double e) {
        return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
               18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
    };
    double lo = 0, hi = 1;
    for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
        const double mid = 0.5 * (lo + hi);
        (alpha(mid) > 2.0 * zeta ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

namespace {
// Every number LAMMPS is given to 17 digits: the same doubles as ours.
std::string exact(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}
}  // namespace

// hooke's damping slot holds the restitution for tsuji damping
std::string contact_command(const SimulationConfig& c) {
    ContactLaw law = c.contact;
    law.stiffness = c.stiffness();
    return "pair_coeff * * hooke " + exact(law.stiffness) + " " +
           exact(restitution_for_damping_ratio(law.damping_ratio())) + " tangential linear_nohistory 1.0 " +
           exact(law.friction) + " damping tsuji limit_damping";
}

std::vector<std::string> setup_commands(const SimulationConfig& c, const std::string& data_file) {
    return {"units lj",
            "dimension 2",
            "atom_style sphere",
            "atom_modify map array",
            "boundary p fm p",  // x periodic; our z is LAMMPS' y: fixed below, open above
            "comm_modify vel yes",
            "processors * 1 1",
            "read_data " + data_file,
            "pair_style granular",
            contact_command(c),
            "neighbor 0.3 bin",
            "neigh_modify delay 0 every 1 check yes",
            "group mobile type 1",
            "group bottom type 2",
            "fix freeze bottom freeze",
            "fix integrate mobile nve/sphere",
            "fix gravity mobile gravity " + exact(c.conditions.reduced_gravity()) + " vector 0 -1 0",
            "fix previous all property/atom d_xprev d_zprev",
            "fix wind mobile external pf/callback 1 1",
            "fix plane all enforce2d",
            "timestep " + exact(c.step_length()),
            "thermo 0"};
}

namespace {

void check_supported(const RunOptions& o) {
    if (o.config.sleep.enabled)
        throw InputError("--sleep", "--engine lammps integrates every grain: drop --sleep");
    if (o.config.bed.geometry != Geometry::plane)
        throw InputError("--geometry", "--engine lammps runs --geometry plane only");
}

// Collective: every grain's state from LAMMPS into the mirror (atom ids are grain index + 1).
void pull_state(void* lmp, Simulation& mirror) {
    Grains& g = ExternalEngineAccess::grains(mirror);
    const std::size_t n = g.size();
    std::vector<double> x(3 * n), v(3 * n), w(3 * n);
    std::vector<int> image(n);
    lammps_gather_atoms(lmp, const_cast<char*>("x"), 1, 3, x.data());
    lammps_gather_atoms(lmp, const_cast<char*>("v"), 1, 3, v.data());
    lammps_gather_atoms(lmp, const_cast<char*>("omega"), 1, 3, w.data());
    lammps_gather_atoms(lmp, const_cast<char*>("image"), 0, 1, image.data());
    const double L = mirror.config().bed.length;
    for (std::size_t i = 0; i < n; ++i) {
        double xi = x[3 * i] - L * std::floor(x[3 * i] / L);
        if (!(xi < L)) xi = 0;
        g.x[i] = xi;
        g.image[i] = (image[i] & 1023) - 512 + static_cast<int>(std::floor(x[3 * i] / L));
        g.z[i] = x[3 * i + 1];
        g.vx[i] = v[3 * i];
        g.vz[i] = v[3 * i + 1];
        g.spin[i] = -w[3 * i + 2];  // LAMMPS' spin about its z (out of the x-y plane) is ours about -y
    }
}

// Collective: launched grains' velocities from the mirror into LAMMPS.
void push_velocities(void* lmp, const Grains& before, const Grains& after) {
    std::vector<int> ids;
    std::vector<double> v;
    for (std::size_t i = 0; i < after.size(); ++i)
        if (after.vx[i] != before.vx[i] || after.vz[i] != before.vz[i]) {
            ids.push_back(static_cast<int>(i) + 1);
            v.insert(v.end(), {after.vx[i], after.vz[i], 0.0});
        }
    if (!ids.empty())
        lammps_scatter_atoms_subset(lmp, const_cast<char*>("v"), 1, 3, static_cast<int>(ids.size()), ids.data(),
                                    v.data());
}

class Engine {
public:
    Engine(const RunOptions& o, MPI_Comm comm) : o_(o), comm_(comm), mirror_(o.config) {
        MPI_Comm_rank(comm, &rank_);
        MPI_Comm_size(comm, &ranks_);
        const std::string data = o.out + "/lammps.data";
        if (rank_ == 0)
            write_lammps_data(data, mirror_.grains(), o.config.bed.length, mirror_.wind().height());
        MPI_Barrier(comm);
        const std::string log = o.out + "/lammps.log";  // LAMMPS' own log, its messages and errors
        const char* args[] = {"ripples", "-log", log.c_str(), "-screen", "none", "-nocite"};
        lmp_ = lammps_open(6, const_cast<char**>(args), comm, nullptr);
        if (lmp_ == nullptr) throw std::runtime_error("LAMMPS could not be started");
        for (const std::string& line : setup_commands(o.config, data)) command(line);
        coupling_ = std::make_unique<Coupling>(lmp_, comm, mirror_, o);
        lammps_set_fix_external_callback(lmp_, "wind", &Coupling::callback, coupling_.get());
    }
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;
    ~Engine() { lammps_close(lmp_); }

    RunSummary run() {
        analysis::Analyzers a = analysis::Analyzers::for_run(o_, mirror_.dt());
        settle();
        transport(a);
        RunSummary s;
        if (rank_ == 0) {
            ExternalEngineAccess::set_max_overlap(mirror_, std::numeric_limits<double>::quiet_NaN());
            s = analysis::summarise(mirror_, timing_, a, o_);
            s.momentum_imbalance = std::numeric_limits<double>::quiet_NaN();  // not budgeted here
            s.ranks = ranks_;
            analysis::write_outputs(mirror_, a, o_, s);
        }
        return s;
    }

private:
    void command(const std::string& line) {
        lammps_command(lmp_, line.c_str());
        if (lammps_has_error(lmp_)) {
            char message[512] = {};
            lammps_get_last_error_message(lmp_, message, sizeof message);
            throw std::runtime_error("LAMMPS: " + line + ": " + message);
        }
    }
    // Settling without wind for settle_time (every grain integrated: no early end).
    void settle() {
        const auto steps = static_cast<std::uint64_t>(std::ceil(o_.settle_time / mirror_.dt()));
        if (o_.progress && rank_ == 0)
            std::fprintf(stderr, "dem (lammps, %d ranks): %zu grains settling for %.1f sqrt(d/g)\n", ranks_,
                         mirror_.grains().size(), o_.settle_time);
        if (steps > 0) command("run " + std::to_string(steps) + " post no");
        pull_state(lmp_, mirror_);
        const Grains before = mirror_.grains();
        mirror_.set_wind(o_.config.wind);
        mirror_.begin_transport();  // the clock at 0, the launched grains, the clear-fluid wind
        push_velocities(lmp_, before, mirror_.grains());
    }

    // The transport phase as one LAMMPS run; the measurements from the coupling's step end, on
    // the analyzers' triggers (collective: every rank reaches the same steps).
    void transport(analysis::Analyzers& a) {
        using clock = std::chrono::steady_clock;
        const auto total = static_cast<std::uint64_t>(std::ceil(o_.time / mirror_.dt()));
        analysis::ProgressReport progress(o_.progress && rank_ == 0, o_.time, 0);
        const std::uint64_t surface_every = ExternalEngineAccess::surface_every(mirror_);
        coupling_->begin_transport([&, surface_every] {
            const std::uint64_t step = coupling_->steps();
            const bool due = step % surface_every == 0 || a.transport.trigger()(step) ||
                             a.surface.trigger()(step) || a.mode.trigger()(step) || step == total;
            if (!due) return;
            measure(a);
            progress.maybe_report(mirror_, total, a.crossings.events().size());
        });
        std::size_t mobile = 0;
        for (Motion m : mirror_.grains().motion) mobile += m == Motion::awake;
        const auto t0 = clock::now();
        command("run " + std::to_string(total) + " post no");
        timing_.seconds = std::chrono::duration<double>(clock::now() - t0).count();
        timing_.steps_counted = static_cast<double>(total);
        timing_.awake_sum = static_cast<double>(mobile) * static_cast<double>(total);
    }

    // On a trigger step: the mirror brought up to date (every rank: the surface the ranks use next),
    // the crossings and plane momenta gathered, the analyzers called on rank 0 as run.cpp calls them.
    void measure(analysis::Analyzers& a) {
        const std::uint64_t step = coupling_->steps();
        std::vector<calibrate::Crossing> fresh = coupling_->drain_crossings();
        const std::vector<double> planes = coupling_->plane_momentum();
        pull_state(lmp_, mirror_);
        ExternalEngineAccess::set_clock(mirror_, coupling_->time(), step);
        if (step % ExternalEngineAccess::surface_every(mirror_) == 0) mirror_.update_surface();
        if (rank_ != 0) return;
        ExternalEngineAccess::plane_momentum(mirror_) = planes;
        mirror_.crossings().insert(mirror_.crossings().end(), fresh.begin(), fresh.end());
        a.mode.count(mirror_.crossings(), mirror_);
        a.crossings.collect(mirror_);
        if (a.surface.trigger()(step)) a.surface.sample(mirror_);
        if (a.mode.trigger()(step)) a.mode.sample(mirror_);
        if (a.transport.due(step)) a.transport.sample(mirror_, o_);
    }

    const RunOptions& o_;
    MPI_Comm comm_;
    int rank_ = 0, ranks_ = 1;
    Simulation mirror_;
    void* lmp_ = nullptr;
    std::unique_ptr<Coupling> coupling_;
    analysis::LoopTiming timing_;
};

}  // namespace

RunSummary run(const RunOptions& options, MPI_Comm comm) {
    RunOptions o = options;
    o.engine = "lammps";
    o.validate();
    check_supported(o);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    io::OutputLock lock;
    if (rank == 0) lock = io::prepare_output_directory(o.out);
    MPI_Barrier(comm);
    Engine engine(o, comm);
    return engine.run();
}

}  // namespace ripples::dem::lammps
