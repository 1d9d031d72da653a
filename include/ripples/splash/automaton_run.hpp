// The event loop of the splash automaton (a template, so observers inline). Included by automaton.hpp.
// The events of one bed-refresh interval are staged (Automaton::stage, over arrays) and then
// committed in event order here: deposits, ejections, the queue and the observers.
#pragma once

#include <algorithm>
#include <cmath>

namespace ripples::splash {

template <class Observer>
void Automaton::run(std::uint64_t count, Observer&& observer) {
    while (count > 0) {
        const std::uint64_t into = events_ % refresh_;
        if (into == 0) begin_interval();
        if (queue_size_ == 0) {  // floor of the regulation: re-seed one grain anywhere
            const double x = to_unit(stream_.block(events_, 7)[0]) * length_;
            erode(cell_of(x));
            push(x);
        }
        // n <= queue size: every take-off of the stage is already in the queue
        const std::size_t n = static_cast<std::size_t>(
            std::min<std::uint64_t>({count, refresh_ - into, static_cast<std::uint64_t>(queue_size_),
                                     static_cast<std::uint64_t>(kBatch)}));
        stage(n);
        for (std::size_t j = 0; j < n; ++j) {
            pop();
            const double x_down = staged_.x_down[j];
            deposit(cell_of(x_down));
            const int ejecta = staged_.ejecta[j];
            const double eps_mean = staged_.eps_mean[j];
            Block extra{};
            for (int k = 0; k < ejecta; ++k) {
                double eps;
                if (k < 2) {
                    eps = eps_mean * staged_.lag[k][j];
                } else {
                    if ((k - 2) % 4 == 0) extra = stream_.block(events_, 1 + (k - 2) / 4);
                    eps = tables_->lag_shape() == LagShape::exponential
                              ? -eps_mean * std::log(to_unit(extra[(k - 2) % 4]))
                              : eps_mean;
                }
                const double x_new = wrap(x_down + eps);
                erode(cell_of(x_new));
                push(x_new);
                observer.ejected(x_down, eps, eps_mean);
            }
            observer.landed(staged_.x_up[j], staged_.l0[j], staged_.l[j], ejecta, staged_.mean[j]);
            time_ += dt_;
            ++events_;
        }
        count -= n;
    }
}

}  // namespace ripples::splash
