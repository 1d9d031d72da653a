#include "ripples/dem/impact.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/parallel.hpp"
#include "ripples/splash/rng.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace ripples::dem {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Estimate estimate(const std::vector<double>& values) {
    Estimate e;
    e.count = static_cast<int>(values.size());
    if (values.empty()) return e;
    for (double v : values) e.mean += v;
    e.mean /= static_cast<double>(values.size());
    double ss = 0;
    for (double v : values) ss += (v - e.mean) * (v - e.mean);
    if (values.size() > 1)
        e.err = std::sqrt(ss / static_cast<double>(values.size() - 1) / static_cast<double>(values.size()));
    return e;
}

// One shot on a copy of the settled bed (the projectile is the last grain), followed against the
// flat plane z = plane: the projectile's first crossing down, its next crossing up (the rebound),
// and each bed grain's first crossing up (ejecta; looked for every few steps, at speeds where a
// grain moves far less than a diameter in between).
ImpactShot shoot(const SimulationConfig& c, const Grains& bed, double plane, double x_aim, double y_aim,
                 const ImpactOptions& o) {
    const double L = c.bed.length, theta = o.angle * kDegree;
    Grains g = bed;
    const double start = plane + 1.5;
    double x0 =
        std::fmod(x_aim - (start - plane + 1.0) / std::tan(theta), L);  // aimed 1 d below the plane at x_aim
    if (x0 < 0) x0 += L;
    g.add(x0, start, 0.5, Motion::awake, c.bed.geometry == Geometry::slab ? y_aim : 0.0);
    const std::size_t me = g.size() - 1;
    g.vx[me] = o.speed * std::cos(theta);
    g.vz[me] = -o.speed * std::sin(theta);
    Simulation sim(c, g);
    const double approach = 3.0 / (o.speed * std::sin(theta));
    const auto steps = static_cast<std::uint64_t>(std::ceil((approach + o.follow_time) / sim.dt()));
    constexpr std::uint64_t kScanEvery = 8;

    ImpactShot s;
    s.x = x_aim;
    const Grains& now = sim.grains();
    auto speed = [&](std::size_t i) { return std::hypot(now.vx[i], now.vz[i]); };
    std::vector<char> out(g.size(), 0);
    bool in = false;
    double speed_sum = 0;
    for (std::uint64_t step = 0; step < steps; ++step) {
        const double before = now.z[me];
        sim.step();
        if (!in && before > plane && now.z[me] <= plane) {
            in = true;
            s.v_in = speed(me);
            s.angle_in = std::atan2(-now.vz[me], now.vx[me]) / kDegree;
            s.energy_in = 0.5 * now.mass[me] * s.v_in * s.v_in;
        } else if (in && !s.rebound && before <= plane && now.z[me] > plane) {
            s.rebound = true;
            s.v_out = speed(me);
            s.angle_out = std::atan2(now.vz[me], now.vx[me]) / kDegree;
            s.energy_out += 0.5 * now.mass[me] * s.v_out * s.v_out;
        }
        if (!in || step % kScanEvery != 0) continue;
        for (std::size_t i = 0; i < me; ++i) {
            if (out[i] || now.z[i] <= plane || now.vz[i] <= 0) continue;
            out[i] = 1;
            const double v = speed(i);
            ++s.ejecta;
            speed_sum += v;
            s.energy_out += 0.5 * now.mass[i] * v * v;
        }
    }
    if (!in)
        throw std::runtime_error(
            "impact: the projectile aimed at x = " + io::show_number(x_aim) +
            " d never reached the plane above the bed (it ended at z = " + io::show_number(now.z[me]) +
            " d, the plane at " + io::show_number(plane) + " d)");
    if (s.ejecta > 0) s.ejecta_speed = speed_sum / s.ejecta;
    return s;
}

}  // namespace

void ImpactOptions::validate() const {
    if (!(speed > 0 && speed <= 200)) io::reject("speed", speed, "in (0, 200] sqrt(g d)");
    if (!(angle > 1 && angle <= 90)) io::reject("angle", angle, "in (1, 90] degrees below the horizontal");
    if (!(shots >= 2 && shots <= 1000000)) io::reject("shots", shots, "in [2, 1e6]");
    if (!(settle_time >= 0 && settle_time <= 1e3))
        io::reject("settle-time", settle_time, "in [0, 1e3] sqrt(d/g)");
    if (!(follow_time > 0 && follow_time <= 100))
        io::reject("follow-time", follow_time, "in (0, 100] sqrt(d/g)");
    if (!(threads >= 1 && threads <= 256)) io::reject("threads", threads, "in [1, 256]");
    config.validate();
}

namespace {

// The settled bed, every grain at rest: a grain still moving after the settling would otherwise
// rise above the plane and meet the projectile in flight.
Grains bed_at_rest(const Simulation& settle) {
    Grains bed = settle.grains();
    for (std::size_t i = 0; i < bed.size(); ++i) {
        bed.image[i] = 0;
        bed.vx[i] = bed.vz[i] = bed.spin[i] = bed.vy[i] = bed.spin_x[i] = bed.spin_z[i] = 0;
    }
    return bed;
}

// The highest grain centre (the largest of the 2 d columns' highest).
double highest_centre(const Grains& bed, double length) {
    const auto columns = static_cast<std::size_t>(length / 2.0);
    std::vector<double> highest(columns, 0.0);
    for (std::size_t i = 0; i < bed.size(); ++i) {
        double& h = highest[std::min(columns - 1, static_cast<std::size_t>(bed.x[i] / 2.0))];
        h = std::max(h, bed.z[i]);
    }
    return *std::max_element(highest.begin(), highest.end());
}

// The shots on threads, each aimed by its own counter-based draw (thread-count independent).
void fire(const SimulationConfig& c, const Grains& bed, const ImpactOptions& options, ImpactResult& r) {
    r.shots.resize(static_cast<std::size_t>(options.shots));
    const splash::Stream stream(options.seed, 0x1A);
    std::atomic<int> next{0}, done{0};
    std::mutex lock;
    std::exception_ptr failure;
    const auto t0 = std::chrono::steady_clock::now();
    run_on_threads(options.threads, [&] {
        for (int i; (i = next.fetch_add(1)) < options.shots;) {
            try {
                const auto aim = stream.block(static_cast<std::uint64_t>(i), 0);
                const double x = c.bed.length * splash::to_unit(aim[0]),
                             y = kSlabWidth * splash::to_unit(aim[1]);
                r.shots[static_cast<std::size_t>(i)] = shoot(c, bed, r.plane, x, y, options);
                const int finished = ++done;
                if (finished % 10 != 0 && finished != options.shots) continue;
                const double secs =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                std::fprintf(stderr, "impact: %d/%d shots, %.2f shots/s, ETA %.0f s\n", finished,
                             options.shots, finished / std::max(secs, 1e-9),
                             secs / finished * (options.shots - finished));
            } catch (...) {
                std::lock_guard<std::mutex> g(lock);
                if (!failure) failure = std::current_exception();
                next = options.shots;
            }
        }
    });
    if (failure) std::rethrow_exception(failure);
}

void summarize(ImpactResult& r) {
    std::vector<double> rebound, restitution, angle, ejecta, ejecta_speed, v_in;
    for (const ImpactShot& s : r.shots) {
        rebound.push_back(s.rebound ? 1.0 : 0.0);
        v_in.push_back(s.v_in);
        ejecta.push_back(s.ejecta);
        if (s.rebound) {
            restitution.push_back(s.v_out / s.v_in);
            angle.push_back(s.angle_out);
        }
        if (s.ejecta > 0) ejecta_speed.push_back(s.ejecta_speed);
    }
    r.impact_speed = estimate(v_in);
    r.rebound_probability = estimate(rebound);
    r.restitution = estimate(restitution);
    r.rebound_angle = estimate(angle);
    r.ejecta_mean = estimate(ejecta);
    r.ejecta_speed_mean = estimate(ejecta_speed);
}

}  // namespace

ImpactResult run_impacts(const ImpactOptions& options) {
    options.validate();
    SimulationConfig c = options.config;
    c.wind = false;
    c.launch_spacing = 0;
    c.sleep.enabled = false;  // every grain integrated: the splash of the full bed
    c.stress_planes.clear();
    c.threads = 1;  // shots run in parallel instead
    c.bed.seed = options.seed;
    Simulation settle(c);
    settle.run(static_cast<std::uint64_t>(std::ceil(options.settle_time / settle.dt())));
    settle.update_surface();
    const Grains bed = bed_at_rest(settle);
    ImpactResult r;
    r.bed_grains = bed.size();
    r.dt = settle.dt();
    r.stiffness = c.stiffness();
    r.surface = settle.surface().mean();
    r.top = highest_centre(bed, c.bed.length);
    // The plane just out of the bed's reach: the highest grain centre plus the impactor's radius
    // and the largest grain's (1.1 d with the default polydispersity). A grain crossing it upwards
    // has been lifted out of the bed, and the impactor crosses it in free flight on the way in
    // whatever it hits, even a grazing hit on the highest grain. (The calibration's plane, 0.7 d
    // above the coarse-grained surface, lies less than 1 d above the top grains' centres: an
    // impactor bouncing off a top grain need not cross it.)
    r.plane = r.top + 0.5 + *std::max_element(bed.radius.begin(), bed.radius.end());
    fire(c, bed, options, r);
    summarize(r);
    return r;
}

}  // namespace ripples::dem
