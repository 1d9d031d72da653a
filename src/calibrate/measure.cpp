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
    throw InputError("--attribution", "--attribution '" + s + "': allowed are most-energetic, most-recent, declustered");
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
void decluster(const std::vector<int>& bin_of, std::size_t bins, const std::vector<std::vector<Candidate>>& parents,
               const LinkWindow& w, double area, std::vector<double>& ejecta, std::vector<double>& lag_sum) {
    // Lag bins uniform in asinh(lag / a): a tenth of a d wide near zero, where the ejecta land
    // (a lag density resolved more coarsely than eps(l) varies cannot tell an impact's own ejecta
    // from a neighbour's, and shares them out, flattening eps(l)), wider towards the window's edge.
    const int nx = 40, nt = 20;
    const double a = 0.25, u_max = std::asinh(w.dx / a), du = 2 * u_max / nx;
    std::vector<double> width(nx);
    for (int i = 0; i < nx; ++i) width[static_cast<std::size_t>(i)] = a * (std::sinh(-u_max + (i + 1) * du) - std::sinh(-u_max + i * du));
    std::vector<double> n(bins, 1.0), h(nt, 1.0 / w.dt);
    std::vector<std::vector<double>> g(bins, std::vector<double>(nx, 1.0 / (2 * w.dx)));
    std::vector<double> per_bin(bins, 0.0);
    for (const int b : bin_of) per_bin[static_cast<std::size_t>(b)] += 1;
    double mu = static_cast<double>(parents.size()) / area;
    auto gx = [&](double lag) { return std::clamp(static_cast<int>((std::asinh(lag / a) + u_max) / du), 0, nx - 1); };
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
                prob[c] = n[b] * g[b][static_cast<std::size_t>(gx(k.lag))] * h[static_cast<std::size_t>(ht(k.delay))];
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
                g[b][static_cast<std::size_t>(i)] = gs > 0 ? g_new[b][static_cast<std::size_t>(i)] / gs / width[static_cast<std::size_t>(i)] : 0.0;
        }
        for (int i = 0; i < nt; ++i) h[static_cast<std::size_t>(i)] = hs > 0 ? h_new[static_cast<std::size_t>(i)] / hs * nt / w.dt : 0.0;
        mu = std::max(background, 1e-9) / area;
    }
}

}  // namespace

Measurement measure(const EventLog& log, const LinkWindow& window) {
    if (!(window.dx > 0) || !(window.dt > 0)) throw InputError("--window", "the linking window needs dx > 0 and dt > 0");
    std::vector<std::size_t> order(log.crossings.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return log.crossings[a].t < log.crossings[b].t; });

    Measurement m;
    m.length = log.length;
    auto periodic = [L = log.length](double d) { return d - L * std::round(d / L); };
    struct Pending {
        double x, t;
    };
    std::unordered_map<std::uint64_t, Pending> in_flight;  // last lift-off per grain
    struct Recent {
        std::uint64_t grain;
        double t, x, energy;
        long impact;  // index into m.impacts, -1 if the hop was incomplete
        std::size_t id;  // its place among all impacts in time order
    };
    std::deque<Recent> window_impacts;  // impacts within dt before now
    std::size_t all_impacts = 0;
    const bool declustered = window.attribution == Attribution::declustered;
    std::vector<double> impact_hop;                  // declustered: per impact in time order, its hop (NaN: incomplete)
    std::vector<long> impact_index;                  // ... and its index into m.impacts (-1: none)
    std::vector<std::vector<Candidate>> parents;     // ... per non-rebound lift-off, the impacts in its window
    for (std::size_t k : order) {
        const Crossing& c = log.crossings[k];
        while (!window_impacts.empty() && window_impacts.front().t < c.t - window.dt) window_impacts.pop_front();
        if (c.direction < 0) {
            ++all_impacts;
            long index = -1;
            if (auto it = in_flight.find(c.grain); it != in_flight.end()) {
                Impact imp;
                imp.l = c.x - it->second.x;
                imp.t = c.t;
                imp.cot = std::abs(c.vz) > 0 ? c.vx / std::abs(c.vz) : NAN;
                m.impacts.push_back(imp);
                index = static_cast<long>(m.impacts.size()) - 1;
                in_flight.erase(it);
            }
            window_impacts.push_back({c.grain, c.t, c.x, c.vx * c.vx + c.vz * c.vz, index, all_impacts - 1});
            if (declustered) {
                impact_hop.push_back(index >= 0 ? m.impacts[static_cast<std::size_t>(index)].l : NAN);
                impact_index.push_back(index);
            }
            continue;
        }
        ++m.liftoffs;
        in_flight[c.grain] = {c.x, c.t};
        if (declustered) {
            // A rebound keeps its known parent; other lift-offs list every impact in the window.
            std::vector<Candidate> cands;
            bool rebound = false;
            for (auto it = window_impacts.rbegin(); it != window_impacts.rend(); ++it) {
                const double lag = periodic(c.x - it->x);
                if (std::abs(lag) > window.dx) continue;
                if (it->grain == c.grain) {
                    rebound = true;
                    ++m.rebounds;
                    if (it->impact >= 0) {
                        Impact& imp = m.impacts[static_cast<std::size_t>(it->impact)];
                        imp.linked += 1;
                        imp.lag_sum += lag;
                        imp.lag_weight += 1;
                    }
                    break;
                }
                cands.push_back({it->id, lag, c.t - it->t});
            }
            if (!rebound) parents.push_back(std::move(cands));
            continue;
        }
        const Recent* source = nullptr;
        for (auto it = window_impacts.rbegin(); it != window_impacts.rend(); ++it) {
            if (std::abs(periodic(c.x - it->x)) > window.dx) continue;
            if (it->grain == c.grain) {  // a rebound
                source = &*it;
                ++m.rebounds;
                break;
            }
            if (!source) source = &*it;  // the latest, as the deque is scanned backwards
            else if (window.attribution == Attribution::most_energetic && it->energy > source->energy) source = &*it;
        }
        if (!source) {
            ++m.unlinked;
            continue;
        }
        if (source->impact >= 0) {
            Impact& imp = m.impacts[source->impact];
            imp.linked += 1;
            imp.lag_sum += periodic(c.x - source->x);
            imp.lag_weight += 1;
        }
    }
    if (log.crossings.empty()) throw InputError(log.source + ": no crossing events");
    const double t_end = log.crossings[order.back()].t;
    if (declustered && !impact_hop.empty()) {
        // Hop-length bins for n(l): 16 log bins over the complete hops, one more for the rest.
        double lo = 1e300, hi = 0;
        for (double l : impact_hop)
            if (l > 0) {
                lo = std::min(lo, l);
                hi = std::max(hi, l);
            }
        const int B = 16;
        std::vector<int> bin_of(impact_hop.size(), B);
        if (hi > lo)
            for (std::size_t i = 0; i < impact_hop.size(); ++i)
                if (impact_hop[i] > 0)
                    bin_of[i] = std::min(B - 1, static_cast<int>(B * std::log(impact_hop[i] / lo) / std::log(hi / lo * (1 + 1e-12))));
        std::vector<double> ejecta, lag_sum;
        const double area = log.length * std::max(t_end - log.crossings[order.front()].t, 1e-300);
        decluster(bin_of, B + 1, parents, window, area, ejecta, lag_sum);
        for (std::size_t i = 0; i < impact_index.size(); ++i)
            if (impact_index[i] >= 0) {
                Impact& imp = m.impacts[static_cast<std::size_t>(impact_index[i])];
                imp.linked += ejecta[i];
                imp.lag_sum += lag_sum[i];
                imp.lag_weight += ejecta[i];
            }
    }
    for (Impact& imp : m.impacts) imp.censored = imp.t > t_end - window.dt;
    m.duration = t_end - log.crossings[order.front()].t;
    m.phi0 = m.duration > 0 ? all_impacts / (log.length * m.duration) : NAN;
    return m;
}

}  // namespace ripples::calibrate
