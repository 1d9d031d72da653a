#include "ripples/calibrate/measure.hpp"

#include "ripples/error.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <unordered_map>

namespace ripples::calibrate {

Attribution attribution_from_string(const std::string& s) {
    if (s == "most-energetic") return Attribution::most_energetic;
    if (s == "most-recent") return Attribution::most_recent;
    if (s == "declustered") return Attribution::declustered;
    throw InputError("--attribution",
                     "--attribution '" + s + "': allowed are most-energetic, most-recent, declustered");
}

namespace {

struct Candidate {
    std::size_t impact;  // index into the impacts of the window (all impacts, complete hops or not)
    double lag, delay;
};

// Expectation-maximisation of the branching model: a lift-off (not a rebound) at lag eps and delay
// tau after impact i came from it at rate n(b_i) g_b(eps) h(tau), or from the background at rate
// mu; b_i the hop-length bin of the impact (one more bin for impacts that end no complete hop),
// g_b (one per bin: the lag depends on the hop) and h histograms over the window.
class BranchingModel {
public:
    BranchingModel(const std::vector<int>& bin_of, std::size_t bins, const LinkWindow& w, double area,
                   std::size_t liftoffs)
        : bin_of_(bin_of),
          bins_(bins),
          w_(w),
          area_(area),
          u_max_(std::asinh(w.dx / kA)),
          du_(2 * u_max_ / kLagBins),
          width_(kLagBins),
          n_(bins, 1.0),
          h_(kDelayBins, 1.0 / w.dt),
          g_(bins, std::vector<double>(kLagBins, 1.0 / (2 * w.dx))),
          per_bin_(bins, 0.0),
          mu_(static_cast<double>(liftoffs) / area) {
        for (int i = 0; i < kLagBins; ++i)
            width_[i] = kA * (std::sinh(-u_max_ + (i + 1) * du_) - std::sinh(-u_max_ + i * du_));
        for (const int b : bin_of) per_bin_[static_cast<std::size_t>(b)] += 1;
    }

    // One iteration; on the last, each impact's expected ejecta and lag sum.
    void iterate(const std::vector<std::vector<Candidate>>& parents, std::vector<double>* ejecta,
                 std::vector<double>* lag_sum) {
        std::vector<double> n_new(bins_, 0.0), h_new(kDelayBins, 0.0);
        std::vector<std::vector<double>> g_new(bins_, std::vector<double>(kLagBins, 0.0));
        double background = 0;
        for (const auto& cands : parents) {
            prob_.resize(cands.size());
            double total = mu_;
            for (std::size_t c = 0; c < cands.size(); ++c) {
                const Candidate& k = cands[c];
                const auto b = static_cast<std::size_t>(bin_of_[k.impact]);
                prob_[c] = n_[b] * g_[b][lag_bin(k.lag)] * h_[delay_bin(k.delay)];
                total += prob_[c];
            }
            background += mu_ / total;
            for (std::size_t c = 0; c < cands.size(); ++c) {
                const Candidate& k = cands[c];
                const double p = prob_[c] / total;
                const auto b = static_cast<std::size_t>(bin_of_[k.impact]);
                n_new[b] += p;
                g_new[b][lag_bin(k.lag)] += p;
                h_new[delay_bin(k.delay)] += p;
                if (ejecta) {
                    (*ejecta)[k.impact] += p;
                    (*lag_sum)[k.impact] += p * k.lag;
                }
            }
        }
        update(n_new, g_new, h_new, background);
    }

private:
    // Lag bins uniform in asinh(lag / a): a tenth of a d wide near zero, where the ejecta land
    // (a lag density resolved more coarsely than eps(l) varies cannot tell an impact's own ejecta
    // from a neighbour's, and shares them out, flattening eps(l)), wider towards the window's edge.
    static constexpr int kLagBins = 40, kDelayBins = 20;
    static constexpr double kA = 0.25;

    std::size_t lag_bin(double lag) const {
        return static_cast<std::size_t>(
            std::clamp(static_cast<int>((std::asinh(lag / kA) + u_max_) / du_), 0, kLagBins - 1));
    }
    std::size_t delay_bin(double delay) const {
        return static_cast<std::size_t>(
            std::min(kDelayBins - 1, static_cast<int>(delay / w_.dt * kDelayBins)));
    }

    void update(const std::vector<double>& n_new, const std::vector<std::vector<double>>& g_new,
                const std::vector<double>& h_new, double background) {
        double hs = 0;
        for (double v : h_new) hs += v;
        for (std::size_t b = 0; b < bins_; ++b) {
            n_[b] = per_bin_[b] > 0 ? n_new[b] / per_bin_[b] : 0.0;
            double gs = 0;
            for (double v : g_new[b]) gs += v;
            for (int i = 0; i < kLagBins; ++i) g_[b][i] = gs > 0 ? g_new[b][i] / gs / width_[i] : 0.0;
        }
        for (int i = 0; i < kDelayBins; ++i) h_[i] = hs > 0 ? h_new[i] / hs * kDelayBins / w_.dt : 0.0;
        mu_ = std::max(background, 1e-9) / area_;
    }

    const std::vector<int>& bin_of_;
    const std::size_t bins_;
    const LinkWindow& w_;
    const double area_, u_max_, du_;
    std::vector<double> width_, n_, h_;
    std::vector<std::vector<double>> g_;
    std::vector<double> per_bin_, prob_;
    double mu_;
};

// Each impact's expected ejecta and lag sum after 60 iterations.
void decluster(const std::vector<int>& bin_of, std::size_t bins,
               const std::vector<std::vector<Candidate>>& parents, const LinkWindow& w, double area,
               std::vector<double>& ejecta, std::vector<double>& lag_sum) {
    BranchingModel model(bin_of, bins, w, area, parents.size());
    for (int iteration = 0; iteration < 59; ++iteration) model.iterate(parents, nullptr, nullptr);
    ejecta.assign(bin_of.size(), 0.0);
    lag_sum.assign(bin_of.size(), 0.0);
    model.iterate(parents, &ejecta, &lag_sum);
}

// One pass over the crossings in time order: each impact ends its grain's hop, each lift-off is
// linked to the impacts in the window before it (the rule of the attribution).
class Linker {
public:
    Linker(const EventLog& log, const LinkWindow& window)
        : log_(log), w_(window), declustered_(window.attribution == Attribution::declustered) {
        m_.length = log.length;
    }

    void add(const Crossing& c) {
        while (!recent_.empty() && recent_.front().t < c.t - w_.dt) recent_.pop_front();
        if (c.direction < 0) return impact(c);
        ++m_.liftoffs;
        in_flight_[c.grain] = {c.x, c.t};
        if (declustered_)
            list_parents(c);
        else
            link(c);
    }

    Measurement finish(double t_begin, double t_end) {
        if (declustered_ && !impact_hop_.empty()) decluster_all(t_begin, t_end);
        for (Impact& imp : m_.impacts) imp.censored = imp.t > t_end - w_.dt;
        m_.duration = t_end - t_begin;
        m_.phi0 = m_.duration > 0 ? all_impacts_ / (log_.length * m_.duration) : NAN;
        weigh_by_record(m_);
        return std::move(m_);
    }

private:
    struct Pending {
        double x, t;
    };
    struct Recent {
        std::uint64_t grain;
        double t, x, energy;
        long impact;     // index into m_.impacts, -1 if the hop was incomplete
        std::size_t id;  // its place among all impacts in time order
    };

    double periodic(double d) const { return d - log_.length * std::round(d / log_.length); }

    void impact(const Crossing& c) {
        ++all_impacts_;
        long index = -1;
        if (auto it = in_flight_.find(c.grain); it != in_flight_.end()) {
            Impact imp;
            imp.l = c.x - it->second.x;
            imp.t = c.t;
            imp.cot = std::abs(c.vz) > 0 ? c.vx / std::abs(c.vz) : NAN;
            imp.flight = c.t - it->second.t;
            m_.impacts.push_back(imp);
            index = static_cast<long>(m_.impacts.size()) - 1;
            in_flight_.erase(it);
        }
        recent_.push_back({c.grain, c.t, c.x, c.vx * c.vx + c.vz * c.vz, index, all_impacts_ - 1});
        if (declustered_) {
            impact_hop_.push_back(index >= 0 ? m_.impacts[static_cast<std::size_t>(index)].l : NAN);
            impact_index_.push_back(index);
        }
    }

    void credit(long impact, double ejecta, double lag) {
        if (impact < 0) return;
        Impact& imp = m_.impacts[static_cast<std::size_t>(impact)];
        imp.linked += ejecta;
        imp.lag_sum += lag;
        imp.lag_weight += ejecta;
    }

    // Declustered: a rebound keeps its known parent; other lift-offs list every impact in the window.
    void list_parents(const Crossing& c) {
        std::vector<Candidate> cands;
        for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) {
            const double lag = periodic(c.x - it->x);
            if (std::abs(lag) > w_.dx) continue;
            if (it->grain == c.grain) {
                ++m_.rebounds;
                credit(it->impact, 1, lag);
                return;
            }
            cands.push_back({it->id, lag, c.t - it->t});
        }
        parents_.push_back(std::move(cands));
    }

    // The paper's rules: the rebound's own impact, else the latest (or most energetic) in the window.
    void link(const Crossing& c) {
        const Recent* source = nullptr;
        for (auto it = recent_.rbegin(); it != recent_.rend(); ++it) {
            if (std::abs(periodic(c.x - it->x)) > w_.dx) continue;
            if (it->grain == c.grain) {
                source = &*it;
                ++m_.rebounds;
                break;
            }
            if (!source)
                source = &*it;  // the latest, as the deque is scanned backwards
            else if (w_.attribution == Attribution::most_energetic && it->energy > source->energy)
                source = &*it;
        }
        if (!source) {
            ++m_.unlinked;
            return;
        }
        credit(source->impact, 1, periodic(c.x - source->x));
    }

    // Hop-length bins for n(l): 16 log bins over the complete hops, one more for the rest.
    void decluster_all(double t_begin, double t_end) {
        double lo = 1e300, hi = 0;
        for (double l : impact_hop_)
            if (l > 0) {
                lo = std::min(lo, l);
                hi = std::max(hi, l);
            }
        const int B = 16;
        std::vector<int> bin_of(impact_hop_.size(), B);
        if (hi > lo)
            for (std::size_t i = 0; i < impact_hop_.size(); ++i)
                if (impact_hop_[i] > 0)
                    bin_of[i] = std::min(B - 1, static_cast<int>(B * std::log(impact_hop_[i] / lo) /
                                                                 std::log(hi / lo * (1 + 1e-12))));
        std::vector<double> ejecta, lag_sum;
        const double area = log_.length * std::max(t_end - t_begin, 1e-300);
        decluster(bin_of, B + 1, parents_, w_, area, ejecta, lag_sum);
        for (std::size_t i = 0; i < impact_index_.size(); ++i) {
            if (impact_index_[i] < 0) continue;
            Impact& imp = m_.impacts[static_cast<std::size_t>(impact_index_[i])];
            imp.linked += ejecta[i];
            imp.lag_sum += lag_sum[i];
            imp.lag_weight += ejecta[i];
        }
    }

    const EventLog& log_;
    const LinkWindow& w_;
    const bool declustered_;
    Measurement m_;
    std::unordered_map<std::uint64_t, Pending> in_flight_;  // last lift-off per grain
    std::deque<Recent> recent_;                             // impacts within dt before now
    std::size_t all_impacts_ = 0;
    std::vector<double> impact_hop_;  // declustered: per impact in time order, its hop (NaN: incomplete)
    std::vector<long> impact_index_;  // ... and its index into m_.impacts (-1: none)
    std::vector<std::vector<Candidate>> parents_;  // ... per non-rebound lift-off, the impacts in its window
};

}  // namespace

void weigh_by_record(Measurement& m) {
    for (Impact& i : m.impacts)
        i.weight =
            m.duration > 0 && i.flight < 0.9 * m.duration ? m.duration / (m.duration - i.flight) : 10.0;
}

Measurement measure(const EventLog& log, const LinkWindow& window) {
    if (!(window.dx > 0) || !(window.dt > 0))
        throw InputError("--window", "the linking window needs dx > 0 and dt > 0");
    std::vector<std::size_t> order(log.crossings.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return log.crossings[a].t < log.crossings[b].t; });
    Linker linker(log, window);
    for (std::size_t k : order) linker.add(log.crossings[k]);
    if (log.crossings.empty()) throw InputError(log.source + ": no crossing events");
    return linker.finish(log.crossings[order.front()].t, log.crossings[order.back()].t);
}

}  // namespace ripples::calibrate
