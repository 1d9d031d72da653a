#include "ripples/calibrate/synthetic.hpp"

#include "ripples/error.hpp"
#include "ripples/splash/law_tables.hpp"
#include "ripples/splash/rng.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <queue>

namespace ripples::calibrate {

namespace {

void check(const SyntheticOptions& o) {
    if (!(o.length > 0) || o.impacts < 1) throw InputError("synthetic: need length > 0 and impacts >= 1");
    if (!(o.burst_amplitude >= 0 && o.burst_amplitude <= 3))
        throw InputError("--burst-amplitude",
                         "--burst-amplitude " + std::to_string(o.burst_amplitude) + ": must lie in [0, 3]");
    if (!(o.burst_time > 0 && o.burst_time <= 1e6))
        throw InputError("--burst-time",
                         "--burst-time " + std::to_string(o.burst_time) + ": must lie in (0, 1e6] sqrt(d/g)");
    if (!(o.angle_scatter >= 0 && o.angle_scatter < 3))
        throw InputError("--angle-scatter",
                         "--angle-scatter " + std::to_string(o.angle_scatter) + ": must lie in [0, 3)");
}

// Grains in flight, landed in time order; every random number from one counter-based stream
// (draw index, purpose).
class Generator {
public:
    Generator(const TransportLaws& laws, const SyntheticOptions& o)
        : laws_(laws), o_(o), tables_(laws), stream_(o.seed, 0x5Eu) {
        log_.length = o.length;
        log_.source = "synthetic";
        target_ = static_cast<std::size_t>(std::max(16.0, o.flight_density * o.length));
        for (std::size_t i = 0; i < target_; ++i) {
            const splash::Block b = stream_.block(draw_++, 2);
            launch(next_id_++, splash::to_unit(b[0]), splash::to_unit(b[1]) * o.length);
        }
    }

    bool done() const { return flights_.empty(); }

    // The next landing: its impact crossing, its ejecta (Poisson, mean n_up(l) regulated toward the
    // target flight density), their lags and lift-offs.
    Impact land() {
        const double mean_factor = goal() / static_cast<double>(flights_.size());
        const Flight f = flights_.top();
        flights_.pop();
        const double x = f.x_up + f.l;
        const double t_f = std::sqrt(2 * f.l / f.cot);
        const double vx = f.l / t_f;
        log_.crossings.push_back({f.grain, f.t_land, x, 0.7, vx, -vx / f.cot, -1});
        double n_up, eps_mean;
        tables_.ejection(f.l, n_up, eps_mean);
        const int ejecta = poisson(mean_factor * n_up, splash::to_unit(stream_.block(draw_++, 3)[0]));
        Impact record;
        record.l = f.l;
        record.t = f.t_land;
        record.cot = f.cot;
        record.linked = ejecta;
        record.lag_weight = ejecta;
        for (int j = 0; j < ejecta; ++j) {
            const splash::Block e = stream_.block(draw_++, 4);
            const double eps = laws_.lag_shape() == LagShape::exponential
                                   ? -eps_mean * std::log(splash::to_unit(e[0]))
                                   : eps_mean;
            const bool rebound = j == 0 && splash::to_unit(e[1]) < o_.rebound;
            launch(rebound ? f.grain : next_id_++, f.t_land + o_.ejection_delay * splash::to_unit(e[2]),
                   x + eps);
            record.lag_sum += eps;
        }
        if (flights_.empty())
            launch(next_id_++, f.t_land, splash::to_unit(stream_.block(draw_++, 5)[0]) * o_.length);
        return record;
    }

    EventLog take_log() { return std::move(log_); }

private:
    struct Flight {
        double t_land, x_up, l, cot;
        std::uint64_t grain;
        bool operator>(const Flight& b) const { return t_land > b.t_land; }
    };

    void launch(std::uint64_t grain, double t, double x) {
        const splash::Block b = stream_.block(draw_++, 1);
        const splash::Hop hop = tables_.sample_hop(splash::to_unit(b[0]));
        const double s = o_.angle_scatter;
        const double cot =
            hop.cot_theta * std::exp(s * gsl_cdf_ugaussian_Pinv(splash::to_unit(b[1])) - 0.5 * s * s);
        const double t_f = std::sqrt(2 * hop.length / cot);  // tan theta = 1 / cot theta
        const double vx = hop.length / t_f, vz = vx / cot;
        log_.crossings.push_back({grain, t, x, 0.7, vx, vz, +1});
        flights_.push({t + t_f, x, hop.length, cot, grain});
    }

    // The flight population aimed at: the target, modulated in bursts by exp(a y - a^2/2) with y
    // an Ornstein-Uhlenbeck process of correlation time burst_time, advanced to the next landing.
    double goal() {
        double goal = static_cast<double>(target_);
        if (!(o_.burst_amplitude > 0)) return goal;
        const double t = flights_.top().t_land;
        const double decay = std::exp(-(t - t_burst_) / o_.burst_time);
        const double noise = gsl_cdf_ugaussian_Pinv(splash::to_unit(stream_.block(draw_++, 6)[0]));
        burst_ = burst_ * decay + std::sqrt(1 - decay * decay) * noise;
        t_burst_ = t;
        return goal * std::exp(o_.burst_amplitude * burst_ - 0.5 * o_.burst_amplitude * o_.burst_amplitude);
    }

    // Inverse-CDF Poisson draw (at most 1000).
    static int poisson(double mean, double u) {
        double p = std::exp(-mean), cdf = p;
        int k = 0;
        while (u > cdf && k < 1000) {
            ++k;
            p *= mean / k;
            cdf += p;
        }
        return k;
    }

    const TransportLaws& laws_;
    const SyntheticOptions& o_;
    const splash::LawTables tables_;
    const splash::Stream stream_;
    EventLog log_;
    std::priority_queue<Flight, std::vector<Flight>, std::greater<Flight>> flights_;
    std::size_t target_ = 0;
    std::uint64_t next_id_ = 0, draw_ = 0;
    double burst_ = 0, t_burst_ = 0;
};

}  // namespace

EventLog synthesize(const TransportLaws& laws, const SyntheticOptions& o, Measurement* truth) {
    check(o);
    Generator g(laws, o);
    if (truth) *truth = Measurement{};
    for (std::uint64_t n = 0; n < o.impacts && !g.done(); ++n) {
        const Impact record = g.land();
        if (truth) truth->impacts.push_back(record);
    }
    if (truth && !truth->impacts.empty()) {
        truth->length = o.length;
        truth->duration = truth->impacts.back().t - truth->impacts.front().t;
        truth->phi0 = truth->duration > 0
                          ? static_cast<double>(truth->impacts.size()) / (o.length * truth->duration)
                          : 0.0;
    }
    return g.take_log();
}

}  // namespace ripples::calibrate
