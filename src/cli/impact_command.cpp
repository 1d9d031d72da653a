// ripples impact: single-grain impacts on a settled bed without wind (dem/impact.hpp).
#include "commands.hpp"

#include "ripples/dem/impact.hpp"
#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/io/params.hpp"

#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace ripples::cli {
namespace {

struct ImpactArgs {
    std::string params, out, command, geometry = "slab";  // ripples dem's default
    dem::ImpactOptions impact;
    bool summary = false;
};

io::JsonObject estimate_json(io::JsonObject& j, const std::string& key, const dem::Estimate& e) {
    j.add(key, e.count > 0 ? std::optional<double>(e.mean) : std::nullopt)
        .add(key + "_err", e.count > 1 ? std::optional<double>(e.err) : std::nullopt);
    return j;
}

void write_shots(const ImpactArgs& a, const dem::ImpactResult& r) {
    const dem::ImpactOptions& o = a.impact;
    std::ostringstream csv;
    csv << io::Header("impact shots")
               .add("units",
                    "x in d; speeds in sqrt(g d); angles in degrees above (out) or below (in) the "
                    "horizontal; energy in rho_p d^4 g")
               .add("params", a.params)
               .add("bed", "L = " + io::format_number(o.config.bed.length) + " d, depth " +
                               io::format_number(o.config.bed.depth) + " d, " + std::to_string(r.bed_grains) +
                               " grains, settled " + io::format_number(o.settle_time) +
                               " sqrt(d/g); coarse-grained surface " + io::format_number(r.surface) +
                               " d, highest grain centre " + io::format_number(r.top) +
                               " d; velocities at the plane z = " + io::format_number(r.plane) + " d")
               .add("contacts", "k_n = " + io::format_number(r.stiffness) +
                                    ", e_n = " + io::format_number(o.config.contact.restitution) +
                                    ", mu_c = " + io::format_number(o.config.contact.friction) +
                                    ", dt = " + io::format_number(r.dt))
               .add("shot", "v_in = " + io::format_number(o.speed) +
                                ", angle = " + io::format_number(o.angle) + ", followed " +
                                io::format_number(o.follow_time) + " sqrt(d/g)")
               .add("seed", std::to_string(o.seed))
               .add("command", a.command)
               .render()
        << "x,v_in,angle_in,rebound,v_out,angle_out,ejecta,ejecta_speed,energy_in,energy_out\n";
    for (const dem::ImpactShot& s : r.shots)
        csv << io::format_number(s.x) << ',' << io::format_number(s.v_in) << ','
            << io::format_number(s.angle_in) << ',' << (s.rebound ? 1 : 0) << ','
            << io::format_number(s.v_out) << ',' << io::format_number(s.angle_out) << ',' << s.ejecta << ','
            << io::format_number(s.ejecta_speed) << ',' << io::format_number(s.energy_in) << ','
            << io::format_number(s.energy_out) << '\n';
    io::write_atomically(a.out + "/impacts.csv", csv.str());
}

void run(ImpactArgs& a) {
    if (a.out.empty() && !a.summary)
        throw InputError("--out", "nothing would be written: give --out DIR, --summary, or both");
    const io::Params p = io::load_params(a.params);
    a.impact.config.conditions = dem::conditions_from_params(p);
    a.impact.config.bed.geometry = dem::parse_geometry(a.geometry);
    io::OutputLock lock;
    if (!a.out.empty()) lock = io::prepare_output_directory(a.out);
    const dem::ImpactResult r = dem::run_impacts(a.impact);
    if (!a.out.empty()) write_shots(a, r);
    if (a.summary) {
        io::JsonObject j;
        j.add("params", a.params)
            .add("seed", static_cast<long long>(a.impact.seed))
            .add("version", io::version())
            .add("speed", a.impact.speed)
            .add("angle", a.impact.angle)
            .add("shots", static_cast<long long>(r.shots.size()))
            .add("bed_grains", static_cast<long long>(r.bed_grains))
            .add("surface", r.surface)
            .add("top", r.top)
            .add("plane", r.plane);
        estimate_json(j, "impact_speed", r.impact_speed);
        estimate_json(j, "rebound_probability", r.rebound_probability);
        estimate_json(j, "restitution", r.restitution);
        estimate_json(j, "rebound_angle", r.rebound_angle);
        estimate_json(j, "ejecta_mean", r.ejecta_mean);
        estimate_json(j, "ejecta_speed_mean", r.ejecta_speed_mean);
        std::cout << j.str() << "\n";
    }
}

}  // namespace

void add_impact_command(CLI::App& app, int argc, char** argv) {
    auto a = std::make_shared<ImpactArgs>();
    for (int i = 0; i < argc; ++i) a->command += (i ? " " : "") + std::string(argv[i]);
    dem::ImpactOptions& o = a->impact;
    dem::SimulationConfig& c = o.config;
    c.bed.length = 60;
    c.bed.depth = 10;
    CLI::App* cmd = app.add_subcommand(
        "impact",
        "Single-grain impacts on a DEM bed settled without wind (the DEM's contacts, from the params file's "
        "[planet]): each "
        "shot aims one grain at a random place at --speed and --angle and follows it for --follow-time. "
        "Velocities are taken "
        "where grains cross the plane just out of the bed's reach (its highest grain centre plus the "
        "impactor's and the largest grain's radii): the impactor's next upward crossing is "
        "its rebound, other grains' first upward crossings are ejecta. Units: lengths in d, time in "
        "sqrt(d/g), speeds in sqrt(g d).");
    cmd->add_option("--params", a->params, "params TOML with a [planet] table")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", a->out,
                    "output directory: impacts.csv, one row per shot (optional with --summary)");
    cmd->add_option("--speed", o.speed,
                    "launch speed 1.5 d above the plane (sqrt(g d)); the speed at the plane is reported as "
                    "impact_speed")
        ->capture_default_str();
    cmd->add_option("--angle", o.angle, "impact angle below the horizontal (degrees)")->capture_default_str();
    cmd->add_option("--shots", o.shots,
                    "number of impacts, each at its own random place on the same settled bed")
        ->capture_default_str();
    cmd->add_option("--follow-time", o.follow_time, "time each shot is followed (sqrt(d/g))")
        ->capture_default_str();
    cmd->add_option("--settle-time", o.settle_time, "settling of the bed before the shots (sqrt(d/g))")
        ->capture_default_str();
    cmd->add_option("--length", c.bed.length, "periodic bed length (d)")->capture_default_str();
    cmd->add_option("--bed-depth", c.bed.depth, "thickness of the loose bed (d)")->capture_default_str();
    cmd->add_option(
           "--geometry", a->geometry,
           "slab (quasi-3-D, periodic in y over 1 d; the impactor's y is random) or plane, as ripples dem")
        ->check(CLI::IsMember({"plane", "slab"}))
        ->capture_default_str();
    cmd->add_option("--restitution", c.contact.restitution, "normal restitution e_n")->capture_default_str();
    cmd->add_option("--friction", c.contact.friction, "Coulomb friction mu_c")->capture_default_str();
    cmd->add_option("--stiffness", c.contact.stiffness, "k_n (rho_p d^2 g); 0 = automatic (as ripples dem)")
        ->capture_default_str();
    cmd->add_option("--threads", o.threads, "shots in parallel (results do not depend on it)")
        ->capture_default_str();
    add_seed_option(cmd, o.seed, "seed of the bed and of the aim points");
    cmd->add_flag(
        "--summary", a->summary,
        "JSON on stdout: impact_speed (at the plane), rebound_probability, restitution (|v_out|/|v_in| of "
        "rebounds), rebound_angle (degrees), ejecta_mean "
        "(per impact), ejecta_speed_mean (sqrt(g d)), each with _err, its standard error over shots");
    cmd->callback([a] { run(*a); });
}

}  // namespace ripples::cli
