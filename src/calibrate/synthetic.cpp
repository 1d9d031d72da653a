#include "ripples/calibrate/synthetic.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/splash/law_tables.hpp"
#include "ripples/splash/rng.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <queue>

namespace ripples::calibrate {

namespace {

void check(const SyntheticOptions& o) {
    if (!(o.length > 0) || o.impacts < 1) throw InputError("synthetic: need length > 0 and impacts >= 1");
    io::require("--burst-amplitude", o.burst_amplitude, o.burst_amplitude >= 0 && o.burst_amplitude <= 3,
                "in [0, 3]");
    io::require("--burst-time", o.burst_time, o.burst_time > 0 && o.burst_time <= 1e6,
                "in (0, 1e6] sqrt(d/g)");
    io::require("--angle-scatter", o.angle_scatter, o.angle_scatter >= 0 && o.angle_scatter < 3, "in [0, 3)");
    io::require("--angle-tail", o.angle_tail, o.angle_tail == 0 || (o.angle_tail > 1 && o.angle_tail <= 100),
                "0 (none) or in (1, 100] (the mean must exist)");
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
        mean_n_up(landing_n_up_, airborne_n_up_);
        for (std::size_t i = 0; i < target_; ++i) {
            const splash::Block b = stream_.block(draw_++, 2);
            launch(next_id_++, splash::to_unit(b[0]), splash::to_unit(b[1]) * o.length);
        }
    }

    bool done() const { return flights_.empty(); }

    // The next landing: its impact crossing, its ejecta (Poisson, mean n_up(l) times the factor its
    // grain was launched with), their lags and lift-offs.
    Impact land() {
        steer(goal(), flights_.top().t_land);
        const Flight f = flights_.top();
        flights_.pop();
        const double x = f.x_up + f.l;
        const double t_f = std::sqrt(2 * f.l / f.cot);
        const double vx = f.l / t_f;
        log_.crossings.push_back({f.grain, f.t_land, x, 0.7, vx, -vx / f.cot_impact, -1});
        double n_up, eps_mean;
        tables_.ejection(f.l, n_up, eps_mean);
        next_generation_ -= f.factor * n_up;
        const int ejecta = poisson(f.factor * n_up, splash::to_unit(stream_.block(draw_++, 3)[0]));
        Impact record;
        record.l = f.l;
        record.t = f.t_land;
        record.flight = t_f;
        record.cot = f.cot_impact;
        record.linked = ejecta;
        record.lag_weight = ejecta;
        for (int j = 0; j < ejecta; ++j) {
            const splash::Block e = stream_.block(draw_++, 4);
            const double eps = laws_.lag_shape() == LagShape::exponential
                                   ? -eps_mean * std::log(splash::to_unit(e[0]))
                                   : eps_mean;
            const bool rebound = j == 0 && splash::to_unit(e[1]) < o_.rebound;
            launch(rebound ? f.grain : next_id_++, f.t_land + o_.ejection_delay * splash::to_unit(e[2]),
                   x + eps, true);
            record.lag_sum += eps;
        }
        if (flights_.empty())
            launch(next_id_++, f.t_land, splash::to_unit(stream_.block(draw_++, 5)[0]) * o_.length, true);
        return record;
    }

    EventLog take_log() { return std::move(log_); }

private:
    struct Flight {
        double t_land, x_up, l, cot;
        double cot_impact;  // at the impact crossing: cot times the grazing factor
        double factor;  // set at launch (steer)
        std::uint64_t grain;
        bool operator>(const Flight& b) const { return t_land > b.t_land; }
    };

    // A steered grain's factor is the steady one, 1 / <n_up> over landings, times the ratio of the next
    // generation's expected size in steady flight at the goal to its present size (within a factor 10);
    // the first grains have factor 1. Set at launch, before the hop length is drawn, the factor is
    // the same in the mean for every l, so the events hold n_up(l) up to a constant. A factor set at
    // landing would not: in bursts, short hops launched in a burst land while it lasts, and the
    // realised gamma_n falls (0.387 for 0.40 in Earth's bursts).
    void launch(std::uint64_t grain, double t, double x, bool steered = false) {
        const splash::Block b = stream_.block(draw_++, 1);
        const splash::Hop hop = tables_.sample_hop(splash::to_unit(b[0]));
        const double s = o_.angle_scatter;
        const double cot =
            hop.cot_theta * std::exp(s * gsl_cdf_ugaussian_Pinv(splash::to_unit(b[1])) - 0.5 * s * s);
        const double t_f = std::sqrt(2 * hop.length / cot);  // tan theta = 1 / cot theta
        const double vx = hop.length / t_f, vz = vx / cot;
        log_.crossings.push_back({grain, t, x, 0.7, vx, vz, +1});
        double n_up, eps_mean;
        tables_.ejection(hop.length, n_up, eps_mean);
        const double factor =
            steered ? std::clamp(next_generation_goal_ / (landing_n_up_ * std::max(next_generation_, 1e-3)),
                                 0.1, 10.0)
                    : 1.0;
        next_generation_ += factor * n_up;
        flights_.push({t + t_f, x, hop.length, cot, cot * grazing(splash::to_unit(b[2])), factor, grain});
    }

    // A crossing's cot theta = vx / |vz| diverges where the trajectory meets the plane near its apex; the
    // crossings come at a rate proportional to |vz|, so P(cot > C) ~ C^-2: a Pareto factor of index
    // angle_tail, of mean 1 (1 for angle_tail = 0).
    double grazing(double u) const {
        const double a = o_.angle_tail;
        return a > 0 ? (a - 1) / a * std::pow(u, -1 / a) : 1.0;
    }

    // The mean n_up(l) over landings (P0) and over the grains in flight, whose hops count by their
    // flight time sqrt(2 l / cot theta(l)) (the log-normal scatter of cot theta scales every l's alike).
    void mean_n_up(double& landing, double& airborne) const {
        constexpr int kNodes = 1 << 14;
        double sum = 0, weighted = 0, time = 0;
        for (int i = 0; i < kNodes; ++i) {
            const splash::Hop hop = tables_.sample_hop((i + 0.5) / kNodes);
            double n_up, eps_mean;
            tables_.ejection(hop.length, n_up, eps_mean);
            const double t_f = std::sqrt(2 * hop.length / hop.cot_theta);
            sum += n_up;
            weighted += n_up * t_f;
            time += t_f;
        }
        landing = sum / kNodes;
        airborne = weighted / time;
    }

    // The next generation's expected size in steady flight at `goal` grains, N <n_up>_air / <n_up>,
    // with a gain that an integral of (goal - N) over a time of 20 burst times (or 100 sqrt(d/g) for
    // steady transport) adjusts so that the mean number in flight is the target: the factor's
    // fluctuations would otherwise raise it (by 11 % in Earth's bursts).
    void steer(double goal, double t) {
        const double tau = 20 * (o_.burst_amplitude > 0 ? o_.burst_time : 5.0);
        log_gain_ += (goal - static_cast<double>(flights_.size())) / static_cast<double>(target_) *
                     (t - t_steer_) / tau;
        log_gain_ = std::clamp(log_gain_, -2.0, 2.0);
        t_steer_ = t;
        next_generation_goal_ = std::exp(log_gain_) * goal * airborne_n_up_ / landing_n_up_;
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
    double next_generation_ = 0;       // sum of factor n_up(l) over the grains in flight
    double next_generation_goal_ = 0;  // what it is steered toward
    double log_gain_ = 0, t_steer_ = 0;
    double landing_n_up_ = 1, airborne_n_up_ = 1;  // <n_up> over landings and over grains in flight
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
        weigh_by_record(*truth);
    }
    return g.take_log();
}

}  // namespace ripples::calibrate
