#include "ripples/calibrate/measure.hpp"

#include "ripples/error.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <unordered_map>

namespace ripples::calibrate {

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
    };
    std::deque<Recent> window_impacts;  // impacts within dt before now
    std::size_t all_impacts = 0;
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
            window_impacts.push_back({c.grain, c.t, c.x, c.vx * c.vx + c.vz * c.vz, index});
            continue;
        }
        ++m.liftoffs;
        in_flight[c.grain] = {c.x, c.t};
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
            ++imp.linked;
            imp.lags.push_back(periodic(c.x - source->x));
        }
    }
    if (log.crossings.empty()) throw InputError(log.source + ": no crossing events");
    const double t_end = log.crossings[order.back()].t;
    for (Impact& imp : m.impacts) imp.censored = imp.t > t_end - window.dt;
    m.duration = t_end - log.crossings[order.front()].t;
    m.phi0 = m.duration > 0 ? all_impacts / (log.length * m.duration) : NAN;
    return m;
}

}  // namespace ripples::calibrate
