#include "ripples/calibrate/synthetic.hpp"

#include "ripples/error.hpp"
#include "ripples/splash/law_tables.hpp"
#include "ripples/splash/rng.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <queue>

namespace ripples::calibrate {

EventLog synthesize(const TransportLaws& laws, const SyntheticOptions& o, Measurement* truth) {
    if (!(o.length > 0) || o.impacts < 1) throw InputError("synthetic: need length > 0 and impacts >= 1");
    if (!(o.burst_amplitude >= 0 && o.burst_amplitude <= 3))
        throw InputError("--burst-amplitude", "--burst-amplitude " + std::to_string(o.burst_amplitude) + ": must lie in [0, 3]");
    if (!(o.burst_time > 0 && o.burst_time <= 1e6))
        throw InputError("--burst-time", "--burst-time " + std::to_string(o.burst_time) + ": must lie in (0, 1e6] sqrt(d/g)");
    if (!(o.angle_scatter >= 0 && o.angle_scatter < 3))
        throw InputError("--angle-scatter", "--angle-scatter " + std::to_string(o.angle_scatter) + ": must lie in [0, 3)");
    const splash::LawTables tables(laws);
    const splash::Stream stream(o.seed, 0x5Eu);
    EventLog log;
    log.length = o.length;
    log.source = "synthetic";
    struct Flight {
        double t_land, x_up, l, cot;
        std::uint64_t grain;
        bool operator>(const Flight& b) const { return t_land > b.t_land; }
    };
    std::priority_queue<Flight, std::vector<Flight>, std::greater<Flight>> flights;
    std::uint64_t next_id = 0, draw = 0;
    auto launch = [&](std::uint64_t grain, double t, double x) {
        const splash::Block b = stream.block(draw++, 1);
        const splash::Hop hop = tables.sample_hop(splash::to_unit(b[0]));
        const double s = o.angle_scatter;
        const double cot = hop.cot_theta * std::exp(s * gsl_cdf_ugaussian_Pinv(splash::to_unit(b[1])) - 0.5 * s * s);
        const double t_f = std::sqrt(2 * hop.length / cot);  // tan theta = 1 / cot theta
        const double vx = hop.length / t_f, vz = vx / cot;
        log.crossings.push_back({grain, t, x, 0.7, vx, vz, +1});
        flights.push({t + t_f, x, hop.length, cot, grain});
    };
    const auto target = static_cast<std::size_t>(std::max(16.0, o.flight_density * o.length));
    for (std::size_t i = 0; i < target; ++i) {
        const splash::Block b = stream.block(draw++, 2);
        launch(next_id++, splash::to_unit(b[0]), splash::to_unit(b[1]) * o.length);
    }
    if (truth) *truth = Measurement{};
    double burst = 0, t_burst = 0;  // the Ornstein-Uhlenbeck state y and when it was last advanced
    for (std::uint64_t n = 0; n < o.impacts && !flights.empty(); ++n) {
        const Flight f = flights.top();
        double goal = static_cast<double>(target);
        if (o.burst_amplitude > 0) {
            const double decay = std::exp(-(f.t_land - t_burst) / o.burst_time);
            const double noise = gsl_cdf_ugaussian_Pinv(splash::to_unit(stream.block(draw++, 6)[0]));
            burst = burst * decay + std::sqrt(1 - decay * decay) * noise;
            t_burst = f.t_land;
            goal *= std::exp(o.burst_amplitude * burst - 0.5 * o.burst_amplitude * o.burst_amplitude);
        }
        const double mean_factor = goal / static_cast<double>(flights.size());
        flights.pop();
        const double x = f.x_up + f.l;
        const double t_f = std::sqrt(2 * f.l / f.cot);
        const double vx = f.l / t_f;
        log.crossings.push_back({f.grain, f.t_land, x, 0.7, vx, -vx / f.cot, -1});
        double n_up, eps_mean;
        tables.ejection(f.l, n_up, eps_mean);
        const splash::Block b = stream.block(draw++, 3);
        double u = splash::to_unit(b[0]), p = std::exp(-mean_factor * n_up), cdf = p;
        int ejecta = 0;
        while (u > cdf && ejecta < 1000) {
            ++ejecta;
            p *= mean_factor * n_up / ejecta;
            cdf += p;
        }
        Impact record;
        record.l = f.l;
        record.t = f.t_land;
        record.cot = f.cot;
        record.linked = ejecta;
        record.lag_weight = ejecta;
        for (int j = 0; j < ejecta; ++j) {
            const splash::Block e = stream.block(draw++, 4);
            const double eps = laws.lag_shape() == LagShape::exponential ? -eps_mean * std::log(splash::to_unit(e[0])) : eps_mean;
            const bool rebound = j == 0 && splash::to_unit(e[1]) < o.rebound;
            launch(rebound ? f.grain : next_id++, f.t_land + o.ejection_delay * splash::to_unit(e[2]), x + eps);
            record.lag_sum += eps;
        }
        if (truth) truth->impacts.push_back(record);
        if (flights.empty()) {
            const splash::Block r = stream.block(draw++, 5);
            launch(next_id++, f.t_land, splash::to_unit(r[0]) * o.length);
        }
    }
    if (truth && !truth->impacts.empty()) {
        truth->length = o.length;
        truth->duration = truth->impacts.back().t - truth->impacts.front().t;
        truth->phi0 = truth->duration > 0 ? static_cast<double>(truth->impacts.size()) / (o.length * truth->duration) : 0.0;
    }
    return log;
}

}  // namespace ripples::calibrate
