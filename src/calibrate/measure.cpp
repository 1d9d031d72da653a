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
// g_b (one per bin: the lag depends on the hop) and h histograms over the window. Returns each
// impact's expected ejecta and lag sum.
void decluster(const std::vector<int>& bin_of, std::size_t bins,
               const std::vector<std::vector<Candidate>>& parents, const LinkWindow& w, double area,
               std::vector<double>& ejecta, std::vector<double>& lag_sum) {
    // Lag bins uniform in asinh(lag / a): a tenth of a d wide near zero, where the ejecta land
    // (a lag density resolved more coarsely than eps(l) varies cannot tell an impact's own ejecta
    // from a neighbour's, and shares them out, flattening eps(l)), wider towards the window's edge.
    const int nx = 40, nt = 20;
    const double a = 0.25, u_max = std::asinh(w.dx / a), du = 2 * u_max / nx;
    std::vector<double> width(nx);
    for (int i = 0; i < nx; ++i)
        width[static_cast<std::size_t>(i)] =
            a * (std::sinh(-u_max + (i + 1) * du) - std::sinh(-u_max + i * du));
    std::vector<double> n(bins, 1.0), h(nt, 1.0 / w.dt);
    std::vector<std::vector<double>> g(bins, std::vector<double>(nx, 1.0 / (2 * w.dx)));
    std::vector<double> per_bin(bins, 0.0);
    for (const int b : bin_of) per_bin[static_cast<std::size_t>(b)] += 1;
    double mu = static_cast<double>(parents.size()) / area;
    auto gx = [&](double lag) {
        return std::clamp(static_cast<int>((std::asinh(lag / a) + u_max) / du), 0, nx - 1);
    };
    auto ht = [&](double delay) { return std::min(nt - 1, static_cast<int>(delay / w.dt * nt)); };
    std::vector<double> prob;
    for (int iteration = 0; iteration < 60; ++iteration) {
        std::vector<double> n_new(bins, 0.0), h_new(nt, 0.0);
        std::vector<std::vector<double>> g_new(bins, std::vector<double>(nx, 0.0));
        double background = 0;
        const bool last = iteration == 59;
        if (last) {
            ejecta.assign(bin_of.size(), 0.0);
            lag_sum.assign(bin_of.size(), 0.0);
        }
        for (const auto& cands : parents) {
            prob.resize(cands.size());
            double total = mu;
            for (std::size_t c = 0; c < cands.size(); ++c) {
                const Candidate& k = cands[c];
                const auto b = static_cast<std::size_t>(bin_of[k.impact]);
                prob[c] = n[b] * g[b][static_cast<std::size_t>(gx(k.lag))] *
                          h[static_cast<std::size_t>(ht(k.delay))];
                total += prob[c];
            }
            background += mu / total;
            for (std::size_t c = 0; c < cands.size(); ++c) {
                const Candidate& k = cands[c];
                const double p = prob[c] / total;
                const auto b = static_cast<std::size_t>(bin_of[k.impact]);
                n_new[b] += p;
                g_new[b][static_cast<std::size_t>(gx(k.lag))] += p;
                h_new[static_cast<std::size_t>(ht(k.delay))] += p;
                if (last) {
                    ejecta[k.impact] += p;
                    lag_sum[k.impact] += p * k.lag;
                }
            }
        }
        double hs = 0;
        for (double v : h_new) hs += v;
        for (std::size_t b = 0; b < bins; ++b) {
            n[b] = per_bin[b] > 0 ? n_new[b] / per_bin[b] : 0.0;
            double gs = 0;
            for (double v : g_new[b]) gs += v;
            for (int i = 0; i < nx; ++i)
                g[b][static_cast<std::size_t>(i)] =
                    gs > 0 ? g_new[b][static_cast<std::size_t>(i)] / gs / width[static_cast<std::size_t>(i)]
                           : 0.0;
        }
        for (int i = 0; i < nt; ++i)
            h[static_cast<std::size_t>(i)] =
                hs > 0 ? h_new[static_cast<std::size_t>(i)] / hs * nt / w.dt : 0.0;
        mu = std::max(background, 1e-9) / area;
    }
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
